#include "sigtrack/speaker/speaker_pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "sigtrack/speaker/identifier.hpp"
#include "sigtrack/speaker/mfcc.hpp"
#include "sigtrack/speaker/resampler.hpp"
#include "sigtrack/speaker/vad.hpp"

namespace sigtrack::speaker {

namespace {

const SpeakerDatabase& check_database(const SpeakerDatabase& db, const SpeakerConfig& c) {
  if (!db.ubm)
    throw std::invalid_argument(
        "the speaker database has no background model: run `sig-speaker train-ubm` and "
        "`sig-speaker enroll` first");
  const auto want = feature_signature(c.features);
  if (db.feature_signature != want)
    throw std::invalid_argument(
        "the speaker database was made with other features than the "
        "config's: database '" +
        db.feature_signature + "', config '" + want +
        "' (enrol again, or use the config it was made with)");
  return db;
}

// Normalises x with statistics given as sums over n frames.
void normalise_with(FeatureMatrix& x, const Eigen::VectorXd& sum, const Eigen::VectorXd& sq,
                    double n, Normalisation how) {
  if (how == Normalisation::kNone) return;
  const Eigen::VectorXd mean = sum / n;
  x.rowwise() -= mean.cast<float>().transpose();
  if (how == Normalisation::kMeanVariance && n >= 2) {
    const Eigen::VectorXd sd =
        (sq / n - mean.array().square().matrix()).cwiseMax(1e-12).cwiseSqrt();
    x.array().rowwise() /= sd.cast<float>().transpose().array();
  }
}

struct WindowFrame {
  clock::Nanos start_ns = 0;
  clock::Nanos end_ns = 0;
  std::vector<float> x;
};

}  // namespace

struct SpeakerPipeline::Impl {
  SpeakerConfig config;
  sources::AudioFormat format;
  SpeakerIdentifier identifier;
  MfccExtractor mfcc;
  VoiceActivityDetector vad;
  Resampler resampler;
  SpeakerPipelineStats stats;

  int rate = 0;       // feature rate
  int hop = 0;        // samples
  int frame = 0;      // samples
  int vad_frame = 0;  // samples
  int k_delta = 0;    // delta window K
  int static_dims = 0;
  std::size_t window_frames = 0;
  std::size_t min_frames = 0;
  std::size_t reset_frames = 0;
  clock::Nanos cycle_ns = 0;

  // Stream state (reset at a gap).
  bool started = false;
  std::uint64_t base_input_index = 0;  // input frame index of feature sample 0
  std::uint64_t next_input_index = 0;  // expected first_frame_index of the next block
  double anchor_input = 0.0;           // input frames (from base) at anchor_ns
  clock::Nanos anchor_ns = 0;
  std::vector<float> mono;
  std::vector<float> fresh;  // resampler output of one block
  std::vector<float> raw;    // feature-rate samples from raw_start on
  std::uint64_t raw_start = 0;
  std::uint64_t raw_end() const { return raw_start + raw.size(); }
  std::vector<bool> vad_labels;  // VAD frame j at vad_labels[j - vad_start]
  std::uint64_t vad_start = 0;
  std::uint64_t vad_next = 0;
  std::deque<std::vector<float>> statics;  // static frame i at statics[i - statics_start]
  std::uint64_t statics_start = 0;
  std::uint64_t static_next = 0;
  std::uint64_t full_next = 0;  // next frame to get its deltas
  std::vector<float> pre;       // scratch: one pre-emphasised frame
  std::deque<WindowFrame> window;
  // Long-term statistics (normalisation_window_ms > 0): the last voiced frames and their sums.
  std::deque<std::vector<float>> history;
  std::size_t history_frames = 0;
  Eigen::VectorXd history_sum, history_sq;
  std::size_t silence_run = 0;
  std::size_t new_voiced = 0;
  clock::Nanos next_decision_ns = 0;

