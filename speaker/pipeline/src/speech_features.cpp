#include "sigtrack/speaker/speech_features.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "sigtrack/speaker/convolution.hpp"
#include "sigtrack/speaker/resampler.hpp"
#include "sigtrack/speaker/vad.hpp"

namespace sigtrack::speaker {

FeatureMatrix select_rows(const FeatureMatrix& x, const std::vector<bool>& keep) {
  Eigen::Index n = 0;
  for (Eigen::Index r = 0; r < x.rows(); ++r) n += keep[static_cast<std::size_t>(r)] ? 1 : 0;
  FeatureMatrix out(n, x.cols());
  Eigen::Index o = 0;
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    if (keep[static_cast<std::size_t>(r)]) out.row(o++) = x.row(r);
  return out;
}

double active_speech_rms(std::span<const float> x, int sample_rate_hz) {
  const auto n = static_cast<std::size_t>(std::max(1, sample_rate_hz / 100));
  std::vector<double> power;
  for (std::size_t i = 0; i + n <= x.size(); i += n) {
    double s = 0.0;
    for (std::size_t k = i; k < i + n; ++k) s += static_cast<double>(x[k]) * x[k];
    power.push_back(s / static_cast<double>(n));
  }
  if (power.empty()) return 0.0;
  const double peak = *std::max_element(power.begin(), power.end());
  if (peak <= 0.0) return 0.0;
  double sum = 0.0;
  int count = 0;
  for (const double p : power)
    if (p > peak * 1e-4) {  // within 40 dB
      sum += p;
      ++count;
    }
  return std::sqrt(sum / count);
}

std::vector<float> add_noise_at_snr(std::span<const float> x, int sample_rate_hz, double snr_db,
                                    std::uint64_t seed) {
  const double rms = active_speech_rms(x, sample_rate_hz) / std::pow(10.0, snr_db / 20.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.0F, static_cast<float>(rms));
  std::vector<float> y(x.begin(), x.end());
  for (auto& v : y) v += noise(rng);
  return y;
}

SpeechFeatureExtractor::SpeechFeatureExtractor(const SpeechFeatureConfig& config)
    : config_(config), mfcc_(config.mfcc) {}

VoicedFeatures SpeechFeatureExtractor::voiced(std::span<const float> mono, int sample_rate_hz) {
  const int rate = config_.mfcc.sample_rate_hz;
  std::vector<float> resampled;
  std::span<const float> x = mono;
  if (sample_rate_hz != rate) {
    resampled = resample(mono, sample_rate_hz, rate);
    x = resampled;
  }
  VoiceActivityDetector vad(config_.vad, rate);
  const std::vector<bool> vad_labels = vad.label(x);
  const FeatureMatrix all = mfcc_.compute(x);
  std::vector<bool> keep(static_cast<std::size_t>(all.rows()), false);
  const auto hop = static_cast<std::size_t>(mfcc_.hop_samples());
  const auto half = static_cast<std::size_t>(mfcc_.frame_samples() / 2);
  const auto vad_frame = static_cast<std::size_t>(vad.frame_samples());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const std::size_t v = (k * hop + half) / vad_frame;
    keep[k] = v < vad_labels.size() && vad_labels[v];
  }
  VoicedFeatures out;
  out.frames = select_rows(all, keep);
  out.total_frames = keep.size();
  out.voiced_s = static_cast<double>(out.frames.rows()) * hop_s();
  return out;
}

}  // namespace sigtrack::speaker

