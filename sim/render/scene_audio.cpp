#include "sigtrack/sim/scene_audio.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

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

BodyMotionFn scene_body_motion(const Scene& scene) {
  return [&scene](double t_s) {
    return BodyMotion{body_yaw_at(scene, t_s), body_yaw_rate_at(scene, t_s)};
  };
}

struct SceneAudioStream::Impl {
  struct Talker {
    std::size_t person = 0;  // index in scene.people
    std::vector<float> mono;
    RenderOptions options;
    std::optional<BinauralStream> stream;
  };

  Impl(const Scene& scene_in, const HrirSet& hrirs_in, BodyMotionFn motion_in, int fs_in)
      : scene(scene_in),
        hrirs(hrirs_in),
        motion(std::move(motion_in)),
        fs(fs_in),
        total(static_cast<std::size_t>(std::ceil(scene_in.duration_s * fs_in))) {
    if (!motion) throw std::invalid_argument("SceneAudioStream: no body motion function");
    if (hrirs.sample_rate_hz() != fs) {
      throw std::invalid_argument("SceneAudioStream: HRIRs at " +
                                  std::to_string(hrirs.sample_rate_hz()) + " Hz, rendering at " +
                                  std::to_string(fs) + " Hz");
    }
    RenderOptions options;
    options.seed = scene.seed;
    if (scene.room.rt60_s > 0) {
      ShoeboxRoom room;
      room.size_m = scene.room.size_m;
      room.rt60_s = scene.room.rt60_s;
      room.head_position_m = {scene.robot.x_m, scene.robot.y_m, scene.robot.head_height_m};
      options.room = room;  // the head's yaw is given per block
    }
    block = options.block_size;

    bed.sample_rate_hz = fs;
    bed.left.assign(total, 0.0F);
    bed.right.assign(total, 0.0F);
    // The late tails do not follow motion (a diffuse field): taken at t = 0 with the scene's own
    // body yaw, so they are the same whatever the motor does later.
    const double yaw0 = body_yaw_at(scene, 0.0);
    const TruthFrame truth0 = truth_at(scene, 0.0, yaw0);
    talkers.reserve(scene.people.size());
    for (std::size_t k = 0; k < scene.people.size(); ++k) {
      const Person& person = scene.people[k];
      if (person.speaking.empty()) continue;  // silent all along: renders to exact zeros
      Talker t;
      t.person = k;
      t.mono = speech_track(person, scene.duration_s, fs);
      t.options = options;
      t.options.seed = scene.seed + 1000 * (k + 1);  // each talker's own tail noise
      if (t.options.room) {
        const StereoSignal tail =
            render_late_tail(t.mono, direction(truth0, k), yaw0, fs, t.options);
        for (std::size_t i = 0; i < total && i < tail.left.size(); ++i) {
          bed.left[i] += tail.left[i];
          bed.right[i] += tail.right[i];
        }
      }
      talkers.push_back(std::move(t));
    }
    if (scene.room.noise_level_db > 0) {
      add_background_noise(bed,
                           std::pow(10.0, (scene.room.noise_level_db - kFullScaleDbSpl) / 20.0),
                           scene.seed + 1);
    }
    motor_options.seed = scene.seed + 2;
    motor_options.yaw_rate_deg_s_at = [this](double t_s) { return motion(t_s).yaw_rate_deg_s; };
    for (auto& b : buffer) b.resize(block);
  }

  // Where talker `k` is relative to the head, from the same truth the scorer uses.
  SourceState direction(const TruthFrame& frame, std::size_t k) const {
    const auto& p = frame.people[k];
    const double d3 =
        std::hypot(p.distance_m, scene.people[k].head_height_m - scene.robot.head_height_m);
    return SourceState{p.body_azimuth_deg, p.elevation_deg, d3};
  }

  void seek(std::size_t sample) {
    next = std::min(sample, total);
    block_next = next;
    buffered = offset = 0;
    started = true;
    const double t_s = static_cast<double>(next) / fs;
    const double yaw = motion(t_s).yaw_deg;
    const TruthFrame frame = truth_at(scene, t_s, yaw);
    for (auto& t : talkers) {
      t.stream.emplace(t.mono, hrirs, t.options, direction(frame, t.person), yaw, next);
    }
    motor.emplace(fs, motor_options, next);
  }

