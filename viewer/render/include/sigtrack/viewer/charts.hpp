#pragma once
// The viewer's pictures (paper 1 §3 and Fig. 5): pure functions from a ViewState to a cv::Mat
// (8-bit BGR). No I/O, no clock: the state's now_ns is the moment drawn.
//
// Radar chart: a top view in the world frame with the robot at the centre. Azimuth 0 (world
// forward, REP 103 x axis) points up and positive azimuth is counter-clockwise, so +90° (the
// robot's initial left, y axis) is to the left of the centre: a direction θ at radius r is drawn
// at (cx − r·sin θ, cy − r·cos θ). The camera's field of view is a wide light sector centred on
// the body yaw, each sound direction a narrow dark sector (Fig. 5).
//
// Stream chart: time runs left to right over the last history_ms (now at the right edge),
// azimuth bottom (azimuth_min_deg) to top (azimuth_max_deg). Thin lines for single streams in
// their kind's colour, thick lines for association streams (Fig. 5), the body direction as a
// line and the focus of attention as dots along it.

#include <opencv2/core.hpp>

#include "sigtrack/viewer/viewer_config.hpp"
#include "sigtrack/viewer/viewer_model.hpp"

namespace sigtrack::viewer {

cv::Scalar to_bgr(const Colour& c);
Colour kind_colour(const Palette& p, v1::StreamKind kind);

cv::Mat render_radar(const ViewState& state, const ViewerConfig& config);
cv::Mat render_stream_chart(const ViewState& state, const ViewerConfig& config);
cv::Mat render_status_strip(const ViewState& state, const ViewerConfig& config, int width_px);
// The charts the configuration names side by side (radar left), the status strip below.
cv::Mat render_dashboard(const ViewState& state, const ViewerConfig& config);

}  // namespace sigtrack::viewer