  Impl(const SpeakerConfig& c, const SpeakerDatabase& db, const sources::AudioFormat& f)
      : config(c),
        format(f),
        identifier(check_database(db, c), c.identification),
        mfcc(c.features.mfcc),
        vad(c.features.vad, c.features.mfcc.sample_rate_hz),
        resampler(f.sample_rate_hz, c.features.mfcc.sample_rate_hz) {
    if (f.channels < 1) throw std::invalid_argument("speaker pipeline: no audio channels");
    rate = c.features.mfcc.sample_rate_hz;
    hop = mfcc.hop_samples();
    frame = mfcc.frame_samples();
    vad_frame = vad.frame_samples();
    k_delta = c.features.mfcc.delta_window;
    static_dims = mfcc.static_dims();
    const double hop_ms = c.features.mfcc.hop_ms;
    window_frames = static_cast<std::size_t>(std::lround(c.identification.window_ms / hop_ms));
    min_frames = static_cast<std::size_t>(std::lround(c.identification.min_voiced_ms / hop_ms));
    reset_frames =
        static_cast<std::size_t>(std::lround(c.identification.reset_after_silence_ms / hop_ms));
    cycle_ns = static_cast<clock::Nanos>(std::llround(c.identification.cycle_ms * 1e6));
    history_frames =
        static_cast<std::size_t>(std::lround(c.features.normalisation_window_ms / hop_ms));
    history_sum = Eigen::VectorXd::Zero(mfcc.dims());
    history_sq = Eigen::VectorXd::Zero(mfcc.dims());
    if (cycle_ns <= 0) throw std::invalid_argument("speaker pipeline: cycle_ms must be > 0");
    pre.resize(static_cast<std::size_t>(frame));
  }

  // Capture time of feature-rate sample i (from the stream's start).
  clock::Nanos time_of(double feature_sample) const {
    const double input = feature_sample * format.sample_rate_hz / rate;
    return anchor_ns + static_cast<clock::Nanos>(
                           std::llround((input - anchor_input) * 1e9 / format.sample_rate_hz));
  }

  void reset_stream() {
    started = false;
    resampler = Resampler(format.sample_rate_hz, rate);
    vad.reset();
    mfcc.reset();
    raw.clear();
    raw_start = 0;
    vad_labels.clear();
    vad_start = vad_next = 0;
    statics.clear();
    statics_start = static_next = full_next = 0;
    window.clear();
    silence_run = new_voiced = 0;
    history.clear();
    history_sum.setZero();
    history_sq.setZero();
  }

  void run_vad() {
    const auto vf = static_cast<std::uint64_t>(vad_frame);
    while ((vad_next + 1) * vf <= raw_end()) {
      const auto at = static_cast<std::size_t>(vad_next * vf - raw_start);
      vad_labels.push_back(vad.process(std::span<const float>(raw).subspan(at, vf)));
      ++vad_next;
    }
  }

  void run_statics() {
    const auto h = static_cast<std::uint64_t>(hop);
    const auto fr = static_cast<std::uint64_t>(frame);
    const auto a = static_cast<float>(config.features.mfcc.preemphasis);
    while (static_next * h + fr <= raw_end()) {
      const std::uint64_t s0 = static_next * h;
      for (std::uint64_t n = 0; n < fr; ++n) {
        const std::uint64_t i = s0 + n;
        const float prev = i == 0 ? 0.0F : raw[static_cast<std::size_t>(i - 1 - raw_start)];
        pre[static_cast<std::size_t>(n)] = raw[static_cast<std::size_t>(i - raw_start)] - a * prev;
      }
      std::vector<float> c(static_cast<std::size_t>(static_dims));
      mfcc.static_cepstra(pre, c);
      statics.push_back(std::move(c));
      ++static_next;
    }
  }

  bool voiced(std::uint64_t d) const {
    const std::uint64_t j =
        (d * static_cast<std::uint64_t>(hop) + static_cast<std::uint64_t>(frame / 2)) /
        static_cast<std::uint64_t>(vad_frame);
    if (j < vad_start || j >= vad_start + vad_labels.size()) return false;
    return vad_labels[static_cast<std::size_t>(j - vad_start)];
  }

