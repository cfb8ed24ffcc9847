#pragma once
// Ground truth of a scene, sampled every 10 ms (issue 3): per person where they are seen from the
// robot, whether they speak, whether their face can be seen; plus the body yaw. Written as JSON
// lines, one frame a line, and read back by the scorer.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim {

struct PersonTruth {
  std::string name;
  double x_m = 0.0;  // room position of the head
  double y_m = 0.0;
  double world_azimuth_deg = 0.0;  // from the robot's position, room frame
  double body_azimuth_deg = 0.0;   // the same direction in the turned body's frame
  double distance_m = 0.0;         // horizontal (floor-plane) distance robot → person
  double elevation_deg = 0.0;      // head height against the robot's camera height
  bool speaking = false;
  bool looking_away = false;
  bool arm_out = false;
  bool in_view = false;       // the head projects inside the camera image
  bool occluded = false;      // an occluder is on the line of sight
  bool face_visible = false;  // in view, facing the robot, not occluded
  bool operator==(const PersonTruth&) const = default;
};

struct TruthFrame {
  double t_s = 0.0;
  double body_yaw_deg = 0.0;
  std::vector<PersonTruth> people;  // in the scene's order
  bool operator==(const TruthFrame&) const = default;
};

inline constexpr double kTruthStep_s = 0.010;

// The truth at one moment for a given body yaw (closed loop: the yaw comes from the motor).
TruthFrame truth_at(const Scene& scene, double t_s, double body_yaw_deg);
// Open loop: frames at 0, 10 ms, ... up to the duration, body yaw from the scene's key-frames.
std::vector<TruthFrame> compute_truth(const Scene& scene, double step_s = kTruthStep_s);

// A body yaw measured at a time (scene seconds), e.g. a closed-loop run's motor states.
struct YawSample {
  double t_s = 0.0;
  double yaw_deg = 0.0;
};
// Closed loop: frames at 0, 10 ms, ... up to the duration, the body yaw linearly interpolated
// between the samples (held before the first and after the last; unwrapped, so a turn through
// ±180° interpolates the short way). The samples must be in time order and not empty.
std::vector<TruthFrame> compute_truth_for_yaw(const Scene& scene, const std::vector<YawSample>& yaw,
                                              double step_s = kTruthStep_s);
// The yaw of such samples at `t_s` (see above).
double interpolate_yaw_deg(const std::vector<YawSample>& yaw, double t_s);

// True if the floor-plane segment a→b crosses the occluder where the occluder is taller than the
// line of sight (which rises linearly from za_m at a to zb_m at b).
bool blocks_line_of_sight(const Occluder& occluder, double ax_m, double ay_m, double za_m,
                          double bx_m, double by_m, double zb_m);

// JSON lines: {"t_s":..,"body_yaw_deg":..,"people":[{"name":..,...}, ...]} per line.
void write_truth_jsonl(std::ostream& out, const std::vector<TruthFrame>& frames);
void write_truth_jsonl(const std::filesystem::path& path, const std::vector<TruthFrame>& frames);
// Throws std::runtime_error naming the source and line for a line that is not a truth frame.
std::vector<TruthFrame> read_truth_jsonl(std::istream& in, const std::string& source_name);
std::vector<TruthFrame> read_truth_jsonl(const std::filesystem::path& path);

}  // namespace sigtrack::sim
