#pragma once
// The viewer's parameters (config/viewer.yaml, section `viewer`). The papers give the viewer no
// numbers (paper 1 §3, Fig. 5 shows only screen shots): every default below is ours and the YAML
// file says why. Plain types only, so the model and the renderer share them without OpenCV.

#include <cstdint>
#include <string>

namespace sigtrack::viewer {

// An sRGB colour, 0..255 per channel (written "#rrggbb" in the file).
struct Colour {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Colour&) const = default;
};

struct Palette {
  Colour background{255, 255, 255};
  Colour grid{200, 200, 200};
  Colour text{20, 20, 20};
  Colour camera_field{225, 240, 255};  // paper 1 Fig. 5: "a wide-light sector"
  Colour stereo_field{205, 225, 250};  // stereo's narrower field inside the camera's
  Colour sound_sector{60, 60, 60};     // paper 1 Fig. 5: "a narrow-dark sector"
  Colour sound_event{150, 150, 150};   // a raw sound event not (yet) in a stream
  Colour sound{200, 40, 40};           // stream kinds (stream chart lines, radar marks)
  Colour face{30, 120, 220};
  Colour speaker{150, 60, 200};
  Colour stereo{20, 160, 80};
  Colour association{240, 140, 0};
  Colour body{0, 0, 0};
  Colour focus{230, 0, 120};
  Colour alive{30, 170, 60};
  Colour dead{210, 30, 30};
};

struct RadarStyle {
  int size_px = 480;                  // the square radar chart
  int margin_px = 28;                 // between the rim and the edge (direction labels)
  double range_m = 3.0;               // distance at the rim
  double ring_step_m = 0.5;           // distance rings
  double camera_fov_deg = 60.0;       // face.yaml camera.hfov_deg
  double stereo_fov_deg = 60.0;       // stereo.yaml hfov_deg
  double sound_sector_deg = 6.0;      // width of a sound direction's sector
  double sound_event_hold_ms = 500;   // a raw sound event stays drawn this long
  double visual_hold_ms = 500;        // raw faces / stereo objects stay drawn this long
  double no_distance_fraction = 0.9;  // streams without a distance are drawn at this × rim
  int mark_radius_px = 7;
  int association_ring_px = 13;  // highlight ring of an association stream
  int focus_ring_px = 19;
  int body_line_px = 3;
  int focus_line_px = 3;
  double font_scale = 0.45;
};

struct StreamChartStyle {
  int width_px = 720;
  int height_px = 480;        // = radar size, side by side
  double history_ms = 40000;  // the last N ms scroll through the chart
  double azimuth_min_deg = -180;
  double azimuth_max_deg = 180;
  double azimuth_grid_deg = 45;
  double time_grid_ms = 5000;
  double gap_ms = 600;     // a stream missing longer than this breaks its line (keep-alive 500 ms)
  int stream_line_px = 1;  // paper 1 Fig. 5: "a thin line indicates auditory or visual stream"
  int association_line_px = 5;  // "a thick line indicates an associated stream"
  int body_line_px = 2;
  int focus_dot_px = 2;
  double focus_mark_ms = 400;  // one focus dot per this much time, so the line under it shows
  int margin_left_px = 44;
  int margin_bottom_px = 22;
  double font_scale = 0.4;
};

struct StatusStyle {
  int height_px = 130;
  int row_height_px = 16;
  double node_timeout_ms = 3000;  // a node whose last status is older is "down"
  double font_scale = 0.4;
};

struct ViewerConfig {
  bool show_radar = true;
  bool show_stream_chart = true;
  Palette colours;
  RadarStyle radar;
  StreamChartStyle stream;
  StatusStyle status;
};

}  // namespace sigtrack::viewer

namespace sigtrack::viewer {

// Where the frames go (config/viewer.yaml, section `output`); read by the app and the output part.
struct OutputSettings {
  double redraw_hz = 10;                 // window and live video: association's 100 ms sync grid
  double video_fps = 10;                 // frames per second of log / run time in the video
  std::string video_fourcc = "mp4v";     // for .mp4; Debian's OpenCV 4.6 (FFmpeg) writes it
  std::string fallback_fourcc = "MJPG";  // .avi when the first choice cannot be opened
  double png_every_ms = 0;               // 0: no periodic PNGs
  std::string window_title = "sig-viewer";
  std::string headless_video = "sig-viewer.avi";  // default video with no DISPLAY
  double progress_every_s = 10;                   // offline: a progress line per this much log time
};

}  // namespace sigtrack::viewer
