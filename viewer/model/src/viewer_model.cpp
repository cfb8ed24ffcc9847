#include "sigtrack/viewer/viewer_model.hpp"

#include <algorithm>
#include <cmath>

namespace sigtrack::viewer {

namespace {

Nanos ms_to_ns(double ms) {
  return static_cast<Nanos>(ms * static_cast<double>(clock::kNanosPerMilli));
}

std::string best_label(const google::protobuf::RepeatedPtrField<v1::IdProbability>& ids) {
  if (ids.empty()) return {};
  const auto best = std::max_element(ids.begin(), ids.end(), [](const auto& a, const auto& b) {
    return a.probability() < b.probability();
  });
  return best->name();
}

}  // namespace

double wrap_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w <= -180.0) w += 360.0;
  if (w > 180.0) w -= 360.0;
  return w;
}

bool ViewerModel::on_event(const google::protobuf::Message& event) {
  if (const auto* snapshot = dynamic_cast<const v1::StreamSnapshot*>(&event)) {
    on_snapshot(*snapshot);
  } else if (const auto* sound = dynamic_cast<const v1::SoundEvent*>(&event)) {
    on_sound(*sound);
  } else if (const auto* faces = dynamic_cast<const v1::FaceFrame*>(&event)) {
    on_faces(*faces);
  } else if (const auto* stereo = dynamic_cast<const v1::StereoFrame*>(&event)) {
    on_stereo(*stereo);
  } else if (const auto* speaker = dynamic_cast<const v1::SpeakerEvent*>(&event)) {
    on_speaker(*speaker);
  } else if (const auto* motor = dynamic_cast<const v1::MotorState*>(&event)) {
    on_motor_state(*motor);
  } else if (const auto* command = dynamic_cast<const v1::MotorCommand*>(&event)) {
    on_motor_command(*command);
  } else if (const auto* status = dynamic_cast<const v1::NodeStatus*>(&event)) {
    on_node_status(*status);
  } else {
    return false;
  }
  ++state_.events;
  return true;
}

void ViewerModel::note_time(Nanos t) {
  if (t > state_.now_ns) state_.now_ns = t;
}

void ViewerModel::add_body_yaw(Nanos t, double yaw_deg) {
  // The newest body yaw wins, whether it came from the motor or from a snapshot.
  if (!state_.has_body_yaw || t >= body_yaw_time_ns_) {
    state_.body_yaw_deg = yaw_deg;
    body_yaw_time_ns_ = t;
    state_.has_body_yaw = true;
  }
  auto& h = state_.body_history;
  if (h.empty() || t >= h.back().time_ns) {
    h.push_back({t, yaw_deg});
  } else {  // out of order (two sources): keep the history sorted
    const auto it = std::upper_bound(h.begin(), h.end(), t,
                                     [](Nanos v, const AzimuthSample& s) { return v < s.time_ns; });
    h.insert(it, AzimuthSample{t, yaw_deg});
  }
}

double ViewerModel::body_yaw_at(Nanos t) const {
  const auto& h = state_.body_history;
  if (h.empty()) return state_.body_yaw_deg;
  const auto it = std::upper_bound(h.begin(), h.end(), t,
                                   [](Nanos v, const AzimuthSample& s) { return v < s.time_ns; });
  if (it == h.begin()) return h.front().azimuth_deg;
  return std::prev(it)->azimuth_deg;
}

void ViewerModel::on_snapshot(const v1::StreamSnapshot& s) {
  const Nanos t = s.header().capture_time_ns();
  note_time(t);
  state_.has_snapshot = true;
  state_.streams.clear();
  for (const auto& st : s.streams()) {
    if (st.state() == v1::STREAM_ENDED) continue;
    state_.streams.push_back(st);
    auto& track = state_.tracks[st.id()];
    track.id = st.id();
    track.kind = st.kind();
    if (const auto label = best_label(st.labels()); !label.empty()) track.label = label;
    track.samples.push_back({t, wrap_deg(st.azimuth_deg())});
  }
  state_.focus_stream_id = s.focus_stream_id();
  if (s.focus_stream_id() != 0) {
    for (const auto& st : state_.streams) {
      if (st.id() == s.focus_stream_id()) {
        state_.focus_history.push_back({t, wrap_deg(st.azimuth_deg())});
        break;
      }
    }
  }
  add_body_yaw(t, s.body_yaw_deg());
  prune();
}

