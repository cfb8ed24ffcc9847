// The status strip: which nodes are alive, their cycle times, drops and clock-sync offsets
// (from their NodeStatus messages), and who is talking.
#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "common.hpp"
#include "sigtrack/viewer/charts.hpp"

namespace sigtrack::viewer {

cv::Mat render_status_strip(const ViewState& state, const ViewerConfig& config, int width_px) {
  const auto& s = config.status;
  const auto& p = config.colours;
  cv::Mat img(std::max(1, s.height_px), std::max(1, width_px), CV_8UC3, to_bgr(p.background));
  if (s.height_px <= 0) return img;
  const auto ink = to_bgr(p.text);
  cv::line(img, {0, 0}, {width_px - 1, 0}, to_bgr(p.grid), 1);

  const std::string speaker = state.speaker_name.empty() ? "-" : state.speaker_name;
  detail::text(
      img,
      fmt::format(
          "t = {:.1f} s   events {}   body {:+.1f} deg   focus {}   speaker {}",
          static_cast<double>(state.now_ns) / 1e9, state.events, state.body_yaw_deg,
          state.focus_stream_id == 0 ? std::string("-") : fmt::format("#{}", state.focus_stream_id),
          speaker),
      {6, s.row_height_px}, s.font_scale, ink);

  // Columns as fractions of the width, so the strip fits any window.
  const char* headers[] = {"node",    "state",     "cycle ms", "published",
                           "dropped", "offset ms", "+- ms",    "synced"};
  const double column[] = {0.0, 0.14, 0.26, 0.38, 0.52, 0.64, 0.77, 0.88};
  const auto x_of = [&](int i) { return 6 + static_cast<int>(column[i] * (width_px - 12)); };
  int y = 2 * s.row_height_px + 2;
  for (int i = 0; i < 8; ++i) detail::text(img, headers[i], {x_of(i), y}, s.font_scale, ink, 1);
  cv::line(img, {4, y + 4}, {width_px - 4, y + 4}, to_bgr(p.grid), 1);
  if (state.nodes.empty()) {
    detail::text(img, "no node status received yet", {x_of(0), y + s.row_height_px + 2},
                 s.font_scale, to_bgr(p.grid));
  }
  const auto timeout_ns = static_cast<Nanos>(s.node_timeout_ms * 1e6);
  for (const auto& [name, row] : state.nodes) {
    y += s.row_height_px;
    if (y > s.height_px - 2) break;  // no room for more rows
    const bool alive = state.now_ns - row.last_status_ns <= timeout_ns;
    const auto& st = row.status;
    const auto colour = to_bgr(alive ? p.alive : p.dead);
    cv::circle(img, {x_of(1) + 4, y - 4}, 4, colour, cv::FILLED, cv::LINE_AA);
    const std::string cells[] = {name,
                                 alive ? "alive" : "down",
                                 fmt::format("{:.1f}", st.cycle_time_ms()),
                                 fmt::format("{}", st.events_published()),
                                 fmt::format("{}", st.events_dropped()),
                                 fmt::format("{:+.2f}", st.clock_offset_ms()),
                                 fmt::format("{:.2f}", st.clock_uncertainty_ms()),
                                 st.clock_synced() ? "yes" : "no"};
    for (int i = 0; i < 8; ++i) {
      const int x = i == 1 ? x_of(1) + 12 : x_of(i);
      detail::text(img, cells[i], {x, y}, s.font_scale, i == 1 ? colour : ink);
    }
  }
  return img;
}

cv::Mat render_dashboard(const ViewState& state, const ViewerConfig& config) {
  std::vector<cv::Mat> charts;
  if (config.show_radar) charts.push_back(render_radar(state, config));
  if (config.show_stream_chart) charts.push_back(render_stream_chart(state, config));
  int width = 0;
  int height = 0;
  for (const auto& c : charts) {
    width += c.cols;
    height = std::max(height, c.rows);
  }
  const int status_h = config.status.height_px;
  cv::Mat out(height + status_h, width, CV_8UC3, to_bgr(config.colours.background));
  int x = 0;
  for (const auto& c : charts) {
    c.copyTo(out(cv::Rect(x, 0, c.cols, c.rows)));
    x += c.cols;
  }
  if (status_h > 0) {
    render_status_strip(state, config, width).copyTo(out(cv::Rect(0, height, width, status_h)));
  }
  return out;
}

}  // namespace sigtrack::viewer
