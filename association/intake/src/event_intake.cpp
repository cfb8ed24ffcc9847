#include "sigtrack/association/event_intake.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sigtrack::association {
namespace {

double wrap_deg(double a) {
  double r = std::remainder(a, 360.0);
  if (r <= -180.0) r += 360.0;
  return r;
}

std::vector<Label> labels_of(const google::protobuf::RepeatedPtrField<v1::IdProbability>& ids,
                             bool unknown) {
  std::vector<Label> out;
  if (unknown || ids.empty()) {
    out.push_back(Label{kUnknownLabel, 1.0});
    return out;
  }
  out.reserve(static_cast<std::size_t>(ids.size()));
  for (const auto& id : ids) out.push_back(Label{id.name(), id.probability()});
  return out;
}

}  // namespace

double sound_event_azimuth_deg(const v1::SoundEvent& event, double window_deg) {
  if (event.candidates().empty()) return kNaN;
  const auto& best = event.candidates(0);
  if (!(window_deg > 0.0) || !(best.belief() > 0.0)) return best.azimuth_deg();
  // The nearest candidate on each side within the window.
  const v1::AzimuthBelief* left = nullptr;   // larger azimuth
  const v1::AzimuthBelief* right = nullptr;  // smaller azimuth
  for (const auto& c : event.candidates()) {
    const double d = wrap_deg(c.azimuth_deg() - best.azimuth_deg());
    if (d > 1e-9 && d <= window_deg + 1e-9 &&
        (left == nullptr || d < wrap_deg(left->azimuth_deg() - best.azimuth_deg())))
      left = &c;
    if (d < -1e-9 && d >= -window_deg - 1e-9 &&
        (right == nullptr || d > wrap_deg(right->azimuth_deg() - best.azimuth_deg())))
      right = &c;
  }
  if (left == nullptr || right == nullptr || !(left->belief() > 0.0) || !(right->belief() > 0.0))
    return best.azimuth_deg();
  const double step_l = wrap_deg(left->azimuth_deg() - best.azimuth_deg());
  const double step_r = -wrap_deg(right->azimuth_deg() - best.azimuth_deg());
  if (std::abs(step_l - step_r) > 1e-6) return best.azimuth_deg();  // not an even grid
  // The vertex of the parabola through the log beliefs: exact for a Gaussian-shaped belief.
  const double ym = std::log(right->belief());
  const double y0 = std::log(best.belief());
  const double yp = std::log(left->belief());
  const double den = ym - 2.0 * y0 + yp;
  if (!(den < 0.0)) return best.azimuth_deg();  // not a peak
  const double offset = std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5) * step_l;
  return wrap_deg(best.azimuth_deg() + offset);
}

EventIntake::EventIntake(IntakeSettings settings)
    : settings_(settings),
      delay_ns_(ms_to_ns(settings.delay_ms)),
      memory_ns_(ms_to_ns(settings.short_term_memory_ms)),
      yaw_(settings.motor),
      released_until_(std::numeric_limits<Nanos>::min()) {}

bool EventIntake::too_late(Nanos time_ns) { return time_ns <= released_until_; }

bool EventIntake::add(Observation o) {
  if (too_late(o.time_ns)) {
    ++stats_.too_late;
    return false;
  }
  o.sequence = ++sequence_;
  pending_.push(std::move(o));
  ++stats_.accepted;
  return true;
}

bool EventIntake::add(const v1::SoundEvent& e) {
  using MotorNoiseSound = IntakeSettings::MotorNoiseSound;
  if (settings_.sound_motor_noise == MotorNoiseSound::kDrop && e.motor_noise()) {
    ++stats_.motor_noise;
    return false;
  }
  Observation o;
  o.joins_only = settings_.sound_motor_noise == MotorNoiseSound::kJoin && e.motor_noise();
  o.modality = Modality::kSound;
  o.time_ns = e.header().capture_time_ns();
  o.frame_index = e.group_id();
  o.body_azimuth_deg = sound_event_azimuth_deg(e, settings_.sound_refine_window_deg);
  if (std::isnan(o.body_azimuth_deg)) return false;  // no direction: nothing to stream
  o.f0_hz = e.f0_hz();
  o.reliability = e.candidates(0).belief();
  return add(std::move(o));
}

