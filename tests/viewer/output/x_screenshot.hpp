#pragma once
// A screenshot of an X display's root window through Xlib. Xlib's macros (None, Bool, Status)
// clash with GoogleTest, so Xlib stays inside x_screenshot.cpp.

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace sigtrack::viewer::test {

class XScreen {
 public:
  explicit XScreen(const std::string& display);
  ~XScreen();
  XScreen(const XScreen&) = delete;
  XScreen& operator=(const XScreen&) = delete;
  bool connected() const { return display_ != nullptr; }
  // The top-left width × height of the root window as BGR; empty on failure.
  cv::Mat grab(int width, int height) const;

 private:
  void* display_ = nullptr;  // Display*
};

}  // namespace sigtrack::viewer::test
