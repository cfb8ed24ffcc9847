// The radar chart of paper 1 Fig. 5: "a wide-light and a narrow-dark sector indicate the camera
// view field and sound source direction, respectively".
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "common.hpp"
#include "sigtrack/viewer/charts.hpp"

namespace sigtrack::viewer {

cv::Scalar to_bgr(const Colour& c) { return cv::Scalar(c.b, c.g, c.r); }

Colour kind_colour(const Palette& p, v1::StreamKind kind) {
  switch (kind) {
    case v1::STREAM_SOUND:
      return p.sound;
    case v1::STREAM_FACE:
      return p.face;
    case v1::STREAM_SPEAKER:
      return p.speaker;
    case v1::STREAM_STEREO:
      return p.stereo;
    case v1::STREAM_ASSOCIATION:
      return p.association;
    default:
      return p.text;
  }
}

namespace {

using detail::text;

struct RadarGeometry {
  cv::Point2d centre;
  double rim_px;
  double px_per_m;

  // World azimuth (0 up, counter-clockwise positive) and radius in pixels to image coordinates.
  cv::Point2d at(double azimuth_deg, double radius_px) const {
    const double a = azimuth_deg * std::numbers::pi / 180.0;
    return {centre.x - radius_px * std::sin(a), centre.y - radius_px * std::cos(a)};
  }
  cv::Point pixel(double azimuth_deg, double radius_px) const {
    const auto p = at(azimuth_deg, radius_px);
    return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
  }
};

void fill_sector(cv::Mat& img, const RadarGeometry& g, double centre_deg, double width_deg,
                 double radius_px, const cv::Scalar& colour) {
  if (width_deg >= 360.0) {
    cv::circle(img, g.pixel(0, 0), static_cast<int>(radius_px), colour, cv::FILLED, cv::LINE_AA);
    return;
  }
  std::vector<cv::Point> poly{g.pixel(0, 0)};
  const int steps = std::max(2, static_cast<int>(std::ceil(width_deg / 1.0)));  // 1° per edge
  for (int i = 0; i <= steps; ++i) {
    const double a = centre_deg - width_deg / 2 + width_deg * i / steps;
    poly.push_back(g.pixel(a, radius_px));
  }
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, colour, cv::LINE_AA);
}

std::string stream_name(const v1::Stream& s) {
  std::string best;
  double p = -1;
  for (const auto& l : s.labels()) {
    if (l.probability() > p) {
      p = l.probability();
      best = l.name();
    }
  }
  return best.empty() ? fmt::format("#{}", s.id()) : best;
}

double mark_radius(const RadarGeometry& g, const RadarStyle& r, double distance_m) {
  if (distance_m <= 0) return r.no_distance_fraction * g.rim_px;
  return std::min(distance_m * g.px_per_m, g.rim_px);
}

std::string signed_deg(double deg) { return fmt::format("{:+.0f}", deg); }

}  // namespace

