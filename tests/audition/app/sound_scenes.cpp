#include "sound_scenes.hpp"

#include <fmt/format.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <ostream>
#include <stdexcept>

#include "../../support/child_process.hpp"
#include "../../support/temp_dir.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sim/binaural.hpp"
#include "sigtrack/sim/motor_noise.hpp"
#include "sigtrack/sim/voice.hpp"

namespace sigtrack::audition::apptest {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- rendering

const char* head_name(Head head) { return head == Head::kKemar ? "kemar" : "sphere"; }

void PrintTo(Head head, std::ostream* os) { *os << head_name(head) << " scenes"; }

const sim::HrirSet& hrirs(Head head) {
  static std::mutex mu;
  static std::unique_ptr<sim::SofaHrirSet> kemar;
  static std::unique_ptr<sim::SphereHrirSet> sphere;
  std::lock_guard lock(mu);
  if (head == Head::kKemar) {
    if (!kemar) kemar = std::make_unique<sim::SofaHrirSet>(sim::kKemarSofaPath, kFs);
    return *kemar;
  }
  if (!sphere) sphere = std::make_unique<sim::SphereHrirSet>();
  return *sphere;
}

std::string crossed_head_model(Head rendered_with) {
  return rendered_with == Head::kKemar ? "sphere" : "sofa";
}

fs::path voice_dir(const std::string& voice) {
  const fs::path dir = fs::path("/usr/share/asterisk/sounds") / voice;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error(
        "voice folder " + dir.string() +
        " is missing: install the Debian packages asterisk-core-sounds-en-wav, "
        "-it-wav, -fr-wav, -ru-wav (scripts/setup.sh)");
  }
  return dir;
}

std::size_t Scene::blocks() const {
  return static_cast<std::size_t>(std::floor(spec.duration_s / kBlockS + 1e-9));
}

double Scene::body_yaw_deg(double t_s) const {
  return spec.body_yaw_deg_at ? spec.body_yaw_deg_at(t_s) : 0.0;
}

double Scene::body_yaw_rate_deg_s(double t_s) const {
  if (!spec.body_yaw_deg_at) return 0.0;
  constexpr double kH = 1e-3;  // central difference over 2 ms: exact for piecewise-linear yaw
  return (spec.body_yaw_deg_at(t_s + kH) - spec.body_yaw_deg_at(t_s - kH)) / (2.0 * kH);
}

double Scene::truth_azimuth_deg(std::size_t talker, double t_s) const {
  double az = spec.talkers.at(talker).room_azimuth_deg - body_yaw_deg(t_s);
  while (az > 180.0) az -= 360.0;
  while (az <= -180.0) az += 360.0;
  return az;
}

bool Scene::speaking(std::size_t talker, double t_s, double tail_s) const {
  const auto& t = spec.talkers.at(talker);
  return t_s >= t.start_s && t_s < t.start_s + t.seconds + tail_s;
}

namespace {

std::size_t samples_of(double seconds) {
  return static_cast<std::size_t>(std::llround(seconds * kFs));
}

// Normalised autocorrelation pitch test of one sub-frame of the 8 kHz signal.
bool periodic(const std::vector<double>& y, std::size_t begin, std::size_t n) {
  constexpr double kRate = 8000.0;
  const int min_lag = static_cast<int>(kRate / 400.0);  // 400 Hz: a high voice
  const int max_lag = static_cast<int>(kRate / 80.0);   // 80 Hz: a low voice
  double best = 0.0;
  for (int lag = min_lag; lag <= max_lag; ++lag) {
    double xy = 0.0, xx = 0.0, yy = 0.0;
    for (std::size_t i = begin; i + static_cast<std::size_t>(lag) < begin + n; ++i) {
      const double a = y[i];
      const double c = y[i + static_cast<std::size_t>(lag)];
      xy += a * c;
      xx += a * a;
      yy += c * c;
    }
    if (xx > 0.0 && yy > 0.0) best = std::max(best, xy / std::sqrt(xx * yy));
  }
  return best >= 0.5;
}

// A voiced sub-frame is at most this far under the talker's loud speech (its 90th percentile):
// loud speech is about 5 dB over the talker's mean, so at 20 dB SNR (the accuracy scenes)
// a sound 20 dB under it is still about 5 dB over the noise; anything quieter no localizer can be
// asked to place.
constexpr double kVoicedWithinDb = 20.0;

}  // namespace

