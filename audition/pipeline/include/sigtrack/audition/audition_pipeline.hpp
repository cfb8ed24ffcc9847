#pragma once
// The Audition module's algorithm, frames in and sound events out (paper 1 §4.1, paper 2 §3.1):
//   motor-noise handling -> STFT -> peaks over the room's floor -> harmonic groups -> F0 tracks
//   -> voiced gate -> localization (paper's IPD/IID + Dempster-Shafer, or GCC-PHAT)
//   -> one SoundEvent per voiced harmonic group per cycle, stamped with its frame's capture time.
// No sockets, no files, no threads: the node's main feeds it blocks and motor states.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sigtrack/audition/harmonics_config.hpp"
#include "sigtrack/audition/localization_config.hpp"
#include "sigtrack/audition/motor_noise_canceller.hpp"
#include "sigtrack/audition/spectrum_config.hpp"
#include "sigtrack/clock/clock.hpp"
#include "sigtrack/config/config.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sources/audio_source.hpp"

namespace sigtrack::audition {

struct MotorNoiseConfig {
  // Above this |body yaw rate| the motor counts as running (its noise is then in the mics).
  double moving_above_deg_s = 1.0;
  // A motor that reports its drive (sig-motor: mode idle, tracking, holding or error) runs while
  // |pwm_duty| is above this, whatever its velocity reads (a potentiometer's derivative is noisy
  // at rest); a replayed body yaw (mode replay or unspecified) has only its velocity.
  double driven_above_pwm_duty = 0.05;
  // A motor state older than this no longer says whether the body moves.
  double state_timeout_ms = 500.0;
  // 4 channels: NLMS cancellation with the inner microphones as references.
  MotorNoiseCancellerConfig canceller;
  // 2 channels: while the motor runs, a peak must rise this much above the spectrum learned
  // during motion at that speed (the motor's own, motor_noise_templates.hpp) to count.
  double two_channel_margin_db = 6.0;
  // ...and that spectrum is a running mean with this time constant (ours: a few motor cycles),
  double two_channel_time_constant_ms = 300.0;
  // ...kept per band of the body's speed this wide (ours; 0: one for every speed).
  double two_channel_speed_band_deg_s = 20.0;
};

struct AuditionConfig {
  SpectrumConfig spectrum;
  HarmonicsConfig harmonics;
  LocalizationConfig localization;
  MotorNoiseConfig motor_noise;
};

// Reads the `audition` section of config/sound.yaml; `cycle_ms` (node.cycle_ms) is the hop.
AuditionConfig load_audition_config(const config::Section& audition, double cycle_ms,
                                    const std::filesystem::path& config_dir);

struct AuditionStats {
  std::uint64_t frames = 0;
  std::uint64_t groups = 0;           // harmonic groups found
  std::uint64_t rejected_groups = 0;  // not voiced speech (gate)
  std::uint64_t events = 0;
  std::uint64_t held_back_events = 0;  // of those, frames a track held back (voicing.hold_back_ms)
  std::uint64_t motor_frames = 0;      // frames captured while the body turned
};

class AuditionPipeline {
 public:
  // channels: 2 (ears) or 4 (ears + inner body microphones). Throws std::invalid_argument for a
  // format the config cannot serve (e.g. another sample rate than the config's).
  AuditionPipeline(const AuditionConfig& config, const sources::AudioFormat& format);
  ~AuditionPipeline();
  AuditionPipeline(const AuditionPipeline&) = delete;
  AuditionPipeline& operator=(const AuditionPipeline&) = delete;

  // The body's yaw rate at a capture time: the motor runs above moving_above_deg_s.
  void on_motor_state(clock::Nanos capture_time_ns, double velocity_deg_s);
  // A motor state event (header.capture_time_ns in the audio's time base): its drive (pwm_duty)
  // when its mode says the motor reports one, else its velocity, says whether the motor runs.
  void on_motor_state(const v1::MotorState& state);
  // Whether the motor runs at a capture time, from the states given so far.
  bool motor_running_at(clock::Nanos capture_time_ns) const;

  // Feeds a block; appends the events of every cycle the block completed. Events carry
  // header.capture_time_ns = local_capture_time_ns = their frame's capture time (the source's
  // time base); the node restamps them for the network.
  void process(const sources::AudioBlock& block, std::vector<v1::SoundEvent>& events);

  // Separated signals (issue 4 step 4): one mono track per F0 track that became voiced.
  struct SeparatedTrack {
    std::uint64_t track_id = 0;
    clock::Nanos start_time_ns = 0;
    std::vector<float> samples;
  };
  void enable_separation(bool on);
  // Takes the tracks that have ended (all of them after finish()).
  std::vector<SeparatedTrack> take_separated(bool all = false);

  // The frames still buffered produce no more events (a frame needs its full length).
  const AuditionStats& stats() const;
  int frame_samples() const;
  int hop_samples() const;
  // "frame 4096 samples, hop 1440 (30 ms), paper localizer on sphere head model, ..." for logs.
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sigtrack::audition