  // Frames whose deltas are complete (all of them at the end of the stream).
  void run_full(bool at_end, std::vector<v1::SpeakerEvent>& events) {
    if (static_next == 0) return;
    const auto kd = static_cast<std::uint64_t>(k_delta);
    std::vector<const float*> rows(static_cast<std::size_t>(2 * k_delta + 1));
    while (full_next < static_next && (at_end || full_next + kd < static_next)) {
      const std::uint64_t d = full_next;
      std::vector<float> x(static_cast<std::size_t>(mfcc.dims()));
      const auto& st = statics[static_cast<std::size_t>(d - statics_start)];
      std::copy(st.begin(), st.end(), x.begin());
      if (k_delta > 0) {
        for (int k = -k_delta; k <= k_delta; ++k) {
          const auto idx = std::clamp<std::int64_t>(static_cast<std::int64_t>(d) + k, 0,
                                                    static_cast<std::int64_t>(static_next) - 1);
          rows[static_cast<std::size_t>(k + k_delta)] =
              statics[static_cast<std::size_t>(static_cast<std::uint64_t>(idx) - statics_start)]
                  .data();
        }
        delta_frame(rows, static_dims,
                    std::span<float>(x).subspan(static_cast<std::size_t>(static_dims)));
      }
      const double start = static_cast<double>(d) * hop;
      const clock::Nanos centre_ns = time_of(start + frame / 2.0);
      while (centre_ns >= next_decision_ns) {
        decide(events);
        next_decision_ns += cycle_ns;
      }
      ++stats.feature_frames;
      if (voiced(d)) {
        ++stats.voiced_frames;
        silence_run = 0;
        ++new_voiced;
        if (history_frames > 0) {
          for (int j = 0; j < mfcc.dims(); ++j) {
            history_sum(j) += x[static_cast<std::size_t>(j)];
            history_sq(j) += static_cast<double>(x[static_cast<std::size_t>(j)]) *
                             x[static_cast<std::size_t>(j)];
          }
          history.push_back(x);
          if (history.size() > history_frames) {
            for (int j = 0; j < mfcc.dims(); ++j) {
              const double v = history.front()[static_cast<std::size_t>(j)];
              history_sum(j) -= v;
              history_sq(j) -= v * v;
            }
            history.pop_front();
          }
        }
        window.push_back({time_of(start), time_of(start + frame), std::move(x)});
        while (window.size() > window_frames) window.pop_front();
      } else if (++silence_run == reset_frames && reset_frames > 0) {
        // A pause: the speech before it gets its decision now, and the next speech, which may be
        // someone else's, starts a window of its own (one speaker at a time).
        decide(events);
        window.clear();
        new_voiced = 0;
      }
      ++full_next;
    }
    trim();
  }

  // Drops what no later frame needs.
  void trim() {
    const auto kd = static_cast<std::uint64_t>(k_delta);
    const std::uint64_t keep_static = full_next > kd ? full_next - kd : 0;
    while (statics_start < keep_static && !statics.empty()) {
      statics.pop_front();
      ++statics_start;
    }
    // Raw samples: the next static frame needs static_next * hop - 1 on (pre-emphasis), the VAD
    // vad_next * vad_frame on.
    std::uint64_t need = std::min(static_next * static_cast<std::uint64_t>(hop),
                                  vad_next * static_cast<std::uint64_t>(vad_frame));
    need = need > 0 ? need - 1 : 0;
    if (need > raw_start + 4096) {
      raw.erase(raw.begin(), raw.begin() + static_cast<long>(need - raw_start));
      raw_start = need;
    }
    // VAD labels: the next frame's centre on.
    const std::uint64_t j =
        (full_next * static_cast<std::uint64_t>(hop) + static_cast<std::uint64_t>(frame / 2)) /
        static_cast<std::uint64_t>(vad_frame);
    if (j > vad_start + 1024) {
      const auto drop = std::min<std::uint64_t>(j - vad_start, vad_labels.size());
      vad_labels.erase(vad_labels.begin(), vad_labels.begin() + static_cast<long>(drop));
      vad_start += drop;
    }
  }

