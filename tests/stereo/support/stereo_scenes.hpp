#pragma once
// Simulated stereo scenes for the Stereo Vision tests: people standing at chosen distances and
// azimuths from a robot (in the frame of its body at yaw 0; the render may turn it), rendered by
// sim/video (the pair and its ground-truth disparity, rendered from two cameras ±baseline/2 along
// the body's y axis). The ground truth of each person is the scene's own (sim/truth: horizontal
// distance from the body origin to the head point, body azimuth), so the tests compare against the
// simulator's geometry, never against the stereo module's output.

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/truth.hpp"
#include "sigtrack/sim/video.hpp"
#include "sigtrack/stereo/calibration.hpp"

namespace sigtrack::stereo::testing {

struct PersonAt {
  double distance_m = 2.0;   // horizontal, from the body origin (the head centre)
  double azimuth_deg = 0.0;  // body frame, positive to the left
  bool arm_out = false;
  int face_subject = 1;  // ORL subject s<N>, image 6 (held out from enrolment)
};

// The room and where the robot stands in it. By default a 6 × 5 × 2.7 m room with the robot at
// (1.0, 2.5) looking along +x; paper 1's room (3 × 3 × 2 m, the robot 0.4 m from a wall at
// (0.4, 1.5)) puts walls next to the people. Either way the bundled scenes' camera (640×480,
// 60°) and a 12 cm baseline.
struct RoomAt {
  double length_m = 6.0;
  double width_m = 5.0;
  double height_m = 2.7;
  double robot_x_m = 1.0;
  double robot_y_m = 2.5;
};

inline RoomAt paper1_room() { return {3.0, 3.0, 2.0, 0.4, 1.5}; }

inline std::string scene_yaml(const std::vector<PersonAt>& people, std::uint64_t seed,
                              double duration_s, double baseline_m, const RoomAt& room = {}) {
  const auto num = [](double x) { return std::to_string(x); };
  std::string y = "duration_s: " + std::to_string(duration_s) + "\nseed: " + std::to_string(seed) +
                  "\nroom: {size_m: [" + num(room.length_m) + ", " + num(room.width_m) + ", " +
                  num(room.height_m) + "], rt60_s: 0.3, noise_level_db: 30}\nrobot:\n" +
                  "  position_m: [" + num(room.robot_x_m) + ", " + num(room.robot_y_m) + "]" +
                  R"(
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics:
    left_ear: [0.0, 0.09, 0.0]
    right_ear: [0.0, -0.09, 0.0]
    inner_left: [-0.04, 0.05, -0.02]
    inner_right: [-0.04, -0.05, -0.02]
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 10}
  stereo: {baseline_m: )" +
                  std::to_string(baseline_m) +
                  R"(}
people:
)";
  for (std::size_t i = 0; i < people.size(); ++i) {
    const auto& p = people[i];
    const double a = geometry::deg_to_rad(p.azimuth_deg);
    const double x = room.robot_x_m + p.distance_m * std::cos(a);
    const double yy = room.robot_y_m + p.distance_m * std::sin(a);
    y += "  - name: p" + std::to_string(i + 1) + "\n";
    y += "    face_images: [$SIG_DATA_DIR/data/orl_faces/s" + std::to_string(p.face_subject) +
         "/6.pgm]\n";
    y += "    voice: [/usr/share/sounds/alsa/Front_Center.wav]\n";
    y += "    face_width_m: 0.16\n    f0_hz: 120\n    head_height_m: 1.6\n";
    y += "    trajectory: [{t_s: 0.0, x_m: " + std::to_string(x) + ", y_m: " + std::to_string(yy) +
         "}]\n";
    y += "    speaking: []\n    looking_away: []\n";
    y += p.arm_out ? "    arm_out: [{start_s: 0.0, end_s: " + std::to_string(duration_s) + "}]\n"
                   : "    arm_out: []\n";
  }
  if (people.empty()) y += "  []\n";
  y += "body_yaw: []\noccluders: []\n";
  return y;
}

// Throws with the folder to set when the ORL faces are missing (never a silent pass).
inline sim::Scene make_scene(const std::vector<PersonAt>& people, std::uint64_t seed = 11,
                             double duration_s = 1.0, double baseline_m = 0.12,
                             const RoomAt& room = {}) {
  const auto data = sim::default_data_dir();
  if (data.empty() || !std::filesystem::exists(data / "data/orl_faces/s1/6.pgm"))
    throw std::runtime_error(
        "ORL faces missing: set SIG_DATA_DIR to the shared folder holding data/orl_faces "
        "(DATA.md)");
  return sim::load_scene_string(scene_yaml(people, seed, duration_s, baseline_m, room),
                                "stereo-test", std::filesystem::current_path());
}

// The scene's ideal rectified rig (what a perfect calibration of the simulated cameras gives).
inline StereoCalibration scene_calibration(const sim::Scene& scene) {
  return ideal_calibration({scene.robot.camera.width_px, scene.robot.camera.height_px},
                           scene.robot.camera.hfov_deg, scene.robot.stereo_baseline_m);
}

inline sim::StereoFrame render(const sim::Scene& scene, double t_s = 0.0,
                               sim::VideoOptions options = {}) {
  return sim::render_stereo_pair(scene, t_s, 0.0, sim::FaceImages::load(scene), options);
}

// Truth of person i at t (horizontal distance, body azimuth), from sim/truth.
inline sim::PersonTruth truth_of(const sim::Scene& scene, std::size_t i, double t_s = 0.0,
                                 double body_yaw_deg = 0.0) {
  return sim::truth_at(scene, t_s, body_yaw_deg).people.at(i);
}

}  // namespace sigtrack::stereo::testing
