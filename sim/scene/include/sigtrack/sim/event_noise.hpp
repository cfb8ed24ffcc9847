#pragma once
// Settings of the simulator's event level (sigtrack/sim/events.hpp): per simulated node its cycle,
// delay, noise, misses and false alarms. They live beside the scene loader because a scene file
// may carry an `events:` section that overrides them for that scene; the shipped defaults are
// config/sim-events.yaml (the struct defaults below are the same numbers, checked by a test).
//
// The papers give cycles but hardly any accuracies; each default says where its number comes
// from ("ours" where it is our choice).

#include <filesystem>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"

namespace sigtrack::sim {

struct SoundNoise {
  bool enabled = true;
  double cycle_ms = 30.0;  // paper 2, Table 2 (paper 1: 40 ms)
  // Ours: a frame of audio, the harmonic grouping and the localisation take about one cycle.
  double delay_ms = 30.0;
  // Gaussian error of the direction, body frame. Paper 2 §3.5 sets the sound→stream gate to
  // ±10° "by the accuracy of auditory epipolar geometry": a 5° σ keeps ~95 % of events in it.
  double azimuth_sigma_deg = 5.0;
  // Candidates "every 5° in ±90°" (paper 1 §4.1), the 20 best kept (DESIGN.md).
  double candidate_step_deg = 5.0;
  double candidate_max_deg = 90.0;
  int n_best = 20;
  // Ours: the belief falls off as a Gaussian of this width around the measured direction.
  double belief_width_deg = 10.0;
  // Ours: relative Gaussian jitter of F0 per event; far inside the 0.06 harmonicity tolerance.
  double f0_jitter_rel = 0.01;
  // Harmonic peaks n·F0 inside the peak band (paper 1 §4.1: 90 Hz – 3 kHz), at most this many.
  double peak_min_hz = 90.0;
  double peak_max_hz = 3000.0;
  int max_harmonics = 12;
  // Ours: level of the fundamental at 1 m, falling 20·log10(distance) and 3 dB per harmonic.
  double power_at_1m_db = 60.0;
  double miss_probability = 0.1;  // ours: a frame where the group is not extracted
  // Ours, as measured on sig-sound's output in the closed-loop runs (about half of a talker's
  // frames): harmonic grouping splits a real voice into a second group of the same frame, at the
  // voice's direction (its own error) with an F0 of no harmonic relation to it (a sub-comb:
  // 202 and 133 Hz, 270 and 202 Hz), split_power_drop_db weaker. A separate random stream: the
  // other draws do not move.
  double split_group_probability = 0.5;
  double split_power_drop_db = 6.0;
  // Ours: harmonic groups from nothing (noise, reverberation), random direction and F0.
  double false_alarm_per_s = 0.5;
  double false_alarm_f0_min_hz = 100.0;
  double false_alarm_f0_max_hz = 300.0;
  // Events captured while |body yaw velocity| is above this get motor_noise = true.
  double motor_noise_velocity_deg_s = 1.0;
  bool operator==(const SoundNoise&) const = default;
};

struct FaceNoise {
  bool enabled = true;
  double cycle_ms = 150.0;  // paper 2, Table 2 (paper 1: 200 ms)
  double delay_ms = 100.0;  // ours: detection and identification of one image
  // Ours: a single camera measures distance from the face's size (a few pixels of error on a
  // face ~50 px wide), the direction from the face's centre (a pixel or two).
  double distance_rel_sigma = 0.1;
  double azimuth_sigma_deg = 1.0;
  double elevation_sigma_deg = 1.0;
  double miss_probability = 0.05;  // ours: a visible face the detector does not find
  // Ours: the true name is the best of the 5-best with this probability, else a wrong enrolled
  // name is best and the true one second.
  double p_correct = 0.9;
  int n_best = 5;  // paper 1 §4.2
  // Ours: box height / width of a face (ORL images are 92 × 112 px).
  double box_aspect = 112.0 / 92.0;
  bool operator==(const FaceNoise&) const = default;
};

struct SpeakerNoise {
  bool enabled = true;
  double cycle_ms = 200.0;  // paper 2, Table 2
  double delay_ms = 50.0;   // ours: scoring a window against the GMMs
  double p_correct = 0.8;   // ours: the true speaker is the best of the 5-best
  double miss_probability = 0.05;
  int n_best = 5;  // paper 2 §3.3
  bool operator==(const SpeakerNoise&) const = default;
};

struct StereoNoise {
  bool enabled = true;
  double cycle_ms = 50.0;  // paper 2, Table 2
  double delay_ms = 50.0;  // ours: block matching of one pair
  // Paper 2 calls stereo the most accurate location; ours: 3 % distance, 0.5° direction.
  double distance_rel_sigma = 0.03;
  double azimuth_sigma_deg = 0.5;
  double elevation_sigma_deg = 1.0;
  double miss_probability = 0.02;
  double body_width_m = 0.45;  // the torso (paper 2 §3.4 extracts the torso, not the arm)
  bool operator==(const StereoNoise&) const = default;
};

struct MotorNoise {
  bool enabled = true;
  double cycle_ms = 100.0;  // paper 2, Table 2
  double delay_ms = 10.0;   // ours: reading the potentiometer and sending
  double yaw_sigma_deg = 0.0;
  bool operator==(const MotorNoise&) const = default;
};

struct EventNoise {
  SoundNoise sound;
  FaceNoise face;
  SpeakerNoise speaker;
  StereoNoise stereo;
  MotorNoise motor;
  // Names in the face and speaker databases besides the scene's people: the rest of the
  // enrolled population, so 5-best lists are full and a wrong best name exists even with one
  // person in the scene.
  std::vector<std::string> extra_enrolled_names{"guest1", "guest2", "guest3", "guest4"};
  bool operator==(const EventNoise&) const = default;
};

// Reads an `events:` section over `noise`: every key it holds replaces that setting, keys left out
// keep theirs. Values out of range, wrong types and contradictions (a false-alarm F0 range whose
// minimum is above its maximum) are ConfigErrors at the offending value. The caller checks for
// unknown keys (ConfigDocument::check_all_keys_used).
void read_event_noise(const config::Section& events, EventNoise& noise);

// A settings file (config/sim-events.yaml) holding one top-level `events:` section, read over
// `base`; unknown keys are errors naming the file and line.
EventNoise load_event_noise_file(const std::filesystem::path& path, const EventNoise& base = {});

// The shipped defaults: <config dir>/sim-events.yaml, the config dir being $SIGTRACK_CONFIG_DIR or
// the source tree's config/ this build came from.
std::filesystem::path default_event_noise_file();

}  // namespace sigtrack::sim
