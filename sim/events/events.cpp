#include "sigtrack/sim/events.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string_view>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/geometry/geometry.hpp"

namespace sigtrack::sim {

const google::protobuf::Message& SimEvent::proto() const {
  return std::visit([](const auto& m) -> const google::protobuf::Message& { return m; }, message);
}

const v1::Header& SimEvent::header() const {
  return std::visit([](const auto& m) -> const v1::Header& { return m.header(); }, message);
}

namespace {

using Rng = std::mt19937_64;

// Ties at one capture time: the motor first (association needs the yaw), then the sensors.
enum NodeRank : int {
  kMotor = 0,
  kSound = 1,
  kFace = 2,
  kStereo = 3,
  kSpeaker = 4,
  kSoundSplit = 5
};

struct Ranked {
  int rank = 0;
  SimEvent event;
};

// One random stream per node, so what one node sees never shifts another node's noise.
Rng node_rng(std::uint64_t seed, NodeRank node) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed & 0xffffffffu),
                    static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(node) + 1u};
  return Rng(seq);
}

clock::Nanos ms_to_ns(double ms) { return static_cast<clock::Nanos>(std::llround(ms * 1e6)); }
double ns_to_s(clock::Nanos ns) { return static_cast<double>(ns) * 1e-9; }

void check_probability(double p, std::string_view what) {
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument("simulate_events: " + std::string(what) + " must be in [0, 1]");
}
void check_cycle(double cycle_ms, double delay_ms, std::string_view node) {
  if (!(cycle_ms > 0.0))
    throw std::invalid_argument("simulate_events: " + std::string(node) + " cycle must be > 0");
  if (!(delay_ms >= 0.0))
    throw std::invalid_argument("simulate_events: " + std::string(node) + " delay must be >= 0");
}

// The frame nearest to t_s (frames are in time order).
const TruthFrame& frame_at(const std::vector<TruthFrame>& truth, double t_s) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), t_s,
                                   [](const TruthFrame& f, double t) { return f.t_s < t; });
  if (it == truth.begin()) return *it;
  if (it == truth.end()) return truth.back();
  return (t_s - std::prev(it)->t_s <= it->t_s - t_s) ? *std::prev(it) : *it;
}

// Body yaw velocity around t_s from the neighbouring frames.
double yaw_velocity_deg_s(const std::vector<TruthFrame>& truth, double t_s) {
  if (truth.size() < 2) return 0.0;
  auto it = std::lower_bound(truth.begin(), truth.end(), t_s,
                             [](const TruthFrame& f, double t) { return f.t_s < t; });
  if (it == truth.end()) --it;
  if (it == truth.begin()) ++it;
  const auto& a = *std::prev(it);
  const auto& b = *it;
  const double dt = b.t_s - a.t_s;
  return dt > 0.0 ? geometry::angle_diff_deg(b.body_yaw_deg, a.body_yaw_deg) / dt : 0.0;
}

// Capture times k·cycle from 0 up to the last frame.
std::vector<clock::Nanos> capture_times(double cycle_ms, double end_s) {
  std::vector<clock::Nanos> times;
  const clock::Nanos step = ms_to_ns(cycle_ms);
  const clock::Nanos end = ms_to_ns(end_s * 1e3) + 1000;  // 1 µs of slack for rounding
  for (clock::Nanos t = 0; t <= end; t += step) times.push_back(t);
  return times;
}

void stamp(v1::Header* h, const char* node, std::uint64_t sequence, clock::Nanos capture_ns) {
  h->set_node(node);
  h->set_sequence(sequence);
  h->set_capture_time_ns(capture_ns);
  h->set_local_capture_time_ns(capture_ns);  // one clock: the scene's
  h->set_time_uncertainty_ms(0.0);
}

// A 2-microphone array cannot tell front from back: a source behind folds onto its front image.
double fold_front_back_deg(double body_azimuth_deg) {
  const double az = geometry::wrap_deg(body_azimuth_deg);
  if (az > 90.0) return 180.0 - az;
  if (az < -90.0) return -180.0 - az;
  return az;
}

// ---------------------------------------------------------------- sound

