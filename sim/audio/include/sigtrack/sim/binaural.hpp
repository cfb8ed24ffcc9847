#pragma once
// The binaural renderer: mono speech + a direction over time -> two ear signals at 48 kHz.
// Plain structs in, float vectors out; no files, no global state, deterministic for a seed.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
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

// The streaming form of render_source (without the late tail, which does not depend on motion:
// render_late_tail). Block n covers samples [n0, n0 + block_size) from the start sample on and is
// rendered with the paths at the block's end, (n0 + block_size) / fs, and the input before that
// end only, so a live caller can give the direction and head yaw when the block is due. Each
// path's HRIR is crossfaded from the block's start to its end; delay and gain ramp linearly.
class BinauralStream {
 public:
  // `mono` is the whole input at the HRIR set's rate; it must outlive the stream (as must
  // `hrirs`). `at_start` and `head_yaw_deg_at_start` (ignored when anechoic) hold at
  // `start_sample`. A stream started past 0 fills its history as if the source had been there
  // all along, so it joins a running scene without an onset transient.
  BinauralStream(const std::vector<float>& mono, const HrirSet& hrirs, const RenderOptions& options,
                 const SourceState& at_start, double head_yaw_deg_at_start,
                 std::size_t start_sample = 0);
  ~BinauralStream();
  BinauralStream(BinauralStream&&) noexcept;
  BinauralStream& operator=(BinauralStream&&) noexcept;

  std::size_t block_size() const;
  int sample_rate_hz() const;
  // First sample of the next block.
  std::size_t next_sample() const;
  // Renders the next block with the source at `at_end` and the head at `head_yaw_deg_at_end`
  // (both at the block's end) and adds its first min(size, block_size) samples to each ear.
  void render_block(const SourceState& at_end, double head_yaw_deg_at_end, std::span<float> left,
                    std::span<float> right);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The late tail of one source (mono's length; all zero when anechoic or the room has none):
// exponentially decaying noise from the last early path's arrival on, taken at the start
// (a diffuse field does not follow the source). Seeded by options.seed.
StereoSignal render_late_tail(const std::vector<float>& mono, const SourceState& at_start,
                              double head_yaw_deg_at_start, int sample_rate_hz,
                              const RenderOptions& options);

// Renders one talker (direct path, image sources, late tail) plus background noise.
// Output has the input's length and the HRIR set's sample rate (the input must be at that rate).
StereoSignal render_binaural(const std::vector<float>& mono, const DirectionFn& direction_at,
                             const HrirSet& hrirs, const RenderOptions& options);

// Same, without background noise: for summing several talkers before add_background_noise.
// A loop of BinauralStream over the input with direction_at and room->head_yaw_deg_at at each
// block's end, plus render_late_tail.
StereoSignal render_source(const std::vector<float>& mono, const DirectionFn& direction_at,
                           const HrirSet& hrirs, const RenderOptions& options);

// Adds independent Gaussian noise of the given RMS to each ear (seeded).
void add_background_noise(StereoSignal& signal, double rms, std::uint64_t seed);

}  // namespace sigtrack::sim
