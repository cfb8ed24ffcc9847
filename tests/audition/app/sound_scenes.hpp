#pragma once
// Scenes for sig-sound's end-to-end tests (issue 4, "Accuracy"): recorded speech rendered by the
// simulator library (sim/audio) with a dummy head or a rigid sphere, in a shoebox room, with
// background and motor noise; the real sig-sound binary run on the WAV; its events read back
// and scored against the truth the rendering knows, one direction per talker per 0.1 s block.
//
// Nothing here looks at sig-sound's code: the truth comes from the rendering (directions, body
// yaw) and from the dry speech (which 0.1 s blocks are voiced), never from the program's output.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "sigtrack/sim/hrir.hpp"

namespace sigtrack::audition::apptest {

inline constexpr int kFs = 48000;       // both papers: 48 kHz (config/sound.yaml)
inline constexpr double kBlockS = 0.1;  // issue 4: one direction per talker per 0.1 s
// Every voice is scaled to this RMS over its active samples at 1 m (1/r beyond), the level
// sig-scene gives its talkers (sim/render's kVoiceRmsAt1m), so that the simulator's motor noise
// (sim::MotorNoiseOptions, made for that level) is as loud against the speech as in a scene.
inline constexpr double kSpeechRmsAt1m = 0.00178;

// ---------------------------------------------------------------- rendering

enum class Head { kKemar, kSphere };
const char* head_name(Head head);
void PrintTo(Head head, std::ostream* os);  // GoogleTest's name for a parameter
// The renderer's HRIRs (built once per process: reading the SOFA file takes a while).
const sim::HrirSet& hrirs(Head head);
// The localizer's head model crossed with the renderer's (issue 4: never a head model on scenes
// rendered from the same data): KEMAR scenes -> the rigid sphere, sphere scenes -> KEMAR (sofa).
std::string crossed_head_model(Head rendered_with);

// /usr/share/asterisk/sounds/<voice>; throws naming the Debian package when it is missing.
std::filesystem::path voice_dir(const std::string& voice);

struct Talker {
  std::string voice = "en_US_f_Allison";  // an Asterisk voice folder (DATA.md)
  std::size_t first_file = 0;             // load_voice()'s first file: which words
  double start_s = 0.0;                   // in the scene
  double seconds = 3.0;                   // of speech (pauses between the prompts included)
  double room_azimuth_deg = 0.0;          // where the talker stands at body yaw 0 (REP 103)
  double distance_m = 1.5;
};

struct SceneSpec {
  Head head = Head::kKemar;
  double rt60_s = 0.2;  // <= 0: anechoic
  double duration_s = 4.0;
  std::vector<Talker> talkers;
  std::function<double(double t_s)> body_yaw_deg_at;  // empty: the body stays at 0
  bool motor_noise = false;  // sim::add_motor_noise with the yaw rate of body_yaw_deg_at
  std::uint64_t seed = 1;
};

// A rendered scene without background noise (added when the WAV is written, so that one render
// serves several SNRs).
struct Scene {
  SceneSpec spec;
  std::vector<float> left, right;              // ears: the talkers (and motor noise)
  std::vector<float> inner_left, inner_right;  // inner body mics (motor_noise only)
  std::vector<std::vector<bool>> voiced;       // per talker, per 0.1 s block from t = 0
  double speech_rms = 0.0;  // RMS of the ears over the blocks where some talker is voiced

