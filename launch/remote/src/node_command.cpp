// Command lines of the nodes: local, or over ssh with the stop-on-end-of-input wrapper.

#include "sigtrack/launch/node_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

namespace sigtrack::launch {

std::string shell_quote(std::string_view word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
  });
  if (plain) return std::string(word);
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

std::vector<std::string> node_argv(const LaunchPlan& plan, const LaunchNode& node) {
  const HostAccess& host = plan.host_of(node);
  const std::string deployment =
      host.deployment.empty() ? plan.deployment_file.string() : host.deployment;
  std::vector<std::string> argv{node.program, "--deployment", deployment, "--name", node.name};
  argv.insert(argv.end(), node.args.begin(), node.args.end());
  return argv;
}

std::string remote_wrapper_script(std::uint32_t stop_timeout_ms) {
  // fd 3 keeps the ssh channel's stdin: a background list's stdin is /dev/null in sh.
  // The first `wait` can return early when a trapped signal arrives; the loop waits until the
  // node is really gone and keeps its exit status.
  return fmt::format(
      "exec 3<&0\n"
      "\"$@\" </dev/null 3<&- &\n"
      "node=$!\n"
      "{{ while read -r _; do :; done; kill -TERM \"$node\" 2>/dev/null; "
      "sleep {:.3f} </dev/null; kill -KILL \"$node\" 2>/dev/null; }} <&3 >/dev/null 2>&1 &\n"
      "watch=$!\n"
      "exec 3<&-\n"
      "trap 'kill -TERM \"$node\" 2>/dev/null' TERM HUP INT\n"
      "wait \"$node\"; status=$?\n"
      "while kill -0 \"$node\" 2>/dev/null; do wait \"$node\"; status=$?; done\n"
      "kill \"$watch\" 2>/dev/null\n"
      "exit \"$status\"\n",
      stop_timeout_ms / 1000.0);
}

std::vector<std::string> remote_command_words(
    const std::vector<std::string>& argv,
    const std::vector<std::pair<std::string, std::string>>& env, const std::string& node_name,
    std::uint32_t stop_timeout_ms) {
  std::vector<std::string> words{"exec", "sh", "-c",
                                 shell_quote(remote_wrapper_script(stop_timeout_ms)),
                                 shell_quote("sigtrack-" + node_name)};
  if (!env.empty()) {
    words.push_back("env");
    for (const auto& [key, value] : env) words.push_back(shell_quote(key + "=" + value));
  }
  for (const auto& a : argv) words.push_back(shell_quote(a));
  return words;
}

ProcessSpec node_process(const LaunchPlan& plan, const LaunchNode& node) {
  const HostAccess& host = plan.host_of(node);
  ProcessSpec spec;
  spec.name = node.name;
  std::vector<std::pair<std::string, std::string>> env;
  if (!host.config_dir.empty()) env.emplace_back("SIGTRACK_CONFIG_DIR", host.config_dir);
  const auto argv = node_argv(plan, node);
  if (host.local) {
    spec.argv = argv;
    spec.env = env;
    return spec;
  }
  spec.argv.push_back(host.ssh_program);
  spec.argv.insert(spec.argv.end(), host.ssh_options.begin(), host.ssh_options.end());
  // -T: no tty, so the output is the node's bytes and the wrapper sees end of input.
  spec.argv.insert(spec.argv.end(), {"-T", host.ssh_destination, "--"});
  const auto words = remote_command_words(argv, env, node.name, plan.supervisor.stop_timeout_ms);
  spec.argv.insert(spec.argv.end(), words.begin(), words.end());
  spec.stop_by_closing_stdin = true;
  return spec;
}

std::string describe_plan(const LaunchPlan& plan, const std::vector<const LaunchNode*>& nodes) {
  std::ostringstream out;
  out << fmt::format("launch file: {}\ndeployment:  {}\n", plan.launch_file.string(),
                     plan.deployment_file.string());
  for (const LaunchNode* n : nodes) {
    const HostAccess& host = plan.host_of(*n);
    const std::string where =
        host.local ? fmt::format("local {}:{}", n->host, n->port)
                   : fmt::format("ssh {} ({}:{})", host.ssh_destination, n->host, n->port);
    std::vector<std::string> words;
    if (!host.config_dir.empty()) words.push_back("SIGTRACK_CONFIG_DIR=" + host.config_dir);
    for (const auto& a : node_argv(plan, *n)) words.push_back(shell_quote(a));
    out << fmt::format("{:<12} {:<28} {}{}\n", n->name, where, fmt::join(words, " "),
                       n->enabled ? "" : "   (disabled)");
  }
  return out.str();
}

}  // namespace sigtrack::launch
