#include "sigtrack/viewer/viewer_config_loader.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace sigtrack::viewer {

Colour parse_colour(const config::Section& section, std::string_view key, Colour default_value) {
  const auto text = section.optional<std::string>(key);
  if (!text) return default_value;
  std::string hex = *text;
  if (!hex.empty() && hex.front() == '#') hex.erase(0, 1);
  const bool ok = hex.size() == 6 && std::all_of(hex.begin(), hex.end(), [](unsigned char c) {
                    return std::isxdigit(c) != 0;
                  });
  if (!ok) throw section.error(key, "expected a colour \"#rrggbb\", got \"" + *text + "\"");
  const auto channel = [&](int i) {
    return static_cast<std::uint8_t>(
        std::stoi(hex.substr(static_cast<std::size_t>(2 * i), 2), nullptr, 16));
  };
  return Colour{channel(0), channel(1), channel(2)};
}

namespace {

Palette load_palette(const config::Section& s) {
  Palette p;
  p.background = parse_colour(s, "background", p.background);
  p.grid = parse_colour(s, "grid", p.grid);
  p.text = parse_colour(s, "text", p.text);
  p.camera_field = parse_colour(s, "camera_field", p.camera_field);
  p.stereo_field = parse_colour(s, "stereo_field", p.stereo_field);
  p.sound_sector = parse_colour(s, "sound_sector", p.sound_sector);
  p.sound_event = parse_colour(s, "sound_event", p.sound_event);
  p.sound = parse_colour(s, "sound", p.sound);
  p.face = parse_colour(s, "face", p.face);
  p.speaker = parse_colour(s, "speaker", p.speaker);
  p.stereo = parse_colour(s, "stereo", p.stereo);
  p.association = parse_colour(s, "association", p.association);
  p.body = parse_colour(s, "body", p.body);
  p.focus = parse_colour(s, "focus", p.focus);
  p.alive = parse_colour(s, "alive", p.alive);
  p.dead = parse_colour(s, "dead", p.dead);
  return p;
}

RadarStyle load_radar(const config::Section& s) {
  RadarStyle r;
  r.size_px = s.get_in_range<int>("size_px", r.size_px, 120, 4096);
  r.margin_px = s.get_in_range<int>("margin_px", r.margin_px, 0, r.size_px / 4);
  r.range_m = s.get_in_range<double>("range_m", r.range_m, 0.1, 100.0);
  r.ring_step_m = s.get_in_range<double>("ring_step_m", r.ring_step_m, 0.01, r.range_m);
  r.camera_fov_deg = s.get_in_range<double>("camera_fov_deg", r.camera_fov_deg, 1.0, 360.0);
  r.stereo_fov_deg = s.get_in_range<double>("stereo_fov_deg", r.stereo_fov_deg, 0.0, 360.0);
  r.sound_sector_deg = s.get_in_range<double>("sound_sector_deg", r.sound_sector_deg, 0.5, 90.0);
  r.sound_event_hold_ms =
      s.get_in_range<double>("sound_event_hold_ms", r.sound_event_hold_ms, 0.0, 60'000.0);
  r.visual_hold_ms = s.get_in_range<double>("visual_hold_ms", r.visual_hold_ms, 0.0, 60'000.0);
  r.no_distance_fraction =
      s.get_in_range<double>("no_distance_fraction", r.no_distance_fraction, 0.1, 1.0);
  r.mark_radius_px = s.get_in_range<int>("mark_radius_px", r.mark_radius_px, 1, 100);
  r.association_ring_px = s.get_in_range<int>("association_ring_px", r.association_ring_px, 1, 200);
  r.focus_ring_px = s.get_in_range<int>("focus_ring_px", r.focus_ring_px, 1, 200);
  r.body_line_px = s.get_in_range<int>("body_line_px", r.body_line_px, 1, 50);
  r.focus_line_px = s.get_in_range<int>("focus_line_px", r.focus_line_px, 1, 50);
  r.font_scale = s.get_in_range<double>("font_scale", r.font_scale, 0.1, 5.0);
  return r;
}

StreamChartStyle load_stream(const config::Section& s) {
  StreamChartStyle c;
  c.width_px = s.get_in_range<int>("width_px", c.width_px, 160, 8192);
  c.height_px = s.get_in_range<int>("height_px", c.height_px, 120, 4096);
  c.history_ms = s.get_in_range<double>("history_ms", c.history_ms, 100.0, 3'600'000.0);
  c.azimuth_min_deg = s.get_in_range<double>("azimuth_min_deg", c.azimuth_min_deg, -180.0, 179.0);
  c.azimuth_max_deg =
      s.get_in_range<double>("azimuth_max_deg", c.azimuth_max_deg, c.azimuth_min_deg + 1.0, 180.0);
  c.azimuth_grid_deg = s.get_in_range<double>("azimuth_grid_deg", c.azimuth_grid_deg, 1.0, 360.0);
  c.time_grid_ms = s.get_in_range<double>("time_grid_ms", c.time_grid_ms, 10.0, 3'600'000.0);
  c.gap_ms = s.get_in_range<double>("gap_ms", c.gap_ms, 1.0, 60'000.0);
  c.stream_line_px = s.get_in_range<int>("stream_line_px", c.stream_line_px, 1, 50);
  c.association_line_px = s.get_in_range<int>("association_line_px", c.association_line_px, 1, 50);
  if (c.association_line_px <= c.stream_line_px)
    throw s.error("association_line_px",
                  "must be thicker than stream_line_px (paper 1 Fig. 5: thick = associated)");
  c.body_line_px = s.get_in_range<int>("body_line_px", c.body_line_px, 1, 50);
  c.focus_dot_px = s.get_in_range<int>("focus_dot_px", c.focus_dot_px, 1, 50);
  c.focus_mark_ms = s.get_in_range<double>("focus_mark_ms", c.focus_mark_ms, 0.0, 60'000.0);
  c.margin_left_px = s.get_in_range<int>("margin_left_px", c.margin_left_px, 0, c.width_px / 2);
  c.margin_bottom_px =
      s.get_in_range<int>("margin_bottom_px", c.margin_bottom_px, 0, c.height_px / 2);
  c.font_scale = s.get_in_range<double>("font_scale", c.font_scale, 0.1, 5.0);
  return c;
}

StatusStyle load_status(const config::Section& s) {
  StatusStyle st;
  st.height_px = s.get_in_range<int>("height_px", st.height_px, 0, 4096);
  st.row_height_px = s.get_in_range<int>("row_height_px", st.row_height_px, 8, 200);
  st.node_timeout_ms =
      s.get_in_range<double>("node_timeout_ms", st.node_timeout_ms, 1.0, 3'600'000.0);
  st.font_scale = s.get_in_range<double>("font_scale", st.font_scale, 0.1, 5.0);
  return st;
}

}  // namespace

ViewerConfig load_viewer_config(const config::Section& viewer) {
  ViewerConfig c;
  if (const auto charts = viewer.optional<std::vector<std::string>>("charts")) {
    c.show_radar = c.show_stream_chart = false;
    for (std::size_t i = 0; i < charts->size(); ++i) {
      const auto& name = (*charts)[i];
      if (name == "radar") {
        c.show_radar = true;
      } else if (name == "stream") {
        c.show_stream_chart = true;
      } else {
        throw viewer.error_at_element("charts", i,
                                      "expected \"radar\" or \"stream\", got \"" + name + "\"");
      }
    }
    if (!c.show_radar && !c.show_stream_chart)
      throw viewer.error("charts", "name at least one chart: [radar, stream]");
  }
  if (const auto s = viewer.optional_section("colours")) c.colours = load_palette(*s);
  if (const auto s = viewer.optional_section("radar")) c.radar = load_radar(*s);
  if (const auto s = viewer.optional_section("stream")) c.stream = load_stream(*s);
  if (const auto s = viewer.optional_section("status")) c.status = load_status(*s);
  return c;
}

OutputSettings load_output_settings(const config::Section& s) {
  OutputSettings o;
  o.redraw_hz = s.get_in_range<double>("redraw_hz", o.redraw_hz, 0.1, 240.0);
  o.video_fps = s.get_in_range<double>("video_fps", o.video_fps, 0.1, 240.0);
  o.video_fourcc = s.get("video_fourcc", o.video_fourcc);
  o.fallback_fourcc = s.get("fallback_fourcc", o.fallback_fourcc);
  for (const auto* key : {"video_fourcc", "fallback_fourcc"}) {
    const auto& v = std::string_view(key) == "video_fourcc" ? o.video_fourcc : o.fallback_fourcc;
    if (v.size() != 4) throw s.error(key, "expected four characters (a FOURCC such as MJPG)");
  }
  o.png_every_ms = s.get_in_range<double>("png_every_ms", o.png_every_ms, 0.0, 86'400'000.0);
  o.window_title = s.get("window_title", o.window_title);
  o.headless_video = s.get("headless_video", o.headless_video);
  o.progress_every_s = s.get_in_range<double>("progress_every_s", o.progress_every_s, 0.1, 1e6);
  return o;
}

}  // namespace sigtrack::viewer
