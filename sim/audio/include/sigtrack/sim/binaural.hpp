#pragma once
// The binaural renderer: mono speech + a direction over time -> two ear signals at 48 kHz.
// Plain structs in, float vectors out; no files, no global state, deterministic for a seed.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "sigtrack/sim/hrir.hpp"

namespace sigtrack::sim {

// Where the source is relative to the head at one moment (head frame, REP 103). With a room,
// the caller computes it with the same head yaw it gives ShoeboxRoom::head_yaw_deg_at, so that
// the image sources (placed in the room frame) and the direct sound agree.
struct SourceState {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  double distance_m = 1.0;
};
using DirectionFn = std::function<SourceState(double t_s)>;

// Linear interpolation of sampled directions (times ascending; held constant outside).
DirectionFn sampled_direction(std::vector<double> times_s, std::vector<SourceState> states);

// A box room with walls of one absorption. Room frame: origin in a corner, x along size_m[0].
struct ShoeboxRoom {
  std::array<double, 3> size_m{6.0, 5.0, 3.0};
  double rt60_s = 0.4;  // wall absorption follows from Sabine's formula
  std::array<double, 3> head_position_m{3.0, 2.5, 1.2};
  // Yaw of the head frame in the room frame over time (body turning); empty = 0.
  std::function<double(double t_s)> head_yaw_deg_at;
  int max_reflection_order = 2;  // image sources up to this order (<= 2 supported well)
  bool late_tail = true;         // exponentially decaying noise at rt60_s after the early part
};

struct RenderOptions {
  std::size_t block_size = 1024;  // HRIRs are updated (and crossfaded) once per block
  double speed_of_sound_m_s = 343.0;
  double reference_distance_m = 1.0;  // gain 1 at this distance, 1/r beyond
  double min_distance_m = 0.1;        // 1/r is clamped here
  // A path's HRIR is refreshed when its direction has moved more than this since the last
  // refresh: 0 = every block. KEMAR is measured every 5 deg, so a quarter degree for the direct
  // sound is far below what matters; image sources (weaker, diffuse-ish) take 2 deg.
  double hrir_update_deg = 0.25;
  double reflection_hrir_update_deg = 2.0;
  std::optional<ShoeboxRoom> room;    // none = anechoic
  double background_noise_rms = 0.0;  // per ear, linear full scale; 0 = none
  std::uint64_t seed = 1;
};

struct StereoSignal {
  std::vector<float> left;
  std::vector<float> right;
  int sample_rate_hz = 48000;
};

// Room geometry derived numbers, exposed for tests and the scene's documentation.
double sabine_absorption(const ShoeboxRoom& room);  // mean absorption coefficient alpha

// One way the sound reaches the head: the direct path (order 0) or an image source.
struct PropagationPath {
  double azimuth_deg = 0.0;  // arrival direction, head frame
  double elevation_deg = 0.0;
  double delay_s = 0.0;  // path length / c
  double gain = 0.0;     // reflection factor^order * reference distance / length
  int reflection_order = 0;
};
// The paths the renderer uses for a source (relative to the head) and the head's yaw in the
// room (ignored when anechoic); the direct path comes first.
std::vector<PropagationPath> propagation_paths(const SourceState& source, double head_yaw_deg,
                                               const RenderOptions& options);

// Renders one talker (direct path, image sources, late tail) plus background noise.
// Output has the input's length and the HRIR set's sample rate (the input must be at that rate).
StereoSignal render_binaural(const std::vector<float>& mono, const DirectionFn& direction_at,
                             const HrirSet& hrirs, const RenderOptions& options);

// Same, without background noise: for summing several talkers before add_background_noise.
StereoSignal render_source(const std::vector<float>& mono, const DirectionFn& direction_at,
                           const HrirSet& hrirs, const RenderOptions& options);

// Adds independent Gaussian noise of the given RMS to each ear (seeded).
void add_background_noise(StereoSignal& signal, double rms, std::uint64_t seed);

}  // namespace sigtrack::sim
