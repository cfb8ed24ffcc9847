#pragma once
// A scene for the simulator (issue 3): a box room, the robot, people with trajectories and
// intervals of speaking / looking away / arm out, the body yaw for open-loop scenes, occluders.
// Read from YAML with the config library, so every error names the file, the line and the key.
//
// Room coordinates: a right-handed frame in one corner of the floor, x along the room's length,
// y along its width, z up, metres. The robot's yaw 0 looks along +x; yaw is counter-clockwise.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sigtrack/geometry/geometry.hpp"
#include "sigtrack/sim/event_noise.hpp"

namespace sigtrack::sim {

// [start_s, end_s): a person speaks, looks away or holds an arm out during it.
struct Interval {
  double start_s = 0.0;
  double end_s = 0.0;
  bool contains(double t_s) const { return t_s >= start_s && t_s < end_s; }
};
bool in_any(const std::vector<Interval>& intervals, double t_s);

struct PositionKeyframe {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct YawKeyframe {
  double t_s = 0.0;
  double yaw_deg = 0.0;
};

struct Room {
  std::array<double, 3> size_m{};  // x, y, z
  double rt60_s = 0.0;
  double noise_level_db = 0.0;  // diffuse background noise, dB SPL at the microphones
};

enum class HeadModelKind { kKemar, kSphere };

struct Microphone {
  std::string name;
  geometry::Point3 position_m;  // body frame, origin at the head centre
};

struct CameraSpec {
  int width_px = 640;
  int height_px = 480;
  double hfov_deg = 60.0;
  double fps = 30.0;
  geometry::PinholeCamera model() const;
};

struct Robot {
  HeadModelKind head_model = HeadModelKind::kKemar;
  double sphere_radius_m = geometry::HeadModel::kDefaultRadius_m;
  // Always 4, in this order: left_ear, right_ear, inner_left, inner_right.
  std::vector<Microphone> mics;
  CameraSpec camera;
  double stereo_baseline_m = 0.0;
  double yaw_min_deg = -180.0;
  double yaw_max_deg = 180.0;
  double initial_yaw_deg = 0.0;
  // Where the body stands (x, y) and how high the camera / head centre is (z), in the room.
  double x_m = 0.0;
  double y_m = 0.0;
  double head_height_m = 1.2;

  geometry::StereoRig stereo_rig() const { return {camera.model(), stereo_baseline_m}; }
  geometry::HeadModel sphere() const { return geometry::HeadModel(sphere_radius_m); }
};

struct Person {
  std::string name;
  std::vector<std::filesystem::path> face_images;  // resolved, existing files
  std::vector<std::filesystem::path> voice;        // resolved WAV files, played in order
  double face_width_m = 0.16;
  double f0_hz = 0.0;
  double head_height_m = 1.6;
  std::vector<PositionKeyframe> trajectory;  // at least one
  std::vector<Interval> speaking;
  std::vector<Interval> looking_away;
  std::vector<Interval> arm_out;
};

enum class OccluderKind { kBox, kPole };

// A box is axis-aligned in the room (centre and size); a pole is a vertical cylinder.
struct Occluder {
  OccluderKind kind = OccluderKind::kBox;
  double x_m = 0.0;
  double y_m = 0.0;
  double size_x_m = 0.0;  // box
  double size_y_m = 0.0;  // box
  double radius_m = 0.0;  // pole
  double height_m = 0.0;
};

struct Scene {
  std::filesystem::path source;  // the scene file
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  Room room;
  Robot robot;
  std::vector<Person> people;
  std::vector<YawKeyframe> body_yaw;  // empty: the body stays at robot.initial_yaw_deg
  std::vector<Occluder> occluders;
  // The event level's settings for this scene: SceneOptions::event_defaults with the scene
  // file's optional `events:` section read over them.
  EventNoise events;
};

struct SceneOptions {
  // Where `$SIG_DATA_DIR/...` paths point; empty = default_data_dir().
  std::filesystem::path data_dir;
  // Refuse face images and voice files that do not exist (off only for tests of the parser).
  bool check_files = true;
  // What a scene's `events:` section overrides (a program reads config/sim-events.yaml into it:
  // load_event_noise_file(default_event_noise_file())).
  EventNoise event_defaults;
};

// $SIG_DATA_DIR if set, else <repo>/../shared when that folder exists, else empty.
std::filesystem::path default_data_dir();

// A path written in a scene: `$SIG_DATA_DIR/x` or `${SIG_DATA_DIR}/x` is under `data_dir`,
// an absolute path (e.g. /usr/share/asterisk/sounds/...) is itself, any other is relative to
// `scene_dir`.
std::filesystem::path resolve_scene_path(const std::string& written,
                                         const std::filesystem::path& scene_dir,
                                         const std::filesystem::path& data_dir);

// Reads and validates a scene; throws config::ConfigError placed at the offending value.
Scene load_scene(const std::filesystem::path& path, const SceneOptions& options = {});
Scene load_scene_string(std::string_view yaml_text, const std::string& source_name,
                        const std::filesystem::path& base_dir, const SceneOptions& options = {});

// Linear interpolation of key-frames, held constant before the first and after the last.
geometry::Point3 person_position_at(const Person& person, double t_s);
double body_yaw_at(const Scene& scene, double t_s);
// The body's turning speed (deg/s) at t_s: central difference over 10 ms of body_yaw_at.
double body_yaw_rate_at(const Scene& scene, double t_s);

}  // namespace sigtrack::sim
