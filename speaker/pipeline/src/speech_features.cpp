#include "sigtrack/speaker/speech_features.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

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

std::vector<FeatureMatrix> SpeechFeatureExtractor::training(std::span<const float> mono,
                                                            int sample_rate_hz,
                                                            const std::vector<double>& noise_snr_db,
                                                            std::uint64_t seed, double* voiced_s) {
  std::vector<FeatureMatrix> out;
  auto clean = voiced(mono, sample_rate_hz);
  if (voiced_s != nullptr) *voiced_s = clean.voiced_s;
  out.push_back(std::move(clean.frames));
  for (std::size_t i = 0; i < noise_snr_db.size(); ++i)
    out.push_back(
        voiced(add_noise_at_snr(mono, sample_rate_hz, noise_snr_db[i], seed * 1000003ULL + i),
               sample_rate_hz)
            .frames);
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