std::vector<bool> voiced_blocks(const std::vector<float>& dry, std::size_t blocks) {
  // The recordings are 8 kHz: analyse at 8 kHz (6-sample means of the 48 kHz signal).
  constexpr std::size_t kDecimation = kFs / 8000;
  std::vector<double> y(dry.size() / kDecimation);
  for (std::size_t i = 0; i < y.size(); ++i) {
    double s = 0.0;
    for (std::size_t j = 0; j < kDecimation; ++j) s += dry[i * kDecimation + j];
    y[i] = s / kDecimation;
  }
  constexpr std::size_t kSub = 160;  // 20 ms at 8 kHz
  constexpr std::size_t kSubPerBlock = 5;
  const std::size_t subs = std::min(y.size() / kSub, blocks * kSubPerBlock);
  std::vector<double> energy(subs);
  for (std::size_t k = 0; k < subs; ++k) {
    double e = 0.0;
    for (std::size_t i = k * kSub; i < (k + 1) * kSub; ++i) e += y[i] * y[i];
    energy[k] = e / kSub;
  }
  std::vector<double> sorted;
  for (double e : energy)
    if (e > 0.0) sorted.push_back(e);
  std::vector<bool> out(blocks, false);
  if (sorted.empty()) return out;
  std::sort(sorted.begin(), sorted.end());
  const double loud =
      sorted[static_cast<std::size_t>(0.9 * static_cast<double>(sorted.size() - 1))];
  const double threshold = loud * std::pow(10.0, -kVoicedWithinDb / 10.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    std::size_t voiced = 0;
    for (std::size_t k = b * kSubPerBlock; k < (b + 1) * kSubPerBlock && k < subs; ++k) {
      // The pitch window is 40 ms (two sub-frames) so that an 80 Hz period fits three times.
      const std::size_t n = std::min<std::size_t>(2 * kSub, y.size() - k * kSub);
      if (energy[k] >= threshold && periodic(y, k * kSub, n)) ++voiced;
    }
    out[b] = 2 * voiced >= kSubPerBlock;
  }
  return out;
}

Scene empty_scene(double seconds, Head head) {
  Scene s;
  s.spec.head = head;
  s.spec.duration_s = seconds;
  s.left.assign(samples_of(seconds), 0.0F);
  s.right = s.left;
  return s;
}