bool EventIntake::add(const v1::FaceFrame& f) {
  const Nanos t = f.header().capture_time_ns();
  if (too_late(t)) {
    stats_.too_late += static_cast<std::uint64_t>(f.faces_size());
    return false;
  }
  bool any = false;
  for (int i = 0; i < f.faces_size(); ++i) {
    const auto& face = f.faces(i);
    Observation o;
    o.modality = Modality::kFace;
    o.time_ns = t;
    o.frame_index = static_cast<std::uint32_t>(i);
    o.body_azimuth_deg = face.azimuth_deg();
    if (face.distance_m() > 0.0) o.distance_m = face.distance_m();
    o.elevation_deg = face.elevation_deg();
    o.labels = labels_of(face.ids(), face.unknown());
    o.reliability = o.labels.front().probability;
    any = add(std::move(o)) || any;
  }
  return any;
}

bool EventIntake::add(const v1::SpeakerEvent& e) {
  Observation o;
  o.modality = Modality::kSpeaker;
  o.time_ns = e.header().capture_time_ns();
  o.labels = labels_of(e.speakers(), e.unknown());
  o.reliability = o.labels.front().probability;
  return add(std::move(o));
}

bool EventIntake::add(const v1::StereoFrame& f) {
  const Nanos t = f.header().capture_time_ns();
  if (too_late(t)) {
    stats_.too_late += static_cast<std::uint64_t>(f.objects_size());
    return false;
  }
  bool any = false;
  for (int i = 0; i < f.objects_size(); ++i) {
    const auto& obj = f.objects(i);
    Observation o;
    o.modality = Modality::kStereo;
    o.time_ns = t;
    o.frame_index = static_cast<std::uint32_t>(i);
    o.body_azimuth_deg = obj.azimuth_deg();
    if (obj.distance_m() > 0.0) o.distance_m = obj.distance_m();
    o.reliability = obj.support() > 0.0 ? obj.support() : 1.0;
    any = add(std::move(o)) || any;
  }
  return any;
}

bool EventIntake::add(const v1::MotorState& s) {
  add_motor_state(s.header().capture_time_ns(), s.body_yaw_deg());
  return true;
}

void EventIntake::add_motor_state(Nanos time_ns, double body_yaw_deg) {
  // A motor state older than what has been converted still helps later events' regression, but
  // one older than the memory is of no use.
  if (released_until_ != std::numeric_limits<Nanos>::min() &&
      time_ns < released_until_ - memory_ns_) {
    ++stats_.motor_too_late;
    return;
  }
  yaw_.add(time_ns, body_yaw_deg);
  ++stats_.motor_states;
}

Nanos EventIntake::earliest_pending() const {
  return pending_.empty() ? std::numeric_limits<Nanos>::max() : pending_.top().time_ns;
}

void EventIntake::release_until(Nanos until_ns, std::vector<Observation>& out) {
  while (!pending_.empty() && pending_.top().time_ns <= until_ns) {
    Observation o = pending_.top();
    pending_.pop();
    if (o.located()) {
      const BodyYaw y = yaw_.at(o.time_ns);
      o.body_yaw_deg = y.yaw_deg;
      o.yaw_flagged = y.flagged;
      o.azimuth_deg = wrap_deg(o.body_azimuth_deg + y.yaw_deg);
      if (y.flagged) ++stats_.yaw_flagged;
    }
    ++stats_.released;
    out.push_back(std::move(o));
  }
  if (until_ns > released_until_) released_until_ = until_ns;
  yaw_.forget_before(released_until_ - memory_ns_);
}

}  // namespace sigtrack::association