  void decide(std::vector<v1::SpeakerEvent>& events) {
    if (new_voiced == 0 || window.size() < min_frames) return;
    FeatureMatrix x(static_cast<Eigen::Index>(window.size()), mfcc.dims());
    for (std::size_t i = 0; i < window.size(); ++i)
      for (int j = 0; j < mfcc.dims(); ++j)
        x(static_cast<Eigen::Index>(i), j) = window[i].x[static_cast<std::size_t>(j)];
    if (history_frames > 0 && !history.empty()) {
      normalise_with(x, history_sum, history_sq, static_cast<double>(history.size()),
                     config.features.normalisation);
    } else {
      normalise(x, config.features.normalisation);
    }
    const Identification id = identifier.identify(x);
    v1::SpeakerEvent e;
    const clock::Nanos end = window.back().end_ns;
    e.mutable_header()->set_capture_time_ns(end);
    e.mutable_header()->set_local_capture_time_ns(end);
    for (const auto& h : id.n_best) {
      auto* p = e.add_speakers();
      p->set_name(h.name);
      p->set_probability(h.probability);
      e.add_log_likelihood_ratios(h.llr_per_frame);
    }
    e.set_span_start_time_ns(window.front().start_ns);
    e.set_span_end_time_ns(end);
    e.set_unknown(id.unknown);
    e.set_voiced_ms(static_cast<double>(window.size()) * config.features.mfcc.hop_ms);
    events.push_back(std::move(e));
    ++stats.events;
    if (id.unknown) ++stats.unknown_events;
    new_voiced = 0;
  }

  void feed(std::vector<v1::SpeakerEvent>& events) {
    raw.insert(raw.end(), fresh.begin(), fresh.end());
    fresh.clear();
    run_vad();
    run_statics();
    run_full(false, events);
  }

  void end_stream(std::vector<v1::SpeakerEvent>& events) {
    if (!started) return;
    resampler.flush(fresh);
    feed(events);
    run_full(true, events);
    // The decision the last frames are due (their cycle may not have come yet).
    decide(events);
    reset_stream();
  }
};

SpeakerPipeline::SpeakerPipeline(const SpeakerConfig& config, const SpeakerDatabase& db,
                                 const sources::AudioFormat& input)
    : impl_(std::make_unique<Impl>(config, db, input)) {}

SpeakerPipeline::~SpeakerPipeline() = default;

void SpeakerPipeline::process(const sources::AudioBlock& block,
                              std::vector<v1::SpeakerEvent>& events) {
  auto& m = *impl_;
  if (block.format != m.format)
    throw std::invalid_argument(fmt::format(
        "speaker pipeline: a block of {} Hz, {} channels; the stream is {} Hz, {} channels",
        block.format.sample_rate_hz, block.format.channels, m.format.sample_rate_hz,
        m.format.channels));
  const std::size_t n = block.frames();
  if (n == 0) return;
  if (m.started && block.first_frame_index != m.next_input_index) {
    ++m.stats.gaps;
    m.end_stream(events);
  }
  if (!m.started) {
    m.started = true;
    m.base_input_index = block.first_frame_index;
    m.next_decision_ns = block.capture_time_ns + m.cycle_ns;
  }
  // The block's own stamp anchors the time line (live capture times carry the device's drift).
  m.anchor_input = static_cast<double>(block.first_frame_index - m.base_input_index);
  m.anchor_ns = block.capture_time_ns;
  m.next_input_index = block.first_frame_index + n;
  m.stats.input_frames += n;
  const auto ch = static_cast<std::size_t>(m.format.channels);
  m.mono.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float* f = block.samples.data() + i * ch;
    m.mono[i] = ch >= 2 ? 0.5F * (f[0] + f[1]) : f[0];
  }
  m.resampler.process(m.mono, m.fresh);
  m.feed(events);
}

void SpeakerPipeline::finish(std::vector<v1::SpeakerEvent>& events) { impl_->end_stream(events); }

const SpeakerPipelineStats& SpeakerPipeline::stats() const { return impl_->stats; }
const std::vector<std::string>& SpeakerPipeline::speakers() const {
  return impl_->identifier.names();
}

std::string SpeakerPipeline::describe() const {
  const auto& c = impl_->config;
  return fmt::format(
      "{} speakers, {} Gaussians, {}; {}; vad {}; window {} ms every {} ms, {}-best, top-{} "
      "scoring; input {} Hz {} ch",
      impl_->identifier.names().size(), impl_->identifier.components(),
      speaker::describe(c.features.mfcc), speaker::describe(c.features.normalisation),
      impl_->vad.describe(), c.identification.window_ms, c.identification.cycle_ms,
      c.identification.n_best, c.identification.top_c, impl_->format.sample_rate_hz,
      impl_->format.channels);
}

}  // namespace sigtrack::speaker