  std::size_t blocks() const;
  double body_yaw_deg(double t_s) const;
  double body_yaw_rate_deg_s(double t_s) const;
  // The talker's azimuth in the body frame at t (what sig-sound should report).
  double truth_azimuth_deg(std::size_t talker, double t_s) const;
  // Within its speech span, or up to `tail_s` after it (its reverberation).
  bool speaking(std::size_t talker, double t_s, double tail_s = 0.3) const;
};

Scene render_scene(const SceneSpec& spec);

// A scene of `seconds` with no talker (silence and steady noise tests).
Scene empty_scene(double seconds, Head head = Head::kKemar);

// Voicing of the dry speech per 0.1 s block: a block is voiced when at least half of its 20 ms
// sub-frames are both loud (within 20 dB of the talker's loud speech, its 90th percentile) and
// periodic (normalised autocorrelation >= 0.5 at a lag of 80-400 Hz).
std::vector<bool> voiced_blocks(const std::vector<float>& dry, std::size_t blocks);

struct WavOptions {
  // Background noise per ear relative to the speech: speech_rms / 10^(snr_db / 20).
  double snr_db = 20.0;
  double noise_rms = -1.0;  // >= 0: this absolute RMS instead (scenes without speech)
  int channels = 2;         // 2 (ears) or 4 (ears, inner left, inner right)
  std::uint64_t noise_seed = 11;
};
void write_scene_wav(const Scene& scene, const std::filesystem::path& path,
                     const WavOptions& options);
// Float WAV from planar channels of equal length.
void write_wav(const std::filesystem::path& path, const std::vector<std::vector<float>>& channels,
               int sample_rate_hz);

// The body's yaw as MotorState JSON lines (or .siglog), one every `period_s` (paper 1: the
// motor cycle is 100 ms), with the yaw and the yaw rate of the rendering.
void write_motor_log(const Scene& scene, const std::filesystem::path& path, double period_s = 0.1);

// ---------------------------------------------------------------- running sig-sound

// Where a test program writes its WAVs, motor logs and event logs: a temporary folder removed at
// exit, or, when $SIGTRACK_SOUND_TEST_KEEP is set, the folder $SIGTRACK_SOUND_TEST_KEEP/<tag>,
// kept (with each scene's truth beside its WAV, write_truth) so that a failure can be replayed by
// hand: sig-sound --input that.wav --events-out x.jsonl ...
const std::filesystem::path& work_dir(const std::string& tag);
bool keeping_files();
// One line per 0.1 s block: its start, then per talker "voiced azimuth_deg" (0/1 and the truth).
void write_truth(const Scene& scene, const std::filesystem::path& path);

struct Event {
  double capture_s = 0.0;    // header.capture_time_ns (0 = first sample)
  double time_s = 0.0;       // centre of the span it summarises: capture + frame_duration / 2
  double azimuth_deg = 0.0;  // candidates[0]
  double belief = 0.0;
  double power_db = 0.0;
  double f0_hz = 0.0;
  bool motor_noise = false;
};
// The sound events of an event log (LogEnvelope JSON lines or .siglog); throws on damage.
std::vector<Event> read_events(const std::filesystem::path& path);

struct Localizer {
  std::string method;      // audition.localization.method: paper | gcc_phat
  std::string head_model;  // audition.localization.head_model
  std::string name() const;
  std::vector<std::string> args() const;
};

struct RunResult {
  std::optional<int> exit_code;  // empty: killed at the timeout
  std::string err;               // its log
  std::vector<Event> events;
  double wall_s = 0.0;
};
// $SIGTRACK_BIN_DIR/sig-sound --input WAV --events-out DIR/TAG.jsonl ARGS...
RunResult run_sig_sound(const std::filesystem::path& wav, const std::filesystem::path& dir,
                        const std::string& tag, const std::vector<std::string>& args,
                        std::chrono::milliseconds timeout = std::chrono::seconds(90));

struct RunSpec {
  std::filesystem::path wav;
  std::string tag;  // DIR/TAG.jsonl, DIR/TAG.err
  std::vector<std::string> args;
};
// Several runs at once (two cores: the paper's localizer and the baseline side by side).
std::vector<RunResult> run_sig_sound_all(
    const std::vector<RunSpec>& runs, const std::filesystem::path& dir,
    std::chrono::milliseconds timeout = std::chrono::seconds(90));

// ---------------------------------------------------------------- scoring

struct ScoreOptions {
  // An event "reports" a talker when it lies within this of the talker's true azimuth (the
  // issue's +-10 deg).
  double within_deg = 10.0;
  // An event farther than this from every talker is a false source: twice the accuracy window,
  // so that a talker's usual scatter is never counted as a second source.
  double false_source_deg = 20.0;
  // Only the blocks (and events) at times this accepts are scored; empty = all.
  std::function<bool(double t_s)> include;
};

struct TalkerScore {
  std::size_t voiced_blocks = 0;
  std::size_t blocks_with_event = 0;  // voiced blocks where some event was assigned to it
  std::size_t blocks_within = 0;      // ... and the scored (strongest) one is within_deg
  std::vector<double> abs_error_deg;  // of the scored event, per voiced block with one
  double mae_deg() const;
  double share_within() const;  // blocks_within / voiced_blocks (a block without event fails)
  double coverage() const;      // blocks_with_event / voiced_blocks
};

struct SceneScore {
  std::vector<TalkerScore> talkers;
  std::size_t events = 0;
  std::size_t candidate_false_alarms = 0;  // every event that was not a scored one
  std::size_t false_sources = 0;           // events far from every talker (false_source_deg)
  std::size_t both_voiced_blocks = 0;      // blocks where >= 2 talkers speak, all voiced
  std::size_t all_reported_blocks = 0;     // ... and every talker's scored event is within_deg
  double duration_s = 0.0;                 // scored time

  // Pooled over talkers.
  double mae_deg() const;
  double share_within() const;
  double coverage() const;
  double share_all_reported() const;
  double false_sources_per_10s() const;
  std::string summary() const;
};

// Each event goes to the nearest talker speaking at its time; per voiced block of a talker, the
// event of that talker with the highest power_db is its one direction (power, not belief: the
// two localizers' beliefs are not on one scale, the groups' power is).
SceneScore score(const Scene& scene, const std::vector<Event>& events,
                 const ScoreOptions& options = {});

// Scores of several scenes pooled (the per-direction scenes of one condition).
SceneScore pool(const std::vector<SceneScore>& scores);

}  // namespace sigtrack::audition::apptest
