#pragma once
// A small scene for the sig-scene tests: 1 s, a 160 x 120 camera at 10 fps, one talker with a
// real recorded voice, room noise (so the audio depends on the seed) and a turning body.

#include <filesystem>
#include <string>

#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim::testing {

// A real recorded voice (Debian alsa-utils), 1.4 s; a face from ../shared's ORL set.
inline constexpr const char* kSmallSceneVoice = "/usr/share/sounds/alsa/Front_Center.wav";
inline constexpr const char* kSmallSceneMedia =
    "needs the Debian package alsa-utils and ../shared/data/orl_faces (or SIG_DATA_DIR)";

inline bool have_small_scene_media() {
  return std::filesystem::exists(kSmallSceneVoice) && !default_data_dir().empty() &&
         std::filesystem::exists(default_data_dir() / "data/orl_faces/s1/6.pgm");
}

// `events` is put at the end (an `events:` section, or nothing).
inline std::string small_scene_yaml(const std::string& events = "") {
  return std::string(R"(duration_s: 1
seed: 7
room: {size_m: [6, 6, 3], rt60_s: 0.2, noise_level_db: 30}
robot:
  position_m: [2.0, 2.0]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera: {width_px: 160, height_px: 120, hfov_deg: 60, fps: 10}
  stereo: {baseline_m: 0.12}
people:
  - name: talker
    face_images: [$SIG_DATA_DIR/data/orl_faces/s1/6.pgm]
    voice: [)") +
         kSmallSceneVoice + R"(]
    face_width_m: 0.15
    f0_hz: 200
    trajectory: [{t_s: 0.0, x_m: 4.0, y_m: 2.5}]
    speaking: [{start_s: 0.1, end_s: 0.9}]
body_yaw: [{t_s: 0, yaw_deg: 0}, {t_s: 1, yaw_deg: 10}]
)" + events;
}

}  // namespace sigtrack::sim::testing
