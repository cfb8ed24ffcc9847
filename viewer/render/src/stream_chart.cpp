// The stream chart of paper 1 Fig. 5: "a thin line indicates auditory or visual stream, while a
// thick line indicates an associated stream", with the body direction and the focus along it.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "common.hpp"
#include "sigtrack/viewer/charts.hpp"

namespace sigtrack::viewer {

namespace {

using detail::text;

struct ChartGeometry {
  int left, right, top, bottom;
  Nanos start_ns, end_ns;
  double az_min, az_max;

  double x(Nanos t) const {
    return left + static_cast<double>(t - start_ns) / static_cast<double>(end_ns - start_ns) *
                      (right - left);
  }
  double y(double az) const { return top + (az_max - az) / (az_max - az_min) * (bottom - top); }
  cv::Point at(Nanos t, double az) const {
    return {static_cast<int>(std::lround(x(t))), static_cast<int>(std::lround(y(az)))};
  }
};

// Draws a series as polylines, broken where samples are more than gap apart in time or jump
// across the ±180° seam (a stream passing behind the robot).
void draw_series(cv::Mat& img, const ChartGeometry& g, const std::deque<AzimuthSample>& samples,
                 Nanos gap_ns, const cv::Scalar& colour, int thickness) {
  std::vector<cv::Point> run;
  const auto flush = [&] {
    if (run.size() == 1) {
      cv::circle(img, run.front(), std::max(1, thickness / 2), colour, cv::FILLED, cv::LINE_AA);
    } else if (run.size() > 1) {
      cv::polylines(img, run, false, colour, thickness, cv::LINE_AA);
    }
    run.clear();
  };
  const AzimuthSample* prev = nullptr;
  for (const auto& s : samples) {
    if (s.time_ns < g.start_ns) {
      prev = &s;
      continue;
    }
    if (prev != nullptr &&
        (s.time_ns - prev->time_ns > gap_ns || std::abs(s.azimuth_deg - prev->azimuth_deg) > 180))
      flush();
    run.push_back(g.at(s.time_ns, s.azimuth_deg));
    prev = &s;
  }
  flush();
}

}  // namespace

cv::Mat render_stream_chart(const ViewState& state, const ViewerConfig& config) {
  const auto& c = config.stream;
  const auto& p = config.colours;
  cv::Mat img(c.height_px, c.width_px, CV_8UC3, to_bgr(p.background));
  constexpr int kTopPx = 20;    // room for the title and legend
  constexpr int kRightPx = 10;  // the newest sample stays inside the frame
  ChartGeometry g{c.margin_left_px,
                  c.width_px - kRightPx,
                  kTopPx,
                  c.height_px - c.margin_bottom_px,
                  state.now_ns - static_cast<Nanos>(c.history_ms * 1e6),
                  state.now_ns,
                  c.azimuth_min_deg,
                  c.azimuth_max_deg};
  const auto grid = to_bgr(p.grid);
  const auto ink = to_bgr(p.text);

  // Azimuth grid (multiples of the grid step) and time grid (multiples of the step in the time
  // base, so the lines scroll with the chart).
  const double first_az = std::ceil(c.azimuth_min_deg / c.azimuth_grid_deg) * c.azimuth_grid_deg;
  for (double az = first_az; az <= c.azimuth_max_deg + 1e-9; az += c.azimuth_grid_deg) {
    const int y = static_cast<int>(std::lround(g.y(az)));
    cv::line(img, {g.left, y}, {g.right, y}, grid, 1);
    const auto label = fmt::format("{:+.0f}", az);
    text(img, label, {g.left - detail::text_width(label, c.font_scale) - 4, y + 4}, c.font_scale,
         ink);
  }
  const auto step_ns = static_cast<Nanos>(c.time_grid_ms * 1e6);
  const Nanos first_t = (g.start_ns / step_ns + (g.start_ns > 0 ? 1 : 0)) * step_ns;
  for (Nanos t = first_t; t <= g.end_ns; t += step_ns) {
    const int x = static_cast<int>(std::lround(g.x(t)));
    cv::line(img, {x, g.top}, {x, g.bottom}, grid, 1);
    const auto label = fmt::format("{:.0f} s", static_cast<double>(t) / 1e9);
    text(img, label, {x - detail::text_width(label, c.font_scale) / 2, g.bottom + 15}, c.font_scale,
         ink);
  }
  cv::rectangle(img, {g.left, g.top}, {g.right, g.bottom}, ink, 1);

  // Clip the lines to the plot area.
  cv::Mat plot = img(cv::Rect(0, g.top, c.width_px, g.bottom - g.top + 1));
  ChartGeometry pg = g;
  pg.top = 0;
  pg.bottom = g.bottom - g.top;
  const auto gap_ns = static_cast<Nanos>(c.gap_ms * 1e6);

  // Body direction under everything (its samples are far apart when the motor is still, so no
  // gap rule), then association streams (thick), then single streams (thin) on top.
  draw_series(plot, pg, state.body_history, std::numeric_limits<Nanos>::max(), to_bgr(p.body),
              c.body_line_px);
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& [id, track] : state.tracks) {
      const bool association = track.kind == v1::STREAM_ASSOCIATION;
      if (association != (pass == 0)) continue;
      draw_series(plot, pg, track.samples, gap_ns, to_bgr(kind_colour(p, track.kind)),
                  association ? c.association_line_px : c.stream_line_px);
      if (!track.samples.empty() && !track.label.empty()) {
        const auto& last = track.samples.back();
        const auto at = pg.at(last.time_ns, last.azimuth_deg);
        text(plot, track.label,
             {std::min(at.x, pg.right - detail::text_width(track.label, c.font_scale)), at.y - 6},
             c.font_scale, to_bgr(kind_colour(p, track.kind)));
      }
    }
  }
  // Focus dots on a grid of focus_mark_ms in the time base, so they scroll with the lines.
  const auto mark_ns = static_cast<Nanos>(c.focus_mark_ms * 1e6);
  Nanos next_mark = std::numeric_limits<Nanos>::min();
  for (const auto& f : state.focus_history) {
    if (f.time_ns < g.start_ns || f.time_ns < next_mark) continue;
    if (mark_ns > 0) next_mark = (f.time_ns / mark_ns + 1) * mark_ns;
    cv::circle(plot, pg.at(f.time_ns, f.azimuth_deg), c.focus_dot_px, to_bgr(p.focus), cv::FILLED,
               cv::LINE_AA);
  }

  // Title and legend.
  text(img, "stream chart", {g.left, 14}, c.font_scale, ink);
  struct Item {
    const char* name;
    Colour colour;
    int thickness;
  };
  const Item legend[] = {{"sound", p.sound, c.stream_line_px},
                         {"face", p.face, c.stream_line_px},
                         {"speaker", p.speaker, c.stream_line_px},
                         {"stereo", p.stereo, c.stream_line_px},
                         {"assoc.", p.association, c.association_line_px},
                         {"body", p.body, c.body_line_px},
                         {"focus", p.focus, c.focus_dot_px * 2}};
  int x = g.right;
  for (int i = static_cast<int>(std::size(legend)) - 1; i >= 0; --i) {
    const auto& item = legend[i];
    x -= detail::text_width(item.name, c.font_scale) + 4;
    text(img, item.name, {x, 14}, c.font_scale, ink);
    x -= 18;
    cv::line(img, {x, 10}, {x + 14, 10}, to_bgr(item.colour), item.thickness, cv::LINE_AA);
    x -= 8;
  }
  return img;
}

}  // namespace sigtrack::viewer