Scene render_scene(const SceneSpec& spec) {
  Scene scene;
  scene.spec = spec;
  const std::size_t total = samples_of(spec.duration_s);
  scene.left.assign(total, 0.0F);
  scene.right.assign(total, 0.0F);
  const auto& hrir = hrirs(spec.head);
  // Render each talker over its own span (plus its reverberation) and add it in place.
  constexpr double kTailS = 0.5;  // > RT60 0.2 s: the late tail has died by 60 dB
  for (std::size_t k = 0; k < spec.talkers.size(); ++k) {
    const Talker& t = spec.talkers[k];
    std::vector<float> mono = sim::load_voice(voice_dir(t.voice), t.seconds, t.first_file, kFs);
    // sig-scene's loudness rule: the RMS over the samples above 1e-4 of full scale (the
    // recordings' digital silence between words is below it).
    double energy = 0.0;
    std::size_t active = 0;
    for (float v : mono) {
      if (std::abs(v) > 1e-4F) {
        energy += static_cast<double>(v) * v;
        ++active;
      }
    }
    if (active == 0)
      throw std::runtime_error("no speech in " + t.voice + " from file " +
                               std::to_string(t.first_file));
    const auto gain = static_cast<float>(kSpeechRmsAt1m / std::sqrt(energy / active));
    for (auto& v : mono) v *= gain;
    const std::size_t speech = mono.size();
    mono.resize(speech + samples_of(kTailS), 0.0F);
    const double t0 = t.start_s;
    sim::RenderOptions ro;
    ro.seed = spec.seed * 1000 + k;
    if (spec.rt60_s > 0.0) {
      sim::ShoeboxRoom room;
      room.rt60_s = spec.rt60_s;
      if (spec.body_yaw_deg_at) {
        room.head_yaw_deg_at = [f = spec.body_yaw_deg_at, t0](double ts) { return f(t0 + ts); };
      }
      ro.room = room;
    }
    const sim::DirectionFn direction = [&scene, k, t0, &t](double ts) {
      return sim::SourceState{scene.truth_azimuth_deg(k, t0 + ts), 0.0, t.distance_m};
    };
    const sim::StereoSignal ears = sim::render_source(mono, direction, hrir, ro);
    const std::size_t offset = samples_of(t0);
    for (std::size_t i = 0; i < ears.left.size() && offset + i < total; ++i) {
      scene.left[offset + i] += ears.left[i];
      scene.right[offset + i] += ears.right[i];
    }
    // The dry speech on the scene's timeline, for the voicing truth.
    std::vector<float> dry(total, 0.0F);
    for (std::size_t i = 0; i < speech && offset + i < total; ++i) dry[offset + i] = mono[i];
    scene.voiced.push_back(voiced_blocks(dry, scene.blocks()));
  }
  if (spec.motor_noise) {
    sim::StereoSignal ears;
    ears.left = std::move(scene.left);
    ears.right = std::move(scene.right);
    sim::MotorNoiseOptions mo;
    mo.seed = spec.seed + 77;
    mo.yaw_rate_deg_s_at = [&scene](double ts) { return scene.body_yaw_rate_deg_s(ts); };
    sim::BodyMicSignals inner = sim::add_motor_noise(ears, mo);
    scene.left = std::move(ears.left);
    scene.right = std::move(ears.right);
    scene.inner_left = std::move(inner.inner_left);
    scene.inner_right = std::move(inner.inner_right);
  }
  // The speech level the SNR refers to: the ears over every block where someone is voiced.
  double sum = 0.0;
  std::size_t n = 0;
  const std::size_t per_block = samples_of(kBlockS);
  for (std::size_t b = 0; b < scene.blocks(); ++b) {
    bool any = false;
    for (const auto& v : scene.voiced) any = any || v[b];
    if (!any) continue;
    for (std::size_t i = b * per_block; i < (b + 1) * per_block && i < total; ++i) {
      sum += static_cast<double>(scene.left[i]) * scene.left[i] +
             static_cast<double>(scene.right[i]) * scene.right[i];
      n += 2;
    }
  }
  scene.speech_rms = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  return scene;
}

void write_wav(const fs::path& path, const std::vector<std::vector<float>>& channels,
               int sample_rate_hz) {
  if (channels.empty()) throw std::invalid_argument("write_wav: no channels");
  const std::size_t frames = channels.front().size();
  std::vector<float> interleaved(frames * channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (channels[c].size() != frames) throw std::invalid_argument("write_wav: unequal channels");
    for (std::size_t i = 0; i < frames; ++i) interleaved[i * channels.size() + c] = channels[c][i];
  }
  SF_INFO info{};
  info.samplerate = sample_rate_hz;
  info.channels = static_cast<int>(channels.size());
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  if (f == nullptr)
    throw std::runtime_error("cannot write " + path.string() + ": " + sf_strerror(nullptr));
  const auto written = sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(frames));
  sf_close(f);
  if (written != static_cast<sf_count_t>(frames))
    throw std::runtime_error("short write to " + path.string());
}

