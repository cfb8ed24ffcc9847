#pragma once
// The paper's three hosts as network namespaces (paper 1, Section 3: "the first node for
// Audition, the second for Vision, and the third for the rest"), joined through a bridge in a
// fourth "switch" namespace:
//
//   <tag>aud  10.232.0.11  sound, speaker          <tag>vis  10.232.0.12  face, stereo
//   <tag>core 10.232.0.10  association, attention, motor, and the test's observer ("bag")
//                \______________ veth ______ <tag>sw: bridge br0 ______/
//
// Needs root and iproute2 (skipped otherwise); everything is removed in the destructor. The
// observer lives in the core namespace: the test's main thread enters it (setns), so that threads
// it starts from then on (the observer's I/O threads) are in it too, and leaves it at the end.
// A host is cut off by setting its port on the bridge down; for delay and loss an nftables table
// in each host redirects its outgoing connections to the other hosts through faults_delay_relay
// and drops 1 in N arriving packets (numgen).

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "fault_support.hpp"

namespace sigtrack::faults {

class ThreeHosts {
 public:
  static constexpr const char* kSubnet = "10.232.0.0/24";
  // Why not: the reason the namespaces cannot be made here ("" when they were).
  std::string skip_reason;

  explicit ThreeHosts(const std::string& tag) : tag_(tag) {
    if (::geteuid() != 0) {
      skip_reason = "needs root (ip netns)";
      return;
    }
    if (!std::filesystem::exists("/usr/sbin/ip")) {
      skip_reason = "needs iproute2 (/usr/sbin/ip)";
      return;
    }
    if (sh("ip netns add " + ns("sw")) != 0) {
      skip_reason = "cannot create network namespaces";
      return;
    }
    made_.push_back("sw");
    ok_ = sh("ip -n " + ns("sw") + " link add br0 type bridge") == 0 &&
          sh("ip -n " + ns("sw") + " link set br0 up") == 0 &&
          sh("ip -n " + ns("sw") + " link set lo up") == 0;
    for (const auto& [host, address] : addresses()) {
      if (!ok_) break;
      ok_ = sh("ip netns add " + ns(host)) == 0;
      if (!ok_) break;
      made_.push_back(host);
      // The switch side is named after the host (<tag><host>), the host side eth0.
      ok_ = sh("ip link add " + port(host) + " netns " + ns("sw") + " type veth peer name eth0" +
               " netns " + ns(host)) == 0 &&
            sh("ip -n " + ns("sw") + " link set " + port(host) + " master br0") == 0 &&
            sh("ip -n " + ns("sw") + " link set " + port(host) + " up") == 0 &&
            sh("ip -n " + ns(host) + " addr add " + address + "/24 dev eth0") == 0 &&
            sh("ip -n " + ns(host) + " link set eth0 up") == 0 &&
            sh("ip -n " + ns(host) + " link set lo up") == 0;
    }
    if (!ok_) skip_reason = "could not set up the veth/bridge network";
  }
  ~ThreeHosts() {
    leave_core();
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) sh("ip netns del " + ns(*it));
  }
  ThreeHosts(const ThreeHosts&) = delete;
  ThreeHosts& operator=(const ThreeHosts&) = delete;

  static std::map<std::string, std::string> addresses() {
    return {{"core", "10.232.0.10"}, {"aud", "10.232.0.11"}, {"vis", "10.232.0.12"}};
  }
  std::string ns(const std::string& host) const { return tag_ + host; }
  std::string port(const std::string& host) const { return tag_ + host; }

  // Cut `host` off (its bridge port down) and heal it.
  bool cut(const std::string& host) {
    return sh("ip -n " + ns("sw") + " link set " + port(host) + " down") == 0;
  }
  bool heal(const std::string& host) {
    return sh("ip -n " + ns("sw") + " link set " + port(host) + " up") == 0;
  }