void ViewerModel::on_sound(const v1::SoundEvent& e) {
  const Nanos t = e.header().capture_time_ns();
  note_time(t);
  if (e.candidates().empty()) return;
  // The best candidate, body frame -> world frame with the body yaw of the capture time.
  RecentMark m;
  m.time_ns = t;
  m.kind = v1::STREAM_SOUND;
  m.azimuth_deg = wrap_deg(e.candidates(0).azimuth_deg() + body_yaw_at(t));
  state_.recent.push_back(m);
  prune();
}

void ViewerModel::on_faces(const v1::FaceFrame& f) {
  const Nanos t = f.header().capture_time_ns();
  note_time(t);
  for (const auto& face : f.faces()) {
    RecentMark m;
    m.time_ns = t;
    m.kind = v1::STREAM_FACE;
    m.azimuth_deg = wrap_deg(face.azimuth_deg() + body_yaw_at(t));
    m.distance_m = face.distance_m();
    m.name = face.unknown() ? "unknown" : best_label(face.ids());
    state_.recent.push_back(m);
  }
  prune();
}

void ViewerModel::on_stereo(const v1::StereoFrame& f) {
  const Nanos t = f.header().capture_time_ns();
  note_time(t);
  for (const auto& o : f.objects()) {
    RecentMark m;
    m.time_ns = t;
    m.kind = v1::STREAM_STEREO;
    m.azimuth_deg = wrap_deg(o.azimuth_deg() + body_yaw_at(t));
    m.distance_m = o.distance_m();
    state_.recent.push_back(m);
  }
  prune();
}

void ViewerModel::on_speaker(const v1::SpeakerEvent& e) {
  const Nanos t = e.header().capture_time_ns();
  note_time(t);
  state_.speaker_unknown = e.unknown();
  state_.speaker_name = e.unknown() ? "unknown" : best_label(e.speakers());
  state_.speaker_time_ns = t;
}

void ViewerModel::on_motor_state(const v1::MotorState& m) {
  const Nanos t = m.header().capture_time_ns();
  note_time(t);
  add_body_yaw(t, m.body_yaw_deg());
  prune();
}

void ViewerModel::on_motor_command(const v1::MotorCommand& c) {
  note_time(c.header().capture_time_ns());
  state_.motor_target_yaw_deg = c.target_yaw_deg();
}

void ViewerModel::on_node_status(const v1::NodeStatus& s) {
  const Nanos t = s.header().capture_time_ns();
  note_time(t);
  auto& row = state_.nodes[s.header().node()];
  if (t >= row.last_status_ns) {
    row.status = s;
    row.last_status_ns = t;
  }
}

void ViewerModel::advance_to(Nanos now_ns) {
  note_time(now_ns);
  prune();
}

void ViewerModel::prune() {
  const Nanos history_start = state_.now_ns - ms_to_ns(config_.stream.history_ms);
  for (auto it = state_.tracks.begin(); it != state_.tracks.end();) {
    auto& s = it->second.samples;
    while (!s.empty() && s.front().time_ns < history_start) s.pop_front();
    it = s.empty() ? state_.tracks.erase(it) : std::next(it);
  }
  // Keep one body sample before the history so body_yaw_at() still answers for old events.
  auto& b = state_.body_history;
  while (b.size() > 1 && b[1].time_ns < history_start) b.pop_front();
  auto& f = state_.focus_history;
  while (!f.empty() && f.front().time_ns < history_start) f.pop_front();
  const Nanos sound_start = state_.now_ns - ms_to_ns(config_.radar.sound_event_hold_ms);
  const Nanos visual_start = state_.now_ns - ms_to_ns(config_.radar.visual_hold_ms);
  std::erase_if(state_.recent, [&](const RecentMark& m) {
    return m.time_ns < (m.kind == v1::STREAM_SOUND ? sound_start : visual_start);
  });
}

}  // namespace sigtrack::viewer