void write_scene_wav(const Scene& scene, const fs::path& path, const WavOptions& options) {
  if (options.channels != 2 && options.channels != 4)
    throw std::invalid_argument("write_scene_wav: 2 or 4 channels");
  const double rms = options.noise_rms >= 0.0
                         ? options.noise_rms
                         : scene.speech_rms / std::pow(10.0, options.snr_db / 20.0);
  sim::StereoSignal ears;
  ears.left = scene.left;
  ears.right = scene.right;
  sim::add_background_noise(ears, rms, options.noise_seed);
  std::vector<std::vector<float>> channels{std::move(ears.left), std::move(ears.right)};
  if (options.channels == 4) {
    // The inner mics have their own self-noise at the same level (independent seed).
    sim::StereoSignal inner;
    inner.left =
        scene.inner_left.empty() ? std::vector<float>(scene.left.size(), 0.0F) : scene.inner_left;
    inner.right =
        scene.inner_right.empty() ? std::vector<float>(scene.left.size(), 0.0F) : scene.inner_right;
    sim::add_background_noise(inner, rms, options.noise_seed + 1);
    channels.push_back(std::move(inner.left));
    channels.push_back(std::move(inner.right));
  }
  write_wav(path, channels, kFs);
}

void write_motor_log(const Scene& scene, const fs::path& path, double period_s) {
  auto writer = eventlog::open_log_writer(path.string());
  std::uint64_t sequence = 0;
  for (double t = 0.0; t <= scene.spec.duration_s + 1e-9; t += period_s) {
    v1::MotorState m;
    const auto t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    m.mutable_header()->set_node("motor");
    m.mutable_header()->set_sequence(++sequence);
    m.mutable_header()->set_capture_time_ns(t_ns);
    m.mutable_header()->set_local_capture_time_ns(t_ns);
    m.set_body_yaw_deg(scene.body_yaw_deg(t));
    m.set_velocity_deg_s(scene.body_yaw_rate_deg_s(t));
    m.set_target_yaw_deg(scene.body_yaw_deg(t));
    eventlog::write_event(*writer, t_ns, m);
  }
  writer->close();
}

// ---------------------------------------------------------------- running sig-sound

bool keeping_files() {
  const char* keep = std::getenv("SIGTRACK_SOUND_TEST_KEEP");
  return keep != nullptr && *keep != '\0';
}

const fs::path& work_dir(const std::string& tag) {
  static std::mutex mu;
  static std::map<std::string, std::unique_ptr<testing::TempDir>> temporary;
  static std::map<std::string, fs::path> kept;
  std::lock_guard lock(mu);
  if (keeping_files()) {
    auto& dir = kept[tag];
    if (dir.empty()) {
      dir = fs::path(std::getenv("SIGTRACK_SOUND_TEST_KEEP")) / tag;
      fs::create_directories(dir);
    }
    return dir;
  }
  auto& dir = temporary[tag];
  if (!dir) dir = std::make_unique<testing::TempDir>(tag);
  return dir->path();
}

void write_truth(const Scene& scene, const fs::path& path) {
  std::ofstream out(path);
  out << "# block_start_s then per talker: voiced (0/1) and true azimuth (deg, body frame)\n";
  for (std::size_t b = 0; b < scene.blocks(); ++b) {
    const double t = static_cast<double>(b) * kBlockS;
    out << fmt::format("{:.1f}", t);
    for (std::size_t k = 0; k < scene.spec.talkers.size(); ++k)
      out << fmt::format(" {} {:.1f}", scene.voiced[k][b] ? 1 : 0,
                         scene.truth_azimuth_deg(k, t + kBlockS / 2));
    out << "\n";
  }
}

std::vector<Event> read_events(const fs::path& path) {
  auto reader = eventlog::open_log_reader(path.string());
  std::vector<Event> out;
  while (auto rec = reader->next()) {
    if (rec->type != v1::SOUND_EVENT) continue;
    const auto msg = eventlog::parse_event(*rec);
    if (!msg) throw std::runtime_error(path.string() + ": a sound event that does not parse");
    const auto& e = static_cast<const v1::SoundEvent&>(*msg);
    Event ev;
    ev.capture_s = static_cast<double>(e.header().capture_time_ns()) / 1e9;
    ev.time_s = ev.capture_s + std::max(0.0, e.frame_duration_ms()) / 2e3;
    if (e.candidates_size() > 0) {
      ev.azimuth_deg = e.candidates(0).azimuth_deg();
      ev.belief = e.candidates(0).belief();
    } else {
      ev.azimuth_deg = std::numeric_limits<double>::quiet_NaN();
    }
    ev.power_db = e.power_db();
    ev.f0_hz = e.f0_hz();
    ev.motor_noise = e.motor_noise();
    out.push_back(ev);
  }
  if (reader->error()) throw std::runtime_error(reader->error()->message());
  return out;
}