void fill_sound(v1::SoundEvent& e, const SoundNoise& n, double azimuth_deg, double f0_hz,
                double power_db) {
  const geometry::HeadModel head;
  e.set_f0_hz(f0_hz);
  e.set_power_db(power_db);
  e.set_frame_duration_ms(n.cycle_ms);
  const double itd = head.itd_s(azimuth_deg);
  for (int h = 1; h <= n.max_harmonics; ++h) {
    const double f = h * f0_hz;
    if (f > n.peak_max_hz) break;
    if (f < n.peak_min_hz) continue;
    auto* p = e.add_peaks();
    p->set_frequency_hz(f);
    p->set_harmonic_number(static_cast<std::uint32_t>(h));
    p->set_power_db(power_db - 3.0 * (h - 1));
    // Left minus right: a source on the left reaches the left ear first, so its phase leads.
    p->set_ipd_rad(std::remainder(2.0 * geometry::kPi * f * itd, 2.0 * geometry::kPi));
    // Ours: head shadow of up to 10 dB at 3 kHz for a source at the side, louder on its side.
    p->set_iid_db(10.0 * std::sin(geometry::deg_to_rad(azimuth_deg)) * f / 3000.0);
  }
  struct Cand {
    double az;
    double belief;
  };
  std::vector<Cand> cands;
  for (double az = -n.candidate_max_deg; az <= n.candidate_max_deg + 1e-9;
       az += n.candidate_step_deg) {
    const double z = (az - azimuth_deg) / n.belief_width_deg;
    cands.push_back({az, std::exp(-0.5 * z * z)});
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Cand& a, const Cand& b) { return a.belief > b.belief; });
  const auto keep = std::min<std::size_t>(cands.size(), static_cast<std::size_t>(n.n_best));
  for (std::size_t i = 0; i < keep; ++i) {
    auto* c = e.add_candidates();
    c->set_azimuth_deg(cands[i].az);
    c->set_belief(cands[i].belief);
  }
}

void simulate_sound(const Scene& scene, const std::vector<TruthFrame>& truth, const SoundNoise& n,
                    std::uint64_t seed, std::vector<Ranked>& out) {
  Rng rng = node_rng(seed, kSound);
  Rng split_rng = node_rng(seed, kSoundSplit);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // A split group's F0 ratio to the voice's: 0.6..1.8, away from 1:1 (and so from 2:1's 6 %).
  std::uniform_real_distribution<double> split_ratio(0.6, 1.8);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::poisson_distribution<int> false_alarms(n.false_alarm_per_s * n.cycle_ms * 1e-3);
  std::uniform_real_distribution<double> fa_az(-n.candidate_max_deg, n.candidate_max_deg);
  std::uniform_real_distribution<double> fa_f0(n.false_alarm_f0_min_hz, n.false_alarm_f0_max_hz);
  const double max_az = n.candidate_max_deg;
  std::uint64_t seq = 0;
  for (const clock::Nanos t_ns : capture_times(n.cycle_ms, truth.back().t_s)) {
    const double t_s = ns_to_s(t_ns);
    const TruthFrame& f = frame_at(truth, t_s);
    const bool turning = std::abs(yaw_velocity_deg_s(truth, t_s)) > n.motor_noise_velocity_deg_s;
    std::uint32_t group = 0;
    auto emit = [&](double az, double f0, double power_db) {
      v1::SoundEvent e;
      stamp(e.mutable_header(), "sound", ++seq, t_ns);
      fill_sound(e, n, az, f0, power_db);
      e.set_group_id(group++);
      e.set_motor_noise(turning);
      out.push_back({kSound, {t_ns, t_ns + ms_to_ns(n.delay_ms), std::move(e)}});
    };
    for (std::size_t i = 0; i < f.people.size() && i < scene.people.size(); ++i) {
      const PersonTruth& p = f.people[i];
      if (!p.speaking) continue;
      // Always three draws per speaking person, whatever is emitted.
      const bool missed = u01(rng) < n.miss_probability;
      const double az_noise = gauss(rng) * n.azimuth_sigma_deg;
      const double f0_noise = gauss(rng) * n.f0_jitter_rel;
      if (missed) continue;
      // What the ears report: the front image of the person's direction, with an error.
      const auto heard_deg = [&](double noise_deg) {
        return std::clamp(fold_front_back_deg(p.body_azimuth_deg) + noise_deg, -max_az, max_az);
      };
      const double power = n.power_at_1m_db - 20.0 * std::log10(std::max(p.distance_m, 0.1));
      const double f0 = scene.people[i].f0_hz * (1.0 + f0_noise);
      emit(heard_deg(az_noise), f0, power);
      // Always three draws per emitted group on the split stream.
      const bool split = u01(split_rng) < n.split_group_probability;
      const double split_az_noise = gauss(split_rng) * n.azimuth_sigma_deg;
      double ratio = split_ratio(split_rng);
      if (std::abs(ratio - 1.0) < 0.1) ratio += ratio < 1.0 ? -0.1 : 0.1;
      if (split) emit(heard_deg(split_az_noise), f0 * ratio, power - n.split_power_drop_db);
    }
    const int n_false = false_alarms(rng);
    for (int k = 0; k < n_false; ++k) {
      const double az = fa_az(rng);
      const double f0 = fa_f0(rng);
      emit(az, f0, n.power_at_1m_db - 20.0);
    }
  }
}

