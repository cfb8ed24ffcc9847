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
// The settings (EventNoise: cycles, delays, noise, misses, false alarms) are in
// sigtrack/sim/event_noise.hpp; their shipped defaults in config/sim-events.yaml, and a scene file
// may override them in an `events:` section (Scene::events). Each node draws from its own random
// stream (std::mt19937_64 seeded from the seed and the node's name), and every event draws the same
// amount of randomness whatever the geometry, so a scene that differs only in what one node sees
// leaves the other nodes' noise unchanged (the body-frame test relies on that).

#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sim/event_noise.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/truth.hpp"

namespace sigtrack::sim {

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
// The same with the scene's own settings and seed (Scene::events, Scene::seed).
std::vector<SimEvent> simulate_events(const Scene& scene, const std::vector<TruthFrame>& truth);

// The events sorted by arrival time (stable), as the recorder would have received them.
std::vector<SimEvent> sorted_by_arrival(std::vector<SimEvent> events);

// Writes the events in arrival order to an event log (.siglog or .jsonl by extension), each
// record's source `source`.
void write_event_log(const std::filesystem::path& path, const std::vector<SimEvent>& events,
                     const std::string& source = "sig-scene");

}  // namespace sigtrack::sim