std::string Localizer::name() const { return method + "/" + head_model; }

std::vector<std::string> Localizer::args() const {
  return {"--audition.localization.method", method, "--audition.localization.head_model",
          head_model};
}

std::vector<RunResult> run_sig_sound_all(const std::vector<RunSpec>& runs, const fs::path& dir,
                                         std::chrono::milliseconds timeout) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<testing::ChildProcess>> children;
  for (const auto& run : runs) {
    std::vector<std::string> argv{"--input",      run.wav.string(),
                                  "--events-out", (dir / (run.tag + ".jsonl")).string(),
                                  "--log-level",  "info"};
    argv.insert(argv.end(), run.args.begin(), run.args.end());
    children.push_back(std::make_unique<testing::ChildProcess>("sig-sound", argv, dir, run.tag));
  }
  std::vector<RunResult> results(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto left = timeout - std::chrono::duration_cast<std::chrono::milliseconds>(
                                    std::chrono::steady_clock::now() - start);
    RunResult& r = results[i];
    r.exit_code = children[i]->wait(std::max(left, std::chrono::milliseconds(0)));
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.err = children[i]->err();
    if (r.exit_code == 0) r.events = read_events(dir / (runs[i].tag + ".jsonl"));
  }
  return results;
}

RunResult run_sig_sound(const fs::path& wav, const fs::path& dir, const std::string& tag,
                        const std::vector<std::string>& args, std::chrono::milliseconds timeout) {
  return std::move(run_sig_sound_all({{wav, tag, args}}, dir, timeout).front());
}

// ---------------------------------------------------------------- scoring