cv::Mat render_radar(const ViewState& state, const ViewerConfig& config) {
  const auto& r = config.radar;
  const auto& p = config.colours;
  cv::Mat img(r.size_px, r.size_px, CV_8UC3, to_bgr(p.background));
  RadarGeometry g;
  g.centre = {r.size_px / 2.0, r.size_px / 2.0};
  g.rim_px = r.size_px / 2.0 - r.margin_px;
  g.px_per_m = g.rim_px / r.range_m;
  const double yaw = state.body_yaw_deg;

  // The camera's view field turns with the body (Fig. 5's wide light sector); stereo's narrower
  // one inside it when it is narrower.
  fill_sector(img, g, yaw, r.camera_fov_deg, g.rim_px, to_bgr(p.camera_field));
  if (r.stereo_fov_deg > 0 && r.stereo_fov_deg < r.camera_fov_deg)
    fill_sector(img, g, yaw, r.stereo_fov_deg, g.rim_px, to_bgr(p.stereo_field));

  // Distance rings and 45° spokes, world frame.
  const auto grid = to_bgr(p.grid);
  for (double d = r.ring_step_m; d <= r.range_m + 1e-9; d += r.ring_step_m)
    cv::circle(img, g.pixel(0, 0), static_cast<int>(std::lround(d * g.px_per_m)), grid, 1,
               cv::LINE_AA);
  for (int a = -135; a <= 180; a += 45) {
    cv::line(img, g.pixel(0, 0), g.pixel(a, g.rim_px), grid, 1, cv::LINE_AA);
    const std::string label = a == 0 ? "0" : signed_deg(a);
    const auto at = g.at(a, g.rim_px + r.margin_px * 0.5);
    const int w = detail::text_width(label, r.font_scale);
    text(img, label, {static_cast<int>(at.x) - w / 2, static_cast<int>(at.y) + 4}, r.font_scale,
         to_bgr(p.text));
  }
  const auto scale = fmt::format("rim {:g} m, rings {:g} m", r.range_m, r.ring_step_m);
  text(img, scale, {r.size_px - detail::text_width(scale, r.font_scale) - 6, r.size_px - 6},
       r.font_scale, to_bgr(p.text));

  // Raw sound events (lighter), then the sound streams (Fig. 5's narrow dark sectors).
  for (const auto& m : state.recent) {
    if (m.kind == v1::STREAM_SOUND)
      fill_sector(img, g, m.azimuth_deg, r.sound_sector_deg, g.rim_px, to_bgr(p.sound_event));
  }
  for (const auto& s : state.streams) {
    if (s.kind() == v1::STREAM_SOUND)
      fill_sector(img, g, s.azimuth_deg(), r.sound_sector_deg, g.rim_px, to_bgr(p.sound_sector));
  }

  // Body direction: a thick arrow to the rim; the motor's target as a tick outside the rim.
  cv::arrowedLine(img, g.pixel(0, 0), g.pixel(yaw, g.rim_px), to_bgr(p.body), r.body_line_px,
                  cv::LINE_AA, 0, 0.04);
  if (state.motor_target_yaw_deg)
    cv::line(img, g.pixel(*state.motor_target_yaw_deg, g.rim_px),
             g.pixel(*state.motor_target_yaw_deg, g.rim_px + r.margin_px * 0.3), to_bgr(p.body),
             r.body_line_px, cv::LINE_AA);

  // Raw faces (discs) and stereo objects (squares) at their distance.
  for (const auto& m : state.recent) {
    if (m.kind == v1::STREAM_SOUND) continue;
    const auto at = g.pixel(m.azimuth_deg, mark_radius(g, r, m.distance_m));
    const auto colour = to_bgr(kind_colour(p, m.kind));
    const int h = std::max(1, r.mark_radius_px / 2);
    if (m.kind == v1::STREAM_STEREO) {
      cv::rectangle(img, at - cv::Point(h, h), at + cv::Point(h, h), colour, 1, cv::LINE_AA);
    } else {
      cv::circle(img, at, h, colour, 1, cv::LINE_AA);
    }
  }

  // Streams: association streams under their members, highlighted by a ring; names beside.
  std::vector<const v1::Stream*> order;
  for (const auto& s : state.streams) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(), [](const v1::Stream* a, const v1::Stream* b) {
    return (a->kind() == v1::STREAM_ASSOCIATION) > (b->kind() == v1::STREAM_ASSOCIATION);
  });
  const v1::Stream* focus = nullptr;
  for (const auto* s : order) {
    if (s->id() == state.focus_stream_id) focus = s;
    const double radius = mark_radius(g, r, s->distance_m());
    const auto at = g.pixel(s->azimuth_deg(), radius);
    const auto colour = to_bgr(kind_colour(p, s->kind()));
    const bool dormant = s->state() == v1::STREAM_DORMANT;
    if (s->kind() == v1::STREAM_ASSOCIATION) {
      cv::circle(img, at, r.association_ring_px, colour, 3, cv::LINE_AA);
    } else if (s->kind() == v1::STREAM_STEREO) {
      const int h = r.mark_radius_px;
      cv::rectangle(img, at - cv::Point(h, h), at + cv::Point(h, h), colour,
                    dormant ? 1 : cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(img, at, r.mark_radius_px, colour, dormant ? 1 : cv::FILLED, cv::LINE_AA);
    }
    std::string label = stream_name(*s);
    if (s->kind() == v1::STREAM_SOUND && s->f0_hz() > 0)
      label += fmt::format(" {:.0f} Hz", s->f0_hz());
    // Beside the outermost ring drawn around the mark, so the name stays readable.
    const int ring = s->id() == state.focus_stream_id      ? r.focus_ring_px
                     : s->kind() == v1::STREAM_ASSOCIATION ? r.association_ring_px
                                                           : r.mark_radius_px;
    const int dx = ring + r.focus_line_px + 3;
    text(img, label, at + cv::Point(dx, s->kind() == v1::STREAM_ASSOCIATION ? -dx / 2 : 4),
         r.font_scale, colour, s->kind() == v1::STREAM_ASSOCIATION ? 2 : 1);
  }

  // Focus of attention: a line from the robot and a ring around the focused stream.
  if (focus != nullptr) {
    const auto at = g.pixel(focus->azimuth_deg(), mark_radius(g, r, focus->distance_m()));
    cv::line(img, g.pixel(0, 0), at, to_bgr(p.focus), r.focus_line_px, cv::LINE_AA);
    cv::circle(img, at, r.focus_ring_px, to_bgr(p.focus), r.focus_line_px, cv::LINE_AA);
  }

  // Body yaw, motor target and focus in words, in the top-right corner (out of the marks' way).
  const auto corner = [&](const std::string& s, int row, const Colour& colour) {
    const int line_h = static_cast<int>(std::lround(32 * r.font_scale));
    text(img, s, {r.size_px - detail::text_width(s, r.font_scale) - 6, 14 + row * line_h},
         r.font_scale, to_bgr(colour), row == 2 ? 2 : 1);
  };
  corner(fmt::format("body {:+.1f} deg", yaw), 0, p.body);
  if (state.motor_target_yaw_deg)
    corner(fmt::format("target {:+.1f} deg", *state.motor_target_yaw_deg), 1, p.body);
  if (focus != nullptr) {
    corner(fmt::format("focus {} {:+.0f} deg", stream_name(*focus), focus->azimuth_deg()), 2,
           p.focus);
  } else if (state.focus_stream_id != 0) {
    corner(fmt::format("focus #{} (not in snapshot)", state.focus_stream_id), 2, p.focus);
  }

  // The robot: a disc with its nose along the body yaw.
  const int head = std::max(4, r.size_px / 60);
  cv::circle(img, g.pixel(0, 0), head, to_bgr(p.body), cv::FILLED, cv::LINE_AA);
  text(img, "radar (world frame, top view)", {6, 14}, r.font_scale, to_bgr(p.text));
  return img;
}

}  // namespace sigtrack::viewer
