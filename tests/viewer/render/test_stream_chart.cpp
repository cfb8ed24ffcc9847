// The stream chart's pixels (issue 10, "Tests"): an association stream is drawn thicker than a
// single stream, time scrolls right to left, +azimuth is up.
#include <gtest/gtest.h>

#include "pixels.hpp"
#include "sigtrack/viewer/charts.hpp"

namespace sigtrack::viewer {
namespace {

using test::bgr;
using test::colour_distance;

constexpr Nanos kMs = 1'000'000;

// The chart's plot area by hand from the config: top 20 px (title row), right margin 10 px.
struct Plot {
  const StreamChartStyle& c;
  double left() const { return c.margin_left_px; }
  double right() const { return c.width_px - 10; }
  double top() const { return 20; }
  double bottom() const { return c.height_px - c.margin_bottom_px; }
  int y(double az) const {
    return static_cast<int>(
        std::lround(top() + (c.azimuth_max_deg - az) / (c.azimuth_max_deg - c.azimuth_min_deg) *
                                (bottom() - top())));
  }
  int x(double seconds_ago) const {
    return static_cast<int>(
        std::lround(right() - seconds_ago * 1000.0 / c.history_ms * (right() - left())));
  }
};

void add_constant_track(ViewState& s, std::uint64_t id, v1::StreamKind kind, double az, Nanos from,
                        Nanos to) {
  auto& t = s.tracks[id];
  t.id = id;
  t.kind = kind;
  for (Nanos time = from; time <= to; time += 100 * kMs) t.samples.push_back({time, az});
}

// Pixels in column x within ±12 px of row y that are close to `colour` (anti-aliased edges
// blend with the background: half way counts, distance below 60 of 441).
int thickness_at(const cv::Mat& img, int x, int y, const Colour& colour) {
  int n = 0;
  for (int yy = y - 12; yy <= y + 12; ++yy)
    if (colour_distance(img.at<cv::Vec3b>(yy, x), bgr(colour)) < 60) ++n;
  return n;
}

TEST(StreamChart, AssociationStreamIsThickerThanASingleStream) {
  ViewerConfig cfg;
  ViewState state;
  state.now_ns = 20'000 * kMs;
  // A face stream at +30° and an association stream at -60°, both over the last 10 s.
  add_constant_track(state, 1, v1::STREAM_FACE, 30.0, 10'000 * kMs, 20'000 * kMs);
  add_constant_track(state, 2, v1::STREAM_ASSOCIATION, -60.0, 10'000 * kMs, 20'000 * kMs);
  const auto img = render_stream_chart(state, cfg);
  Plot p{cfg.stream};
  const int x = p.x(5.0);  // 5 s ago
  const int single = thickness_at(img, x, p.y(30.0), cfg.colours.face);
  const int assoc = thickness_at(img, x, p.y(-60.0), cfg.colours.association);
  EXPECT_GE(single, 1);
  EXPECT_LE(single, cfg.stream.stream_line_px + 1);
  EXPECT_GE(assoc, cfg.stream.association_line_px - 1);
  EXPECT_GT(assoc, single + 2);
  // Each at its own azimuth only: +30 above -60, nothing of the face's colour at -60.
  EXPECT_LT(p.y(30.0), p.y(-60.0));
  EXPECT_EQ(thickness_at(img, x, p.y(-60.0), cfg.colours.face), 0);
}

TEST(StreamChart, TimeScrollsNowAtTheRightEdge) {
  ViewerConfig cfg;
  cfg.stream.history_ms = 10'000;
  ViewState state;
  state.now_ns = 30'000 * kMs;
  // A sound stream heard from 25 s to 28 s: 5 s to 2 s ago.
  add_constant_track(state, 3, v1::STREAM_SOUND, 100.0, 25'000 * kMs, 28'000 * kMs);
  const auto img = render_stream_chart(state, cfg);
  Plot p{cfg.stream};
  const int y = p.y(100.0);
  EXPECT_GE(thickness_at(img, p.x(3.5), y, cfg.colours.sound), 1);  // inside the span
  EXPECT_EQ(thickness_at(img, p.x(1.0), y, cfg.colours.sound), 0);  // after it ended
  EXPECT_EQ(thickness_at(img, p.x(7.0), y, cfg.colours.sound), 0);  // before it began
  // Ten seconds later the same span has scrolled out of the chart.
  state.now_ns = 45'000 * kMs;
  const auto later = render_stream_chart(state, cfg);
  int sound_pixels = 0;
  for (int x = static_cast<int>(p.left()) + 1; x < static_cast<int>(p.right()); ++x)
    sound_pixels += thickness_at(later, x, y, cfg.colours.sound);
  EXPECT_EQ(sound_pixels, 0);
}

TEST(StreamChart, BodyDirectionAndFocusAreDrawn) {
  ViewerConfig cfg;
  ViewState state;
  state.now_ns = 10'000 * kMs;
  for (Nanos t = 0; t <= 10'000 * kMs; t += 1000 * kMs) state.body_history.push_back({t, -20.0});
  for (Nanos t = 6000 * kMs; t <= 10'000 * kMs; t += 100 * kMs)
    state.focus_history.push_back({t, 70.0});
  const auto img = render_stream_chart(state, cfg);
  Plot p{cfg.stream};
  EXPECT_GE(thickness_at(img, p.x(5.0), p.y(-20.0), cfg.colours.body), 1);
  EXPECT_GE(thickness_at(img, p.x(2.0), p.y(70.0), cfg.colours.focus), 1);
  EXPECT_EQ(thickness_at(img, p.x(6.0), p.y(70.0), cfg.colours.focus), 0);  // focus began 4 s ago
}

TEST(StreamChart, GapBreaksTheLine) {
  ViewerConfig cfg;  // gap 600 ms
  ViewState state;
  state.now_ns = 20'000 * kMs;
  auto& t = state.tracks[4];
  t.kind = v1::STREAM_FACE;
  t.samples.push_back({10'000 * kMs, 0.0});
  t.samples.push_back({10'100 * kMs, 0.0});
  t.samples.push_back({18'000 * kMs, 0.0});  // 7.9 s later: a new fragment
  t.samples.push_back({18'100 * kMs, 0.0});
  const auto img = render_stream_chart(state, cfg);
  Plot p{cfg.stream};
  // y(0) is on the 0° grid line; the face colour is not grey, so the test still separates them.
  EXPECT_EQ(thickness_at(img, p.x(6.0), p.y(0.0), cfg.colours.face), 0);
}

}  // namespace
}  // namespace sigtrack::viewer
