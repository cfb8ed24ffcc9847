#include "sigtrack/sim/scene_audio.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sigtrack/sim/motor_noise.hpp"
#include "sigtrack/sim/truth.hpp"
#include "sigtrack/sim/voice.hpp"

namespace sigtrack::sim {

std::vector<float> SceneAudio::interleaved(int channels) const {
  const std::size_t n = ears.left.size();
  std::vector<float> out(n * static_cast<std::size_t>(channels));
  for (std::size_t i = 0; i < n; ++i) {
    float* f = &out[i * static_cast<std::size_t>(channels)];
    f[0] = ears.left[i];
    f[1] = ears.right[i];
    if (channels >= 4) {
      f[2] = inner_left[i];
      f[3] = inner_right[i];
    }
  }
  return out;
}

std::unique_ptr<HrirSet> make_hrir_set(const Scene& scene, int sample_rate_hz) {
  if (scene.robot.head_model == HeadModelKind::kKemar)
    return std::make_unique<SofaHrirSet>(kKemarSofaPath, sample_rate_hz);
  SphereHrirSet::Params p;
  p.head_radius_m = scene.robot.sphere_radius_m;
  p.sample_rate_hz = sample_rate_hz;
  return std::make_unique<SphereHrirSet>(p);
}

std::vector<float> speech_track(const Person& person, double duration_s, int sample_rate_hz) {
  const auto total = static_cast<std::size_t>(std::ceil(duration_s * sample_rate_hz));
  std::vector<float> track(total, 0.0f);
  if (person.speaking.empty()) return track;
  std::vector<float> voice;
  double needed_s = 0;
  for (const auto& iv : person.speaking) needed_s += iv.end_s - iv.start_s;
  for (const auto& file : person.voice) {
    if (static_cast<double>(voice.size()) >= needed_s * sample_rate_hz) break;
    const auto part = load_mono(file, sample_rate_hz);
    voice.insert(voice.end(), part.begin(), part.end());
  }
  if (voice.empty()) return track;
  // Loudness: every voice at the same RMS over its voiced part, so scenes do not depend on how
  // loud each recording happened to be.
  double energy = 0;
  std::size_t voiced = 0;
  for (float s : voice)
    if (std::abs(s) > 1e-4f) {
      energy += static_cast<double>(s) * s;
      ++voiced;
    }
  const double rms = voiced > 0 ? std::sqrt(energy / static_cast<double>(voiced)) : 0.0;
  const float gain = rms > 0 ? static_cast<float>(kVoiceRmsAt1m / rms) : 0.0f;
  std::size_t read = 0;
  for (const auto& iv : person.speaking) {
    const auto a = static_cast<std::size_t>(std::llround(iv.start_s * sample_rate_hz));
    const auto b =
        std::min(total, static_cast<std::size_t>(std::llround(iv.end_s * sample_rate_hz)));
    for (std::size_t i = a; i < b; ++i) track[i] = gain * voice[read++ % voice.size()];
  }
  return track;
}

SceneAudio render_scene_audio(const Scene& scene, const HrirSet& hrirs, int sample_rate_hz) {
  const auto yaw_at = [&scene](double t) { return body_yaw_at(scene, t); };
  RenderOptions options;
  options.seed = scene.seed;
  ShoeboxRoom room;
  room.size_m = scene.room.size_m;
  room.rt60_s = scene.room.rt60_s;
  room.head_position_m = {scene.robot.x_m, scene.robot.y_m, scene.robot.head_height_m};
  room.head_yaw_deg_at = yaw_at;
  if (scene.room.rt60_s > 0) options.room = room;

  SceneAudio out;
  out.sample_rate_hz = sample_rate_hz;
  const auto n = static_cast<std::size_t>(std::ceil(scene.duration_s * sample_rate_hz));
  out.ears.left.assign(n, 0.0f);
  out.ears.right.assign(n, 0.0f);
  out.ears.sample_rate_hz = sample_rate_hz;
  for (std::size_t k = 0; k < scene.people.size(); ++k) {
    const Person& person = scene.people[k];
    const auto mono = speech_track(person, scene.duration_s, sample_rate_hz);
    // Direction relative to the body, from the same truth the scorer uses, sampled on the
    // truth's 10 ms grid and interpolated in between (people and the body move smoothly).
    std::vector<double> times;
    std::vector<SourceState> states;
    for (double t = 0.0; t <= scene.duration_s + kTruthStep_s; t += kTruthStep_s) {
      const auto frame = truth_at(scene, t, yaw_at(t));
      const auto& p = frame.people[k];
      const double d3 = std::hypot(p.distance_m, person.head_height_m - scene.robot.head_height_m);
      times.push_back(t);
      states.push_back(SourceState{p.body_azimuth_deg, p.elevation_deg, d3});
    }
    const DirectionFn direction = sampled_direction(std::move(times), std::move(states));
    auto opts = options;
    opts.seed = scene.seed + 1000 * (k + 1);  // each talker's own tail noise
    const auto rendered = render_source(mono, direction, hrirs, opts);
    for (std::size_t i = 0; i < n && i < rendered.left.size(); ++i) {
      out.ears.left[i] += rendered.left[i];
      out.ears.right[i] += rendered.right[i];
    }
  }
  if (scene.room.noise_level_db > 0)
    add_background_noise(out.ears,
                         std::pow(10.0, (scene.room.noise_level_db - kFullScaleDbSpl) / 20.0),
                         scene.seed + 1);
  MotorNoiseOptions motor;
  motor.seed = scene.seed + 2;
  motor.yaw_rate_deg_s_at = [&scene](double t) { return body_yaw_rate_at(scene, t); };
  const auto inner = add_motor_noise(out.ears, motor);
  out.inner_left = inner.inner_left;
  out.inner_right = inner.inner_right;
  return out;
}

}  // namespace sigtrack::sim
