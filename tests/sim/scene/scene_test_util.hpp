#pragma once
// A small valid scene for the scene and truth tests, written into a TempDir with stand-in files.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "../../support/temp_dir.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::sim::testing {

// Room 6 × 5 × 3 m; the robot at (1, 2.5) looking along +x; Alice 2 m ahead, Bob to the left.
inline constexpr std::string_view kBaseScene = R"(duration_s: 10
seed: 7
room: {size_m: [6, 5, 3], rt60_s: 0.3, noise_level_db: 30}
robot:
  position_m: [1.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics:
    left_ear: [0, 0.09, 0]
    right_ear: [0, -0.09, 0]
    inner_left: [-0.05, 0.04, -0.02]
    inner_right: [-0.05, -0.04, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
people:
  - name: alice
    face_images: [faces/alice.pgm]
    voice: [voice/alice.wav]
    face_width_m: 0.16
    f0_hz: 210
    trajectory:
      - {t_s: 0, x_m: 3.0, y_m: 2.5}
      - {t_s: 4, x_m: 3.0, y_m: 4.5}
    speaking:
      - {start_s: 1, end_s: 3}
      - {start_s: 5, end_s: 8}
    looking_away:
      - {start_s: 2, end_s: 2.5}
    arm_out: []
  - name: bob
    face_images: [faces/bob.pgm]
    voice: [voice/bob.wav]
    face_width_m: 0.17
    f0_hz: 120
    trajectory:
      - {t_s: 0, x_m: 1.0, y_m: 4.5}
body_yaw:
  - {t_s: 0, yaw_deg: 0}
  - {t_s: 5, yaw_deg: 30}
occluders: []
)";

// Writes the stand-in face and voice files the base scene names (their content is not read).
inline void write_media(const sigtrack::testing::TempDir& dir) {
  for (const char* f : {"faces/alice.pgm", "faces/bob.pgm", "voice/alice.wav", "voice/bob.wav"}) {
    dir.write(f, "stand-in");
  }
}

// `text` with the first `from` replaced by `to`; fails the test if `from` is not there.
inline std::string replaced(std::string_view text, std::string_view from, std::string_view to) {
  std::string s(text);
  const auto at = s.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "not in the scene: " << from;
    return s;
  }
  s.replace(at, from.size(), to);
  return s;
}

// 1-based line of the first occurrence of `needle`.
inline int line_of(std::string_view text, std::string_view needle) {
  const auto at = text.find(needle);
  if (at == std::string_view::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

template <class F>
config::ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const config::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return config::ConfigError("", 0, 0, "", "");
}

}  // namespace sigtrack::sim::testing
