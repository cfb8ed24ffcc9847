#include "x_screenshot.hpp"

#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace sigtrack::viewer::test {

XScreen::XScreen(const std::string& display) : display_(XOpenDisplay(display.c_str())) {}

XScreen::~XScreen() {
  if (display_ != nullptr) XCloseDisplay(static_cast<Display*>(display_));
}

cv::Mat XScreen::grab(int width, int height) const {
  auto* dpy = static_cast<Display*>(display_);
  if (dpy == nullptr) return {};
  XImage* img = XGetImage(dpy, DefaultRootWindow(dpy), 0, 0, static_cast<unsigned>(width),
                          static_cast<unsigned>(height), AllPlanes, ZPixmap);
  if (img == nullptr) return {};
  cv::Mat out(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned long px = XGetPixel(img, x, y);  // TrueColor, 24 bits: 0xRRGGBB
      out.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<unsigned char>(px & 0xff),
                                          static_cast<unsigned char>((px >> 8) & 0xff),
                                          static_cast<unsigned char>((px >> 16) & 0xff));
    }
  }
  XDestroyImage(img);
  return out;
}

}  // namespace sigtrack::viewer::test
