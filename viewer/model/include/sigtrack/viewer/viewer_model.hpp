#pragma once
// What the viewer knows at one moment, accumulated from events: the latest stream snapshot of
// sig-association, the body yaw, recent raw sensor events (sound directions, faces, stereo
// objects), each stream's azimuth history for the stream chart, and the nodes' status.
// Pure: no I/O, no clock; time comes in with the events (their capture times, master base) and
// through advance_to().

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/viewer/viewer_config.hpp"

namespace sigtrack::viewer {

using clock::Nanos;

struct AzimuthSample {
  Nanos time_ns = 0;
  double azimuth_deg = 0;  // world frame
};

// One stream's azimuth over the stream chart's history.
struct StreamTrack {
  std::uint64_t id = 0;
  v1::StreamKind kind = v1::STREAM_KIND_UNSPECIFIED;
  std::string label;  // best label (a name), may be empty
  std::deque<AzimuthSample> samples;
};

// A raw sensor detection kept for a short hold time (radar only).
struct RecentMark {
  Nanos time_ns = 0;
  v1::StreamKind kind = v1::STREAM_KIND_UNSPECIFIED;  // SOUND, FACE or STEREO
  double azimuth_deg = 0;  // world frame (body azimuth + body yaw at the capture time)
  double distance_m = 0;   // 0 = unknown (sound)
  std::string name;
};

struct NodeRow {
  v1::NodeStatus status;
  Nanos last_status_ns = 0;  // capture time of the latest status
};

struct ViewState {
  Nanos now_ns = 0;
  // The latest snapshot's streams (ended ones left out), focus and body yaw.
  std::vector<v1::Stream> streams;
  bool has_snapshot = false;
  std::uint64_t focus_stream_id = 0;  // 0 = no focus
  bool has_body_yaw = false;
  double body_yaw_deg = 0;  // world frame
  std::optional<double> motor_target_yaw_deg;
  std::map<std::uint64_t, StreamTrack> tracks;  // stream chart history by stream id
  std::deque<AzimuthSample> body_history;
  std::deque<AzimuthSample> focus_history;
  std::deque<RecentMark> recent;  // raw sound events, faces, stereo objects
  std::string speaker_name;       // latest SpeakerEvent's best, "" if none
  bool speaker_unknown = false;
  Nanos speaker_time_ns = 0;
  std::map<std::string, NodeRow> nodes;  // by node name
  std::uint64_t events = 0;
};

class ViewerModel {
 public:
  explicit ViewerModel(ViewerConfig config) : config_(std::move(config)) {}

  // Any event message (dispatch by type); other messages are ignored. Returns false for a
  // message that is not an event the viewer knows.
  bool on_event(const google::protobuf::Message& event);
  void on_snapshot(const v1::StreamSnapshot& s);
  void on_sound(const v1::SoundEvent& e);
  void on_faces(const v1::FaceFrame& f);
  void on_stereo(const v1::StereoFrame& f);
  void on_speaker(const v1::SpeakerEvent& e);
  void on_motor_state(const v1::MotorState& m);
  void on_motor_command(const v1::MotorCommand& c);
  void on_node_status(const v1::NodeStatus& s);

  // Moves the model's clock (never backwards) and forgets what is older than the stream chart's
  // history or the radar's hold times.
  void advance_to(Nanos now_ns);

  const ViewState& state() const { return state_; }
  const ViewerConfig& config() const { return config_; }
  // The body yaw at `t`: the latest known at or before t (the first one before any).
  double body_yaw_at(Nanos t) const;

 private:
  void note_time(Nanos t);
  void add_body_yaw(Nanos t, double yaw_deg);
  void prune();

  ViewerConfig config_;
  ViewState state_;
  Nanos body_yaw_time_ns_ = 0;
};

// Wraps an angle to (-180, 180].
double wrap_deg(double deg);

}  // namespace sigtrack::viewer
