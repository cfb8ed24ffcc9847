#pragma once
// Pixel helpers for the chart tests: colours as the renderer's config has them, and the radar's
// geometry written out by hand from the convention (not taken from the renderer).

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>

#include "sigtrack/viewer/viewer_config.hpp"

namespace sigtrack::viewer::test {

inline cv::Vec3b bgr(const Colour& c) { return {c.b, c.g, c.r}; }

inline double luminance(const cv::Vec3b& p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; }

inline double colour_distance(const cv::Vec3b& a, const cv::Vec3b& b) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

// DESIGN.md "Coordinates": azimuth 0 = forward, positive counter-clockwise seen from above. In a
// top view with forward up, counter-clockwise turns from up towards the left, so a direction θ at
// radius r lies at (cx − r sin θ, cy − r cos θ) in image coordinates (y down).
inline cv::Point radar_pixel(const RadarStyle& r, double azimuth_deg, double fraction_of_rim) {
  const double c = r.size_px / 2.0;
  const double rim = c - r.margin_px;
  const double a = azimuth_deg * std::numbers::pi / 180.0;
  return {static_cast<int>(std::lround(c - fraction_of_rim * rim * std::sin(a))),
          static_cast<int>(std::lround(c - fraction_of_rim * rim * std::cos(a)))};
}

}  // namespace sigtrack::viewer::test