// ---------------------------------------------------------------- identities

std::vector<std::string> enrolled_names(const Scene& scene, const EventNoise& noise) {
  std::vector<std::string> names;
  auto add = [&](const std::string& s) {
    if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
  };
  for (const auto& p : scene.people) add(p.name);
  for (const auto& s : noise.extra_enrolled_names) add(s);
  return names;
}

// n-best names for `true_name`: it is best with probability p_correct, else second after a
// wrong enrolled name. The same number of draws every time for a given database.
template <class IdList>
void fill_ids(IdList* ids, const std::vector<std::string>& enrolled, const std::string& true_name,
              double p_correct, int n_best, Rng& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const bool correct = u01(rng) < p_correct;
  std::vector<std::string> others;
  for (const auto& s : enrolled)
    if (s != true_name) others.push_back(s);
  std::shuffle(others.begin(), others.end(), rng);
  std::vector<std::string> order;
  if (correct || others.empty()) {
    order.push_back(true_name);
    order.insert(order.end(), others.begin(), others.end());
  } else {
    order.push_back(others.front());
    order.push_back(true_name);
    order.insert(order.end(), others.begin() + 1, others.end());
  }
  // Ours: a best probability in [0.6, 0.95], each next one 30–80 % of the one before.
  double prob = 0.6 + 0.35 * u01(rng);
  for (int k = 0; k < n_best; ++k) {
    const double factor = 0.3 + 0.5 * u01(rng);
    if (static_cast<std::size_t>(k) >= order.size()) continue;
    auto* id = ids->Add();
    id->set_name(order[static_cast<std::size_t>(k)]);
    id->set_probability(prob);
    prob *= factor;
  }
}

// ---------------------------------------------------------------- face

void simulate_face(const Scene& scene, const std::vector<TruthFrame>& truth, const FaceNoise& n,
                   const std::vector<std::string>& enrolled, std::uint64_t seed,
                   std::vector<Ranked>& out) {
  Rng rng = node_rng(seed, kFace);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const geometry::PinholeCamera camera = scene.robot.camera.model();
  std::uint64_t seq = 0;
  for (const clock::Nanos t_ns : capture_times(n.cycle_ms, truth.back().t_s)) {
    const TruthFrame& f = frame_at(truth, ns_to_s(t_ns));
    v1::FaceFrame frame;
    stamp(frame.mutable_header(), "face", ++seq, t_ns);
    frame.set_image_width_px(static_cast<std::uint32_t>(camera.width_px()));
    frame.set_image_height_px(static_cast<std::uint32_t>(camera.height_px()));
    frame.set_frame_index(seq - 1);
    for (std::size_t i = 0; i < f.people.size() && i < scene.people.size(); ++i) {
      const PersonTruth& p = f.people[i];
      if (!p.face_visible) continue;
      const bool missed = u01(rng) < n.miss_probability;
      const double d = p.distance_m * std::max(0.05, 1.0 + gauss(rng) * n.distance_rel_sigma);
      const double az = p.body_azimuth_deg + gauss(rng) * n.azimuth_sigma_deg;
      const double el = p.elevation_deg + gauss(rng) * n.elevation_sigma_deg;
      const double score = 0.7 + 0.3 * u01(rng);
      v1::Face face;
      fill_ids(face.mutable_ids(), enrolled, p.name, n.p_correct, n.n_best, rng);
      if (missed) continue;
      // The box where the camera model puts a face at the measured place: the face module
      // derives direction from the box's centre and distance from its size, so they agree.
      const geometry::Point3 at{d * std::cos(geometry::deg_to_rad(az)),
                                d * std::sin(geometry::deg_to_rad(az)),
                                d * std::tan(geometry::deg_to_rad(el))};
      const auto centre = camera.project(at);
      if (!centre) continue;
      const double w = camera.projected_size_px(scene.people[i].face_width_m, at.x_m);
      const double h = w * n.box_aspect;
      const double x0 = std::clamp(centre->u - w / 2, 0.0, double(camera.width_px()));
      const double x1 = std::clamp(centre->u + w / 2, 0.0, double(camera.width_px()));
      const double y0 = std::clamp(centre->v - h / 2, 0.0, double(camera.height_px()));
      const double y1 = std::clamp(centre->v + h / 2, 0.0, double(camera.height_px()));
      auto* box = face.mutable_box();
      box->set_x_px(static_cast<std::int32_t>(std::lround(x0)));
      box->set_y_px(static_cast<std::int32_t>(std::lround(y0)));
      box->set_width_px(static_cast<std::int32_t>(std::lround(x1 - x0)));
      box->set_height_px(static_cast<std::int32_t>(std::lround(y1 - y0)));
      face.set_distance_m(d);
      face.set_azimuth_deg(geometry::wrap_deg(az));
      face.set_elevation_deg(el);
      face.set_detection_score(score);
      *frame.add_faces() = std::move(face);
    }
    out.push_back({kFace, {t_ns, t_ns + ms_to_ns(n.delay_ms), std::move(frame)}});
  }
}

