#pragma once
// The event level of the simulator (issue 3): sensor events drawn straight from the ground truth
// with configurable noise, misses, false alarms and per-speaker F0, so association and attention
// can be tested without the sensor nodes, and in large numbers.
//
// Each simulated node emits at its own cycle (paper 2, Table 2) and stamps its events like a real
// node: header.node is the node's name, header.sequence counts that node's messages from 1,
// capture_time_ns is when the sensor data was captured (scene time, 0 = the scene's start), and
// the event arrives a processing delay later. Every location is in the body frame, as the real
// nodes send it (DESIGN.md, "Coordinates"): association converts with the motor events.
//
// The papers give cycles but hardly any accuracies; the defaults below say where each number
// comes from. Each node draws from its own random stream (std::mt19937_64 seeded from the seed
// and the node's name), and every event draws the same amount of randomness whatever the
// geometry, so a scene that differs only in what one node sees leaves the other nodes' noise
// unchanged (the body-frame test relies on that).

#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/truth.hpp"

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
  // Ours: harmonic groups from nothing (noise, reverberation), random direction and F0.
  double false_alarm_per_s = 0.5;
  double false_alarm_f0_min_hz = 100.0;
  double false_alarm_f0_max_hz = 300.0;
  // Events captured while |body yaw velocity| is above this get motor_noise = true.
  double motor_noise_velocity_deg_s = 1.0;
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
};

struct SpeakerNoise {
  bool enabled = true;
  double cycle_ms = 200.0;  // paper 2, Table 2
  double delay_ms = 50.0;   // ours: scoring a window against the GMMs
  double p_correct = 0.8;   // ours: the true speaker is the best of the 5-best
  double miss_probability = 0.05;
  int n_best = 5;  // paper 2 §3.3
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
};

struct MotorNoise {
  bool enabled = true;
  double cycle_ms = 100.0;  // paper 2, Table 2
  double delay_ms = 10.0;   // ours: reading the potentiometer and sending
  double yaw_sigma_deg = 0.0;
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
};

using SensorMessage =
    std::variant<v1::SoundEvent, v1::FaceFrame, v1::SpeakerEvent, v1::StereoFrame, v1::MotorState>;

struct SimEvent {
  clock::Nanos capture_time_ns = 0;
  clock::Nanos arrival_time_ns = 0;  // capture + the node's delay
  SensorMessage message;

  const google::protobuf::Message& proto() const;
  const v1::Header& header() const;
};

// Events of every enabled node over the truth's time span (0 .. the last frame), in capture-time
// order (ties: motor, sound, face, stereo, speaker, then emission order). The truth must be
// sampled densely (compute_truth's 10 ms); each capture uses the nearest frame. Throws
// std::invalid_argument for empty truth, non-positive cycles or probabilities outside [0, 1].
std::vector<SimEvent> simulate_events(const Scene& scene, const std::vector<TruthFrame>& truth,
                                      const EventNoise& noise, std::uint64_t seed);

// The events sorted by arrival time (stable), as the recorder would have received them.
std::vector<SimEvent> sorted_by_arrival(std::vector<SimEvent> events);

// Writes the events in arrival order to an event log (.siglog or .jsonl by extension), each
// record's source `source`.
void write_event_log(const std::filesystem::path& path, const std::vector<SimEvent>& events,
                     const std::string& source = "sig-scene");

}  // namespace sigtrack::sim