namespace sigtrack::speaker {

std::vector<float> synthetic_room_response(int sample_rate_hz, double rt60_s,
                                           double direct_to_reverberant_db, std::uint64_t seed) {
  if (rt60_s <= 0.0) return {1.0F};
  const auto n = static_cast<std::size_t>(std::max(2.0, std::ceil(rt60_s * sample_rate_hz)));
  std::vector<float> h(n);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  // Amplitude e^(-t/tau) with 20 log10 e^(-rt60/tau) = -60 dB.
  const double per_sample = -3.0 * std::log(10.0) / (rt60_s * sample_rate_hz);
  double tail = 0.0;
  std::vector<double> t(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    t[i] = g(rng) * std::exp(per_sample * static_cast<double>(i));
    tail += t[i] * t[i];
  }
  const double scale = std::sqrt(std::pow(10.0, -direct_to_reverberant_db / 10.0) / tail);
  h[0] = 1.0F;
  for (std::size_t i = 1; i < n; ++i) h[i] = static_cast<float>(scale * t[i]);
  return h;
}

TrainingMaterial::TrainingMaterial(const SpeechFeatureConfig& features,
                                   const AugmentationConfig& augmentation, std::uint64_t seed)
    : extractor_(features), augmentation_(augmentation) {
  copies_.resize(static_cast<std::size_t>(std::max(0, augmentation.copies)));
  for (std::size_t k = 0; k < copies_.size(); ++k) {
    copies_[k].seed = seed * 1000003ULL + k;
    copies_[k].room_seed = 0x5eed0000ULL + k;
  }
}

void TrainingMaterial::draw(Copy& c, int sample_rate_hz) {
  // The rooms depend on the copy and the condition's place only, not on the talker: every talker
  // meets the same rooms in the same order, so no room becomes part of a talker's model.
  std::mt19937_64 rng(c.room_seed * 7919ULL + static_cast<std::uint64_t>(c.conditions++));
  const auto& a = augmentation_;
  c.rt60_s = std::uniform_real_distribution<double>(a.rt60_min_s, a.rt60_max_s)(rng);
  c.drr_db = std::uniform_real_distribution<double>(a.direct_to_reverberant_min_db,
                                                    a.direct_to_reverberant_max_db)(rng);
  c.snr_db = std::uniform_real_distribution<double>(a.snr_min_db, a.snr_max_db)(rng);
  c.rate = sample_rate_hz;
  c.rir = synthetic_room_response(sample_rate_hz, c.rt60_s, c.drr_db, rng());
  c.audio_s = 0.0;
}

void TrainingMaterial::close(Copy& c) {
  if (c.current.empty()) return;
  normalise_recordings(c.current, extractor_.config());
  for (auto& r : c.current) c.done.push_back(std::move(r));
  c.current.clear();
}

void TrainingMaterial::add(std::span<const float> mono, int sample_rate_hz) {
  auto clean = extractor_.voiced(mono, sample_rate_hz);
  voiced_s_ += clean.voiced_s;
  clean_.push_back(std::move(clean.frames));
  ++recordings_;
  // Recording n (from 1) is augmented when floor(n * share) steps up: `share` of them, evenly.
  const double n = static_cast<double>(recordings_);
  if (std::floor(n * augmentation_.share) == std::floor((n - 1.0) * augmentation_.share)) return;
  for (auto& c : copies_) {
    if (c.rir.empty() || c.rate != sample_rate_hz || c.audio_s >= augmentation_.condition_s) {
      close(c);
      draw(c, sample_rate_hz);
    }
    const auto wet = convolve(mono, c.rir);
    const auto noisy =
        add_noise_at_snr(wet, sample_rate_hz, c.snr_db, c.seed * 1000003ULL + recordings_);
    c.current.push_back(extractor_.voiced(noisy, sample_rate_hz).frames);
    c.audio_s += static_cast<double>(mono.size()) / sample_rate_hz;
  }
}

std::vector<FeatureMatrix> TrainingMaterial::take() {
  std::vector<FeatureMatrix> out = std::move(clean_);
  clean_.clear();
  normalise_recordings(out, extractor_.config());
  for (auto& c : copies_) {
    close(c);
    for (auto& r : c.done) out.push_back(std::move(r));
    c.done.clear();
    c.rir.clear();
  }
  return out;
}

}  // namespace sigtrack::speaker

namespace sigtrack::speaker {

void normalise_recordings(std::vector<FeatureMatrix>& recordings,
                          const SpeechFeatureConfig& config) {
  if (config.normalisation == Normalisation::kNone) return;
  if (config.normalisation_window_ms <= 0.0) {
    for (auto& r : recordings) normalise(r, config.normalisation);
    return;
  }
  Eigen::Index n = 0, d = 0;
  for (const auto& r : recordings) {
    n += r.rows();
    if (r.rows() > 0) d = r.cols();
  }
  if (n == 0) return;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(d), sq = Eigen::VectorXd::Zero(d);
  for (const auto& r : recordings) {
    if (r.rows() == 0) continue;
    const Eigen::MatrixXd m = r.cast<double>();
    sum += m.colwise().sum().transpose();
    sq += m.array().square().matrix().colwise().sum().transpose();
  }
  const Eigen::VectorXd mean = sum / static_cast<double>(n);
  Eigen::VectorXd sd =
      (sq / static_cast<double>(n) - mean.array().square().matrix()).cwiseMax(1e-12).cwiseSqrt();
  for (auto& r : recordings) {
    if (r.rows() == 0) continue;
    r.rowwise() -= mean.cast<float>().transpose();
    if (config.normalisation == Normalisation::kMeanVariance)
      r.array().rowwise() /= sd.cast<float>().transpose().array();
  }
}

}  // namespace sigtrack::speaker
