#pragma once
// Small drawing helpers shared by the charts (private to the render part).

#include <opencv2/imgproc.hpp>
#include <string>

namespace sigtrack::viewer::detail {

inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

inline void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, cv::Scalar colour,
                 int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

inline int text_width(const std::string& s, double scale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

}  // namespace sigtrack::viewer::detail
