// The radar chart's pixels for known states (issue 10, "Tests"): sound directions darken their
// sector only, the camera's field follows the body yaw, the world frame has +azimuth to the left.
#include <gtest/gtest.h>

#include "pixels.hpp"
#include "sigtrack/viewer/charts.hpp"

namespace sigtrack::viewer {
namespace {

using test::bgr;
using test::luminance;
using test::radar_pixel;

// 0.6 of the rim lies between the 1.5 m and 2 m rings (range 3 m, rings every 0.5 m), away from
// grid lines, and well inside a 6° sector: its half width there is 0.6·212·sin 3° ≈ 6.7 px.
constexpr double kSampleRadius = 0.6;

v1::Stream sound_stream(std::uint64_t id, double azimuth_deg) {
  v1::Stream s;
  s.set_id(id);
  s.set_kind(v1::STREAM_SOUND);
  s.set_azimuth_deg(azimuth_deg);
  s.set_state(v1::STREAM_ACTIVE);
  return s;
}

cv::Vec3b at(const cv::Mat& img, cv::Point p) { return img.at<cv::Vec3b>(p); }

TEST(Radar, SoundStreamAtPlus45DarkensThatSectorOnly) {
  ViewerConfig cfg;
  ViewState state;
  state.has_body_yaw = true;
  const auto before = render_radar(state, cfg);
  state.streams.push_back(sound_stream(1, 45.0));
  const auto img = render_radar(state, cfg);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.rows, cfg.radar.size_px);
  const auto plus = radar_pixel(cfg.radar, 45.0, kSampleRadius);
  const auto minus = radar_pixel(cfg.radar, -45.0, kSampleRadius);
  EXPECT_LT(plus.x, img.cols / 2) << "+45° must be on the left (counter-clockwise)";
  EXPECT_EQ(at(img, plus), bgr(cfg.colours.sound_sector));
  EXPECT_LT(luminance(at(img, plus)), 100.0);
  EXPECT_GT(luminance(at(before, plus)), 180.0);  // it was not dark before the stream
  EXPECT_GT(luminance(at(img, minus)), 180.0);    // the mirror direction stays light
  // Darker along the whole ray, not just at one radius.
  for (double f : {0.3, 0.45, 0.75, 0.85})
    EXPECT_LT(luminance(at(img, radar_pixel(cfg.radar, 45.0, f))), 100.0) << f;
  // 20° off the sound direction (outside its 6° sector) is not darkened.
  EXPECT_GT(luminance(at(img, radar_pixel(cfg.radar, 25.0, kSampleRadius))), 180.0);
}

TEST(Radar, WorldFrameConventionPlus90IsLeftAndZeroIsUp) {
  ViewerConfig cfg;
  ViewState state;
  state.streams.push_back(sound_stream(1, 90.0));
  const auto img = render_radar(state, cfg);
  const int c = cfg.radar.size_px / 2;
  const int r = static_cast<int>(kSampleRadius * (c - cfg.radar.margin_px));
  EXPECT_LT(luminance(at(img, {c - r, c})), 100.0);  // left of the robot
  EXPECT_GT(luminance(at(img, {c + r, c})), 180.0);  // right
  ViewState front;
  front.streams.push_back(sound_stream(1, 0.0));
  // 0° = forward = up; 5 px beside the 0° spoke and the 3 px body arrow (both drawn along 0°
  // here), still inside the sector (half width 6.7 px at this radius).
  const auto up = render_radar(front, cfg);
  EXPECT_EQ(at(up, {c + 5, c - r}), bgr(cfg.colours.sound_sector));
  EXPECT_GT(luminance(at(up, {c + 5, c + r})), 180.0);  // behind stays light
}

TEST(Radar, CameraFieldFollowsTheBodyYaw) {
  ViewerConfig cfg;  // camera field 60° wide
  ViewState state;
  state.has_body_yaw = true;
  state.body_yaw_deg = 0;
  const auto ahead = render_radar(state, cfg);
  // 10° off the body direction is inside the ±30° field; 100° is outside.
  EXPECT_EQ(at(ahead, radar_pixel(cfg.radar, 10.0, 0.45)), bgr(cfg.colours.camera_field));
  EXPECT_EQ(at(ahead, radar_pixel(cfg.radar, 100.0, 0.45)), bgr(cfg.colours.background));
  state.body_yaw_deg = 90;  // the robot turned to its left
  const auto left = render_radar(state, cfg);
  EXPECT_EQ(at(left, radar_pixel(cfg.radar, 100.0, 0.45)), bgr(cfg.colours.camera_field));
  EXPECT_EQ(at(left, radar_pixel(cfg.radar, 10.0, 0.45)), bgr(cfg.colours.background));
  // The field's edges: 25° off the body is in, 35° off is out (half width 30°).
  EXPECT_EQ(at(left, radar_pixel(cfg.radar, 90 + 25.0, 0.45)), bgr(cfg.colours.camera_field));
  EXPECT_EQ(at(left, radar_pixel(cfg.radar, 90 + 35.0, 0.45)), bgr(cfg.colours.background));
  EXPECT_EQ(at(left, radar_pixel(cfg.radar, 90 - 25.0, 0.45)), bgr(cfg.colours.camera_field));
  EXPECT_EQ(at(left, radar_pixel(cfg.radar, 90 - 35.0, 0.45)), bgr(cfg.colours.background));
  // The body arrow points along the yaw: body colour on its ray.
  EXPECT_EQ(at(left, radar_pixel(cfg.radar, 90.0, 0.3)), bgr(cfg.colours.body));
}

TEST(Radar, FaceStreamIsMarkedAtItsDistance) {
  ViewerConfig cfg;
  ViewState state;
  v1::Stream face;
  face.set_id(7);
  face.set_kind(v1::STREAM_FACE);
  face.set_azimuth_deg(-30.0);
  face.set_distance_m(1.5);  // half the 3 m range
  face.set_state(v1::STREAM_ACTIVE);
  state.streams.push_back(face);
  const auto img = render_radar(state, cfg);
  EXPECT_EQ(at(img, radar_pixel(cfg.radar, -30.0, 0.5)), bgr(cfg.colours.face));
  // Not at the rim, not at the mirror direction.
  EXPECT_NE(at(img, radar_pixel(cfg.radar, -30.0, 0.9)), bgr(cfg.colours.face));
  EXPECT_NE(at(img, radar_pixel(cfg.radar, 30.0, 0.5)), bgr(cfg.colours.face));
}

int count_colour(const cv::Mat& img, const Colour& c) {
  cv::Mat mask;
  const cv::Scalar s(c.b, c.g, c.r);
  cv::inRange(img, s, s, mask);
  return cv::countNonZero(mask);
}

TEST(Radar, AssociationStreamIsHighlightedAndFocusIsMarked) {
  ViewerConfig cfg;
  ViewState state;
  v1::Stream a;
  a.set_id(9);
  a.set_kind(v1::STREAM_ASSOCIATION);
  a.set_azimuth_deg(60.0);
  a.set_distance_m(1.5);
  a.set_state(v1::STREAM_ACTIVE);
  auto* l = a.add_labels();
  l->set_name("alice");
  l->set_probability(0.9);
  state.streams.push_back(a);
  const auto no_focus = render_radar(state, cfg);
  EXPECT_EQ(count_colour(no_focus, cfg.colours.focus), 0);
  // The highlight ring: association colour at the ring's radius around the mark.
  const auto centre = test::radar_pixel(cfg.radar, 60.0, 0.5);
  EXPECT_EQ(at(no_focus, centre + cv::Point(0, cfg.radar.association_ring_px)),
            bgr(cfg.colours.association));
  EXPECT_GT(count_colour(no_focus, cfg.colours.association), 100);
  state.focus_stream_id = 9;
  const auto focus = render_radar(state, cfg);
  EXPECT_GT(count_colour(focus, cfg.colours.focus), 100);
  EXPECT_EQ(at(focus, centre + cv::Point(0, cfg.radar.focus_ring_px)), bgr(cfg.colours.focus));
  // The focus line runs from the robot to the stream.
  EXPECT_EQ(at(focus, test::radar_pixel(cfg.radar, 60.0, 0.25)), bgr(cfg.colours.focus));
}

TEST(Dashboard, ChartsSideBySideStatusBelow) {
  ViewerConfig cfg;
  ViewState state;
  const auto img = render_dashboard(state, cfg);
  EXPECT_EQ(img.cols, cfg.radar.size_px + cfg.stream.width_px);
  EXPECT_EQ(img.rows, std::max(cfg.radar.size_px, cfg.stream.height_px) + cfg.status.height_px);
  cfg.show_stream_chart = false;
  EXPECT_EQ(render_dashboard(state, cfg).cols, cfg.radar.size_px);
}

TEST(StatusStrip, AliveAndDownNodes) {
  ViewerConfig cfg;
  ViewState state;
  state.now_ns = 10'000'000'000;
  state.nodes["sound"].last_status_ns = 9'500'000'000;   // 0.5 s ago: alive
  state.nodes["vision"].last_status_ns = 2'000'000'000;  // 8 s ago: down (timeout 3 s)
  const auto img = render_status_strip(state, cfg, 1000);
  EXPECT_GT(count_colour(img, cfg.colours.alive), 10);
  EXPECT_GT(count_colour(img, cfg.colours.dead), 10);
  state.nodes.erase("vision");
  EXPECT_EQ(count_colour(render_status_strip(state, cfg, 1000), cfg.colours.dead), 0);
}

}  // namespace
}  // namespace sigtrack::viewer