// ---------------------------------------------------------------- speaker

void simulate_speaker(const std::vector<TruthFrame>& truth, const SpeakerNoise& n,
                      const std::vector<std::string>& enrolled, std::uint64_t seed,
                      std::vector<Ranked>& out) {
  Rng rng = node_rng(seed, kSpeaker);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const clock::Nanos window = ms_to_ns(n.cycle_ms);
  std::uint64_t seq = 0;
  for (const clock::Nanos t_ns : capture_times(n.cycle_ms, truth.back().t_s)) {
    if (t_ns < window) continue;  // no whole window yet
    const bool missed = u01(rng) < n.miss_probability;
    // The speaker module handles one speaker at a time (paper 2 §3.3): a decision only when one
    // and the same person speaks in every truth frame of the window (t - cycle, t].
    const double start_s = ns_to_s(t_ns - window);
    const double end_s = ns_to_s(t_ns);
    std::string who;
    bool single = true;
    bool any_frame = false;
    const auto first = std::upper_bound(truth.begin(), truth.end(), start_s + 1e-9,
                                        [](double t, const TruthFrame& f) { return t < f.t_s; });
    for (auto it = first; it != truth.end() && it->t_s <= end_s + 1e-9; ++it) {
      const TruthFrame& f = *it;
      any_frame = true;
      int speaking = 0;
      std::string name;
      for (const auto& p : f.people)
        if (p.speaking) {
          ++speaking;
          name = p.name;
        }
      if (speaking != 1 || (!who.empty() && name != who)) {
        single = false;
        break;
      }
      who = name;
    }
    v1::SpeakerEvent e;
    fill_ids(e.mutable_speakers(), enrolled, who.empty() ? std::string("?") : who, n.p_correct,
             n.n_best, rng);
    if (missed || !single || !any_frame || who.empty()) continue;
    stamp(e.mutable_header(), "speaker", ++seq, t_ns);
    e.set_span_start_time_ns(t_ns - window);
    e.set_span_end_time_ns(t_ns);
    e.set_unknown(false);
    out.push_back({kSpeaker, {t_ns, t_ns + ms_to_ns(n.delay_ms), std::move(e)}});
  }
}

// ---------------------------------------------------------------- stereo

void simulate_stereo(const Scene& scene, const std::vector<TruthFrame>& truth, const StereoNoise& n,
                     std::uint64_t seed, std::vector<Ranked>& out) {
  Rng rng = node_rng(seed, kStereo);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const geometry::StereoRig rig = scene.robot.stereo_rig();
  std::uint64_t seq = 0;
  for (const clock::Nanos t_ns : capture_times(n.cycle_ms, truth.back().t_s)) {
    const TruthFrame& f = frame_at(truth, ns_to_s(t_ns));
    v1::StereoFrame frame;
    stamp(frame.mutable_header(), "stereo", ++seq, t_ns);
    frame.set_frame_index(seq - 1);
    for (const PersonTruth& p : f.people) {
      if (!p.in_view || p.occluded) continue;  // a person looking away is still a body
      const bool missed = u01(rng) < n.miss_probability;
      const double d = p.distance_m * std::max(0.05, 1.0 + gauss(rng) * n.distance_rel_sigma);
      const double az = p.body_azimuth_deg + gauss(rng) * n.azimuth_sigma_deg;
      const double el = p.elevation_deg + gauss(rng) * n.elevation_sigma_deg;
      if (missed) continue;
      auto* o = frame.add_objects();
      o->set_distance_m(d);
      o->set_azimuth_deg(geometry::wrap_deg(az));
      o->set_elevation_deg(el);
      o->set_width_m(n.body_width_m);
      o->set_disparity_px(rig.disparity_px(d * std::cos(geometry::deg_to_rad(az))));
    }
    out.push_back({kStereo, {t_ns, t_ns + ms_to_ns(n.delay_ms), std::move(frame)}});
  }
}