  // nftables in each host: outgoing TCP to the other hosts' ports [port_min, port_max] goes through
  // the relay on `relay_port` (its own connections carry mark 1 and pass), and 1 in `loss_one_in`
  // packets arriving on eth0 are dropped (0 = no loss).
  bool add_faults(std::uint16_t relay_port, int port_min, int port_max, int loss_one_in) {
    for (const auto& [host, address] : addresses()) {
      std::string rules =
          "table ip faults {\n  chain out {\n    type nat hook output priority -100;\n"
          "    meta mark 0x1 return\n";
      if (relay_port != 0)
        rules += "    ip daddr " + std::string(kSubnet) + " ip daddr != " + address +
                 " tcp dport " + std::to_string(port_min) + "-" + std::to_string(port_max) +
                 " redirect to :" + std::to_string(relay_port) + "\n";
      rules += "  }\n  chain in {\n    type filter hook input priority 0;\n";
      if (loss_one_in > 0)
        rules += "    iifname \"eth0\" numgen random mod " + std::to_string(loss_one_in) +
                 " == 0 counter drop\n";
      rules += "  }\n}\n";
      const auto file = std::filesystem::temp_directory_path() / (tag_ + host + ".nft");
      std::ofstream(file) << rules;
      const bool ok = sh("ip netns exec " + ns(host) + " nft -f " + file.string()) == 0;
      std::filesystem::remove(file);
      if (!ok) return false;
    }
    return true;
  }
  // Packets the loss rule dropped in `host` (from `nft list`), or -1.
  long dropped_packets(const std::string& host) const {
    const auto file = std::filesystem::temp_directory_path() / (tag_ + host + ".count");
    if (std::system(("ip netns exec " + ns(host) + " nft list chain ip faults in > " +
                     file.string() + " 2>/dev/null")
                        .c_str()) != 0)
      return -1;
    const auto text = testing::read_file(file);
    std::filesystem::remove(file);
    const auto p = text.find("packets ");
    return p == std::string::npos ? -1 : std::stol(text.substr(p + 8));
  }

  // The calling thread (and the threads it starts from now on) into / out of the core namespace.
  bool enter_core() {
    original_ = ::open("/proc/self/ns/net", O_RDONLY | O_CLOEXEC);
    const int fd = ::open(("/run/netns/" + ns("core")).c_str(), O_RDONLY | O_CLOEXEC);
    const bool ok = original_ >= 0 && fd >= 0 && ::setns(fd, CLONE_NEWNET) == 0;
    if (fd >= 0) ::close(fd);
    return ok;
  }
  void leave_core() {
    if (original_ < 0) return;
    ::setns(original_, CLONE_NEWNET);
    ::close(original_);
    original_ = -1;
  }

  // A program of the build run in `host`'s namespace.
  std::unique_ptr<testing::ChildProcess> run(const std::string& host, const std::string& program,
                                             std::vector<std::string> args,
                                             const std::filesystem::path& dir,
                                             const std::string& tag) const {
    std::vector<std::string> argv{
        "netns", "exec", ns(host),
        program.front() == '/' ? program : (testing::bin_dir() / program).string()};
    argv.insert(argv.end(), args.begin(), args.end());
    return std::make_unique<testing::ChildProcess>("/usr/sbin/ip", argv, dir, tag);
  }

 private:
  std::string tag_;
  std::vector<std::string> made_;
  bool ok_ = false;
  int original_ = -1;
};

// The deployment for the three hosts (config/deployment-lan.yaml's layout with this network's
// addresses); `transport_yaml` is a top-level `transport:` section (or "").
inline std::string three_host_deployment(const std::string& transport_yaml) {
  return "time_master: association\n"
         "auth: {key_file: test.key}\n" +
         transport_yaml +
         "nodes:\n"
         "  sound:       {host: 10.232.0.11, port: 7101, subscribes: [motor]}\n"
         "  speaker:     {host: 10.232.0.11, port: 7103, subscribes: []}\n"
         "  face:        {host: 10.232.0.12, port: 7102, subscribes: []}\n"
         "  stereo:      {host: 10.232.0.12, port: 7104, subscribes: []}\n"
         "  association: {host: 10.232.0.10, port: 7105,"
         " subscribes: [sound, face, speaker, stereo, motor]}\n"
         "  attention:   {host: 10.232.0.10, port: 7106, subscribes: [association, motor]}\n"
         "  motor:       {host: 10.232.0.10, port: 7107, subscribes: [attention]}\n"
         "  bag:         {host: 10.232.0.10, port: 7109,"
         " subscribes: [sound, face, speaker, stereo, association, attention, motor]}\n";
}

}  // namespace sigtrack::faults
