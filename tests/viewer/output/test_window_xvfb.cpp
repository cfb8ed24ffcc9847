// The X window (issue 10, "Tests": open the window under Xvfb and take a screenshot): a virtual
// X server is started, the viewer's window shows a known radar, and a screenshot of the root
// window (Xlib XGetImage) must contain that picture with the sound sector dark at +45°.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>

#include "../render/pixels.hpp"
#include "sigtrack/viewer/charts.hpp"
#include "sigtrack/viewer/outputs.hpp"
#include "x_screenshot.hpp"

extern char** environ;

namespace sigtrack::viewer {
namespace {

std::optional<std::string> find_in_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string p = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= p.size()) {
    const auto end = std::min(p.find(':', start), p.size());
    const auto candidate = std::filesystem::path(p.substr(start, end - start)) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return std::nullopt;
}

constexpr int kScreenW = 1400, kScreenH = 1000;

// An Xvfb on a free display number (-displayfd: the server picks one and writes it when ready).
class Xvfb {
 public:
  explicit Xvfb(const std::string& binary) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    const std::string fd = std::to_string(fds[1]);
    const std::string screen = std::to_string(kScreenW) + "x" + std::to_string(kScreenH) + "x24";
    std::vector<std::string> args{binary, "-displayfd", fd,    "-screen", "0",
                                  screen, "-nolisten",  "tcp", "-noreset"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawn(&pid_, binary.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    if (rc != 0) {
      ::close(fds[0]);
      throw std::runtime_error("cannot start " + binary);
    }
    // Wait (bounded) until the server reports its display number: it is then accepting clients.
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      if (::poll(&p, 1, 100) > 0) {
        char buf[16];
        const auto n = ::read(fds[0], buf, sizeof buf);
        if (n <= 0) break;
        number.append(buf, static_cast<std::size_t>(n));
        if (number.find('\n') != std::string::npos) break;
      }
    }
    ::close(fds[0]);
    while (!number.empty() && (number.back() == '\n' || number.back() == '\r')) number.pop_back();
    if (number.empty()) throw std::runtime_error("Xvfb did not report a display number");
    display_ = ":" + number;
  }
  ~Xvfb() {
    ::kill(pid_, SIGTERM);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

TEST(ViewerWindow, ShowsTheRadarUnderXvfbAndTheScreenshotHasIt) {
  const auto xvfb_binary = find_in_path("Xvfb");
  if (!xvfb_binary)
    GTEST_SKIP() << "Xvfb is not installed (package xvfb; scripts/setup.sh installs it)";
  Xvfb server(*xvfb_binary);
  ::setenv("DISPLAY", server.display().c_str(), 1);
  ASSERT_TRUE(display_available());

  ViewerConfig cfg;
  ViewState state;
  v1::Stream s;
  s.set_id(1);
  s.set_kind(v1::STREAM_SOUND);
  s.set_azimuth_deg(45.0);
  state.streams.push_back(s);
  const cv::Mat radar = render_radar(state, cfg);

  test::XScreen screen(server.display());
  ASSERT_TRUE(screen.connected()) << "cannot connect to " << server.display();
  cv::Mat shot;
  cv::Point found(-1, -1);
  double best = 0;
  {
    ViewerWindow window("sig-viewer test");
    // Show until the picture is on the screen (window mapping is asynchronous), bounded.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      ASSERT_TRUE(window.show(radar, 50));
      shot = screen.grab(kScreenW, kScreenH);
      ASSERT_FALSE(shot.empty());
      cv::Mat score;
      cv::matchTemplate(shot, radar, score, cv::TM_CCOEFF_NORMED);
      cv::minMaxLoc(score, nullptr, &best, nullptr, &found);
      if (best > 0.99) break;
    }
  }
  cv::imwrite("viewer-window-screenshot.png", shot);  // in the test's build folder, to look at
  // The radar appears unscaled on the screen (normalized correlation 1 = identical pixels).
  ASSERT_GT(best, 0.99) << "the window's picture was not found on the screen";
  const auto on_screen = [&](double az) {
    return shot.at<cv::Vec3b>(found + test::radar_pixel(cfg.radar, az, 0.6));
  };
  EXPECT_EQ(on_screen(45.0), test::bgr(cfg.colours.sound_sector));
  EXPECT_GT(test::luminance(on_screen(-45.0)), 180.0);
}

}  // namespace
}  // namespace sigtrack::viewer