  // The next block into `buffer`: talkers, tails and noise, motor noise and the inner mics.
  void render_block() {
    const std::size_t n0 = block_next;
    const std::size_t count = std::min(block, total - n0);
    for (auto& b : buffer) std::fill(b.begin(), b.end(), 0.0F);
    const double t_end = static_cast<double>(n0 + block) / fs;
    const double yaw = motion(t_end).yaw_deg;
    const TruthFrame frame = truth_at(scene, t_end, yaw);
    std::span<float> left = std::span<float>(buffer[0]).first(count);
    std::span<float> right = std::span<float>(buffer[1]).first(count);
    for (auto& t : talkers) t.stream->render_block(direction(frame, t.person), yaw, left, right);
    for (std::size_t i = 0; i < count; ++i) {
      left[i] += bed.left[n0 + i];
      right[i] += bed.right[n0 + i];
    }
    motor->mix(left, right, std::span<float>(buffer[2]).first(count),
               std::span<float>(buffer[3]).first(count));
    block_next += block;
    buffered = count;
    offset = 0;
  }

  std::size_t render(std::size_t frames, const std::array<std::span<float>, 4>& channels) {
    if (!started) seek(next);
    frames = std::min(frames, total - next);
    for (const auto& c : channels) {
      if (!c.empty() && c.size() < frames)
        throw std::invalid_argument("SceneAudioStream::render: a channel span is too short");
    }
    std::size_t produced = 0;
    while (produced < frames) {
      if (offset == buffered) render_block();
      const std::size_t take = std::min(frames - produced, buffered - offset);
      for (std::size_t c = 0; c < 4; ++c) {
        if (channels[c].empty()) continue;
        std::copy_n(buffer[c].begin() + static_cast<std::ptrdiff_t>(offset), take,
                    channels[c].begin() + static_cast<std::ptrdiff_t>(produced));
      }
      offset += take;
      produced += take;
      next += take;
    }
    return produced;
  }

  Scene scene;
  const HrirSet& hrirs;
  BodyMotionFn motion;
  int fs;
  std::size_t total;
  std::size_t block = 1024;
  std::vector<Talker> talkers;  // the people who speak at all
  StereoSignal bed;             // late tails and background noise, whole scene
  MotorNoiseOptions motor_options;
  std::optional<MotorNoiseStream> motor;
  bool started = false;
  std::size_t next = 0;        // next sample render() hands out
  std::size_t block_next = 0;  // first sample of the next block to render
  std::size_t buffered = 0;    // samples of the last rendered block in `buffer`
  std::size_t offset = 0;      // of those, already handed out
  std::array<std::vector<float>, 4> buffer;
};

SceneAudioStream::SceneAudioStream(const Scene& scene, const HrirSet& hrirs,
                                   BodyMotionFn body_motion_at, int sample_rate_hz)
    : impl_(std::make_unique<Impl>(scene, hrirs, std::move(body_motion_at), sample_rate_hz)) {}
SceneAudioStream::~SceneAudioStream() = default;

int SceneAudioStream::sample_rate_hz() const { return impl_->fs; }
std::size_t SceneAudioStream::total_samples() const { return impl_->total; }
std::size_t SceneAudioStream::next_sample() const { return impl_->next; }
void SceneAudioStream::seek(std::size_t sample) { impl_->seek(sample); }

std::size_t SceneAudioStream::render(std::size_t frames, std::array<std::span<float>, 4> channels) {
  return impl_->render(frames, channels);
}

std::size_t SceneAudioStream::render_interleaved(std::size_t frames, int channels,
                                                 std::vector<float>& interleaved) {
  if (channels != 2 && channels != 4) {
    throw std::invalid_argument("SceneAudioStream: channels must be 2 or 4, not " +
                                std::to_string(channels));
  }
  frames = std::min(frames, total_samples() - next_sample());
  std::array<std::vector<float>, 4> planar;
  std::array<std::span<float>, 4> spans;
  for (std::size_t c = 0; c < static_cast<std::size_t>(channels); ++c) {
    planar[c].resize(frames);
    spans[c] = planar[c];
  }
  const std::size_t n = render(frames, spans);
  const auto ch = static_cast<std::size_t>(channels);
  const std::size_t first = interleaved.size();
  interleaved.resize(first + n * ch);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < ch; ++c) interleaved[first + i * ch + c] = planar[c][i];
  return n;
}

SceneAudio render_scene_audio(const Scene& scene, const HrirSet& hrirs, int sample_rate_hz) {
  SceneAudioStream stream(scene, hrirs, scene_body_motion(scene), sample_rate_hz);
  const std::size_t n = stream.total_samples();
  SceneAudio out;
  out.sample_rate_hz = sample_rate_hz;
  out.ears.sample_rate_hz = sample_rate_hz;
  out.ears.left.assign(n, 0.0F);
  out.ears.right.assign(n, 0.0F);
  out.inner_left.assign(n, 0.0F);
  out.inner_right.assign(n, 0.0F);
  stream.render(n, {out.ears.left, out.ears.right, out.inner_left, out.inner_right});
  return out;
}

}  // namespace sigtrack::sim