namespace {

double mean(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                   : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double angle_error(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

}  // namespace

double TalkerScore::mae_deg() const { return mean(abs_error_deg); }
double TalkerScore::share_within() const {
  return voiced_blocks > 0 ? static_cast<double>(blocks_within) / voiced_blocks : 0.0;
}
double TalkerScore::coverage() const {
  return voiced_blocks > 0 ? static_cast<double>(blocks_with_event) / voiced_blocks : 0.0;
}

double SceneScore::mae_deg() const {
  std::vector<double> all;
  for (const auto& t : talkers)
    all.insert(all.end(), t.abs_error_deg.begin(), t.abs_error_deg.end());
  return mean(all);
}
double SceneScore::share_within() const {
  std::size_t voiced = 0, within = 0;
  for (const auto& t : talkers) {
    voiced += t.voiced_blocks;
    within += t.blocks_within;
  }
  return voiced > 0 ? static_cast<double>(within) / static_cast<double>(voiced) : 0.0;
}
double SceneScore::coverage() const {
  std::size_t voiced = 0, with = 0;
  for (const auto& t : talkers) {
    voiced += t.voiced_blocks;
    with += t.blocks_with_event;
  }
  return voiced > 0 ? static_cast<double>(with) / static_cast<double>(voiced) : 0.0;
}
double SceneScore::share_all_reported() const {
  return both_voiced_blocks > 0
             ? static_cast<double>(all_reported_blocks) / static_cast<double>(both_voiced_blocks)
             : 0.0;
}
double SceneScore::false_sources_per_10s() const {
  return duration_s > 0.0 ? 10.0 * static_cast<double>(false_sources) / duration_s : 0.0;
}

std::string SceneScore::summary() const {
  std::size_t voiced = 0;
  for (const auto& t : talkers) voiced += t.voiced_blocks;
  std::string s = fmt::format(
      "MAE {:5.2f} deg, within +-10 deg {:5.1f} % of {} voiced blocks (coverage {:5.1f} %), {} "
      "events, {} candidate false alarms, {} false sources ({:.2f} per 10 s of {:.1f} s)",
      mae_deg(), 100.0 * share_within(), voiced, 100.0 * coverage(), events, candidate_false_alarms,
      false_sources, false_sources_per_10s(), duration_s);
  if (both_voiced_blocks > 0) {
    s += fmt::format("; all talkers reported in {:5.1f} % of {} blocks where all speak",
                     100.0 * share_all_reported(), both_voiced_blocks);
  }
  return s;
}

SceneScore score(const Scene& scene, const std::vector<Event>& events,
                 const ScoreOptions& options) {
  const std::size_t n_talkers = scene.spec.talkers.size();
  const std::size_t n_blocks = scene.blocks();
  const auto included = [&](double t_s) { return !options.include || options.include(t_s); };
  SceneScore s;
  s.talkers.resize(n_talkers);
  // best[block][talker] = index of the strongest event assigned to that talker in the block.
  std::vector<std::vector<std::optional<std::size_t>>> best(
      n_blocks, std::vector<std::optional<std::size_t>>(n_talkers));
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if (e.time_s < 0.0 || !included(e.time_s)) continue;
    ++s.events;
    std::optional<std::size_t> nearest;
    double nearest_error = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n_talkers; ++k) {
      if (!scene.speaking(k, e.time_s)) continue;
      const double err = angle_error(e.azimuth_deg, scene.truth_azimuth_deg(k, e.time_s));
      if (err < nearest_error) {
        nearest_error = err;
        nearest = k;
      }
    }
    if (!nearest || !(nearest_error <= options.false_source_deg)) ++s.false_sources;
    if (!nearest) continue;
    const auto b = static_cast<std::size_t>(e.time_s / kBlockS);
    if (b >= n_blocks) continue;
    auto& slot = best[b][*nearest];
    if (!slot || events[*slot].power_db < e.power_db) slot = i;
  }
  std::size_t scored = 0;
  for (std::size_t b = 0; b < n_blocks; ++b) {
    const double centre_s = (static_cast<double>(b) + 0.5) * kBlockS;
    if (!included(centre_s)) continue;
    s.duration_s += kBlockS;
    std::size_t speaking = 0;
    bool all_voiced = true;
    bool all_reported = true;
    for (std::size_t k = 0; k < n_talkers; ++k) {
      const bool voiced = scene.voiced[k][b];
      if (scene.speaking(k, centre_s, 0.0)) {
        ++speaking;
        all_voiced = all_voiced && voiced;
      }
      bool within = false;
      if (voiced) {
        auto& t = s.talkers[k];
        ++t.voiced_blocks;
        if (best[b][k]) {
          ++scored;  // the block's one direction for this talker; the rest are candidates
          const Event& e = events[*best[b][k]];
          const double err = angle_error(e.azimuth_deg, scene.truth_azimuth_deg(k, e.time_s));
          ++t.blocks_with_event;
          t.abs_error_deg.push_back(err);
          within = err <= options.within_deg;
          if (within) ++t.blocks_within;
        }
      }
      if (scene.speaking(k, centre_s, 0.0)) all_reported = all_reported && within;
    }
    if (speaking >= 2 && all_voiced) {
      ++s.both_voiced_blocks;
      if (all_reported) ++s.all_reported_blocks;
    }
  }
  s.candidate_false_alarms = s.events - scored;
  return s;
}

SceneScore pool(const std::vector<SceneScore>& scores) {
  SceneScore p;
  for (const auto& s : scores) {
    p.talkers.insert(p.talkers.end(), s.talkers.begin(), s.talkers.end());
    p.events += s.events;
    p.candidate_false_alarms += s.candidate_false_alarms;
    p.false_sources += s.false_sources;
    p.both_voiced_blocks += s.both_voiced_blocks;
    p.all_reported_blocks += s.all_reported_blocks;
    p.duration_s += s.duration_s;
  }
  return p;
}

}  // namespace sigtrack::audition::apptest