// ---------------------------------------------------------------- motor

void simulate_motor(const std::vector<TruthFrame>& truth, const MotorNoise& n, std::uint64_t seed,
                    std::vector<Ranked>& out) {
  Rng rng = node_rng(seed, kMotor);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uint64_t seq = 0;
  for (const clock::Nanos t_ns : capture_times(n.cycle_ms, truth.back().t_s)) {
    const double t_s = ns_to_s(t_ns);
    const TruthFrame& f = frame_at(truth, t_s);
    v1::MotorState m;
    stamp(m.mutable_header(), "motor", ++seq, t_ns);
    m.set_body_yaw_deg(geometry::wrap_deg(f.body_yaw_deg + gauss(rng) * n.yaw_sigma_deg));
    m.set_velocity_deg_s(yaw_velocity_deg_s(truth, t_s));
    m.set_target_yaw_deg(f.body_yaw_deg);
    m.set_mode(v1::MOTOR_REPLAY);
    out.push_back({kMotor, {t_ns, t_ns + ms_to_ns(n.delay_ms), std::move(m)}});
  }
}

}  // namespace

std::vector<SimEvent> simulate_events(const Scene& scene, const std::vector<TruthFrame>& truth,
                                      const EventNoise& noise, std::uint64_t seed) {
  if (truth.empty()) throw std::invalid_argument("simulate_events: no truth frames");
  check_cycle(noise.sound.cycle_ms, noise.sound.delay_ms, "sound");
  check_cycle(noise.face.cycle_ms, noise.face.delay_ms, "face");
  check_cycle(noise.speaker.cycle_ms, noise.speaker.delay_ms, "speaker");
  check_cycle(noise.stereo.cycle_ms, noise.stereo.delay_ms, "stereo");
  check_cycle(noise.motor.cycle_ms, noise.motor.delay_ms, "motor");
  check_probability(noise.sound.miss_probability, "sound.miss_probability");
  check_probability(noise.face.miss_probability, "face.miss_probability");
  check_probability(noise.face.p_correct, "face.p_correct");
  check_probability(noise.speaker.miss_probability, "speaker.miss_probability");
  check_probability(noise.speaker.p_correct, "speaker.p_correct");
  check_probability(noise.stereo.miss_probability, "stereo.miss_probability");
  if (!(noise.sound.false_alarm_per_s >= 0.0))
    throw std::invalid_argument("simulate_events: sound.false_alarm_per_s must be >= 0");
  if (!(noise.sound.candidate_step_deg > 0.0) || !(noise.sound.belief_width_deg > 0.0))
    throw std::invalid_argument("simulate_events: sound candidate step and width must be > 0");

  const auto enrolled = enrolled_names(scene, noise);
  std::vector<Ranked> all;
  if (noise.motor.enabled) simulate_motor(truth, noise.motor, seed, all);
  if (noise.sound.enabled) simulate_sound(scene, truth, noise.sound, seed, all);
  if (noise.face.enabled) simulate_face(scene, truth, noise.face, enrolled, seed, all);
  if (noise.stereo.enabled) simulate_stereo(scene, truth, noise.stereo, seed, all);
  if (noise.speaker.enabled) simulate_speaker(truth, noise.speaker, enrolled, seed, all);
  std::stable_sort(all.begin(), all.end(), [](const Ranked& a, const Ranked& b) {
    if (a.event.capture_time_ns != b.event.capture_time_ns)
      return a.event.capture_time_ns < b.event.capture_time_ns;
    return a.rank < b.rank;
  });
  std::vector<SimEvent> events;
  events.reserve(all.size());
  for (auto& r : all) events.push_back(std::move(r.event));
  return events;
}

std::vector<SimEvent> simulate_events(const Scene& scene, const std::vector<TruthFrame>& truth) {
  return simulate_events(scene, truth, scene.events, scene.seed);
}

std::vector<SimEvent> sorted_by_arrival(std::vector<SimEvent> events) {
  std::stable_sort(events.begin(), events.end(), [](const SimEvent& a, const SimEvent& b) {
    return a.arrival_time_ns < b.arrival_time_ns;
  });
  return events;
}

void write_event_log(const std::filesystem::path& path, const std::vector<SimEvent>& events,
                     const std::string& source) {
  auto writer = eventlog::open_log_writer(path.string());
  for (const SimEvent& e : sorted_by_arrival(events))
    eventlog::write_event(*writer, e.arrival_time_ns, e.proto(), source);
  writer->close();
}

}  // namespace sigtrack::sim
