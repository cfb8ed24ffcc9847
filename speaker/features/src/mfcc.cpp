#include "sigtrack/speaker/mfcc.hpp"

#include <fftw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fftw_planner.hpp"

namespace sigtrack::speaker {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace {

int next_pow2(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

}  // namespace

double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }

struct MfccExtractor::Impl {
  MfccConfig config;
  int frame = 0;
  int hop = 0;
  int nfft = 0;
  std::vector<float> window;
  // Sparse triangular filters: first bin and weights of each.
  std::vector<int> filter_first_bin;
  std::vector<std::vector<float>> filter_weights;
  float* fft_in = nullptr;
  fftwf_complex* fft_out = nullptr;
  fftwf_plan fft = nullptr;
  float* dct_in = nullptr;
  float* dct_out = nullptr;
  fftwf_plan dct = nullptr;
  std::vector<float> power;
  // Noise estimate: smoothed band energies and, per band, a monotonic queue of (frame, value)
  // holding the minimum of the last noise_frames.
  int noise_frames = 0;
  std::uint64_t frame_index = 0;
  std::vector<float> smoothed;
  std::vector<std::deque<std::pair<std::uint64_t, float>>> minima;
  std::vector<float> mel;

  ~Impl() {
    const std::lock_guard lock(fftw_planner_mutex());
    if (fft != nullptr) fftwf_destroy_plan(fft);
    if (dct != nullptr) fftwf_destroy_plan(dct);
    fftwf_free(fft_in);
    fftwf_free(fft_out);
    fftwf_free(dct_in);
    fftwf_free(dct_out);
  }
};

MfccExtractor::MfccExtractor(const MfccConfig& c) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.config = c;
  const double nyquist = c.sample_rate_hz / 2.0;
  if (c.sample_rate_hz <= 0 || c.frame_ms <= 0.0 || c.hop_ms <= 0.0)
    throw std::invalid_argument("MFCC: rate, frame and hop must be positive");
  if (!(c.min_hz >= 0.0 && c.min_hz < c.max_hz && c.max_hz <= nyquist))
    throw std::invalid_argument("MFCC: need 0 <= min_hz < max_hz <= " + std::to_string(nyquist) +
                                " Hz (Nyquist), got " + std::to_string(c.min_hz) + "-" +
                                std::to_string(c.max_hz) + " Hz");
  if (c.mel_filters < 2 || c.cepstra < 1 || c.cepstra >= c.mel_filters)
    throw std::invalid_argument("MFCC: need 1 <= cepstra < mel_filters, got " +
                                std::to_string(c.cepstra) + " cepstra from " +
                                std::to_string(c.mel_filters) + " filters");
  if (c.delta_window < 0) throw std::invalid_argument("MFCC: delta_window must be >= 0");
  m.frame = static_cast<int>(std::lround(c.frame_ms * c.sample_rate_hz / 1000.0));
  m.hop = static_cast<int>(std::lround(c.hop_ms * c.sample_rate_hz / 1000.0));
  if (m.frame < 2 || m.hop < 1) throw std::invalid_argument("MFCC: frame or hop too short");
  m.nfft = next_pow2(m.frame);
  m.window.resize(static_cast<std::size_t>(m.frame));
  for (int n = 0; n < m.frame; ++n)
    m.window[static_cast<std::size_t>(n)] = static_cast<float>(
        0.54 - 0.46 * std::cos(2.0 * std::numbers::pi * n / (m.frame - 1)));  // Hamming

  // Filter m spans mel points m .. m+2 of mel_filters + 2 points equally spaced in mel.
  const int bins = m.nfft / 2 + 1;
  const double mel_lo = hz_to_mel(c.min_hz);
  const double mel_hi = hz_to_mel(c.max_hz);
  std::vector<double> edge_hz(static_cast<std::size_t>(c.mel_filters + 2));
  for (int i = 0; i < c.mel_filters + 2; ++i)
    edge_hz[static_cast<std::size_t>(i)] =
        mel_to_hz(mel_lo + (mel_hi - mel_lo) * i / (c.mel_filters + 1));
  const double bin_hz = static_cast<double>(c.sample_rate_hz) / m.nfft;
  for (int f = 0; f < c.mel_filters; ++f) {
    const double lo = edge_hz[static_cast<std::size_t>(f)];
    const double centre = edge_hz[static_cast<std::size_t>(f + 1)];
    const double hi = edge_hz[static_cast<std::size_t>(f + 2)];
    int first = -1;
    std::vector<float> w;
    for (int k = 0; k < bins; ++k) {
      const double hz = k * bin_hz;
      double weight = 0.0;
      if (hz > lo && hz <= centre)
        weight = (hz - lo) / (centre - lo);
      else if (hz > centre && hz < hi)
        weight = (hi - hz) / (hi - centre);
      if (weight <= 0.0) {
        if (first >= 0) break;
        continue;
      }
      if (first < 0) first = k;
      w.push_back(static_cast<float>(weight));
    }
    if (first < 0)
      throw std::invalid_argument("MFCC: mel filter " + std::to_string(f) + " (" +
                                  std::to_string(lo) + "-" + std::to_string(hi) +
                                  " Hz) covers no FFT bin: fewer filters or a longer frame");
    m.filter_first_bin.push_back(first);
    m.filter_weights.push_back(std::move(w));
  }
  m.power.resize(static_cast<std::size_t>(bins));
  m.noise_frames = static_cast<int>(std::lround(c.noise_window_ms / c.hop_ms));
  m.smoothed.assign(static_cast<std::size_t>(c.mel_filters), 0.0F);
  m.minima.resize(static_cast<std::size_t>(c.mel_filters));
  m.mel.resize(static_cast<std::size_t>(c.mel_filters));

  const std::lock_guard lock(fftw_planner_mutex());
  m.fft_in = fftwf_alloc_real(static_cast<std::size_t>(m.nfft));
  m.fft_out = fftwf_alloc_complex(static_cast<std::size_t>(bins));
  m.fft = fftwf_plan_dft_r2c_1d(m.nfft, m.fft_in, m.fft_out, FFTW_ESTIMATE);
  m.dct_in = fftwf_alloc_real(static_cast<std::size_t>(c.mel_filters));
  m.dct_out = fftwf_alloc_real(static_cast<std::size_t>(c.mel_filters));
  m.dct = fftwf_plan_r2r_1d(c.mel_filters, m.dct_in, m.dct_out, FFTW_REDFT10, FFTW_ESTIMATE);
  if (m.fft == nullptr || m.dct == nullptr) throw std::runtime_error("MFCC: FFTW planning failed");
}

MfccExtractor::~MfccExtractor() = default;
MfccExtractor::MfccExtractor(MfccExtractor&&) noexcept = default;
MfccExtractor& MfccExtractor::operator=(MfccExtractor&&) noexcept = default;

const MfccConfig& MfccExtractor::config() const { return impl_->config; }
int MfccExtractor::frame_samples() const { return impl_->frame; }
int MfccExtractor::hop_samples() const { return impl_->hop; }
int MfccExtractor::fft_size() const { return impl_->nfft; }
int MfccExtractor::static_dims() const { return impl_->config.cepstra; }
int MfccExtractor::dims() const {
  return impl_->config.cepstra * (impl_->config.delta_window > 0 ? 2 : 1);
}

std::size_t MfccExtractor::frame_count(std::size_t samples) const {
  const auto frame = static_cast<std::size_t>(impl_->frame);
  if (samples < frame) return 0;
  return 1 + (samples - frame) / static_cast<std::size_t>(impl_->hop);
}

void MfccExtractor::static_cepstra(std::span<const float> x, std::span<float> out) {
  auto& m = *impl_;
  if (static_cast<int>(x.size()) != m.frame || static_cast<int>(out.size()) != m.config.cepstra)
    throw std::invalid_argument("MFCC: frame of " + std::to_string(x.size()) + " samples (want " +
                                std::to_string(m.frame) + ")");
  for (int n = 0; n < m.frame; ++n)
    m.fft_in[n] = x[static_cast<std::size_t>(n)] * m.window[static_cast<std::size_t>(n)];
  std::fill(m.fft_in + m.frame, m.fft_in + m.nfft, 0.0F);
  fftwf_execute(m.fft);
  const int bins = m.nfft / 2 + 1;
  for (int k = 0; k < bins; ++k)
    m.power[static_cast<std::size_t>(k)] =
        m.fft_out[k][0] * m.fft_out[k][0] + m.fft_out[k][1] * m.fft_out[k][1];
  const auto floor = static_cast<float>(m.config.log_floor);
  for (int f = 0; f < m.config.mel_filters; ++f) {
    const auto& w = m.filter_weights[static_cast<std::size_t>(f)];
    const float* p = m.power.data() + m.filter_first_bin[static_cast<std::size_t>(f)];
    float e = 0.0F;
    for (std::size_t i = 0; i < w.size(); ++i) e += w[i] * p[i];
    m.mel[static_cast<std::size_t>(f)] = e;
  }
  if (m.noise_frames > 0) {
    const auto lambda = static_cast<float>(m.config.noise_smoothing);
    const auto t = m.frame_index;
    for (std::size_t f = 0; f < m.mel.size(); ++f) {
      const float e = m.mel[f];
      m.smoothed[f] = t == 0 ? e : lambda * m.smoothed[f] + (1.0F - lambda) * e;
      auto& q = m.minima[f];
      while (!q.empty() && q.back().second >= m.smoothed[f]) q.pop_back();
      q.emplace_back(t, m.smoothed[f]);
      while (q.front().first + static_cast<std::uint64_t>(m.noise_frames) <= t) q.pop_front();
      const float noise = static_cast<float>(m.config.noise_bias) * q.front().second;
      m.mel[f] = std::max(e - static_cast<float>(m.config.over_subtraction) * noise,
                          static_cast<float>(m.config.spectral_floor) * e);
    }
  }
  ++m.frame_index;
  for (int f = 0; f < m.config.mel_filters; ++f)
    m.dct_in[f] = std::log(std::max(m.mel[static_cast<std::size_t>(f)], floor));
  if (m.config.dynamic_range_db > 0.0) {
    float top = m.dct_in[0];
    for (int f = 1; f < m.config.mel_filters; ++f) top = std::max(top, m.dct_in[f]);
    const float low = top - static_cast<float>(m.config.dynamic_range_db * std::log(10.0) / 10.0);
    for (int f = 0; f < m.config.mel_filters; ++f) m.dct_in[f] = std::max(m.dct_in[f], low);
  }
  fftwf_execute(m.dct);
  // REDFT10 gives 2 sum x_j cos(pi k (j + 1/2) / n); the orthonormal DCT-II (k >= 1) is that
  // times sqrt(2/n) / 2.
  const float scale = 1.0F / std::sqrt(2.0F * static_cast<float>(m.config.mel_filters));
  for (int k = 1; k <= m.config.cepstra; ++k)
    out[static_cast<std::size_t>(k - 1)] = m.dct_out[k] * scale;
}

void MfccExtractor::reset() {
  impl_->frame_index = 0;
  for (auto& q : impl_->minima) q.clear();
}

FeatureMatrix MfccExtractor::compute_static(std::span<const float> signal) {
  auto& m = *impl_;
  reset();
  const std::size_t frames = frame_count(signal.size());
  FeatureMatrix out(static_cast<Eigen::Index>(frames), m.config.cepstra);
  std::vector<float> buf(static_cast<std::size_t>(m.frame));
  const auto a = static_cast<float>(m.config.preemphasis);
  for (std::size_t t = 0; t < frames; ++t) {
    const std::size_t start = t * static_cast<std::size_t>(m.hop);
    for (int n = 0; n < m.frame; ++n) {
      const std::size_t i = start + static_cast<std::size_t>(n);
      const float prev = i > 0 ? signal[i - 1] : 0.0F;
      buf[static_cast<std::size_t>(n)] = signal[i] - a * prev;
    }
    static_cepstra(buf, std::span<float>(out.row(static_cast<Eigen::Index>(t)).data(),
                                         static_cast<std::size_t>(m.config.cepstra)));
  }
  return out;
}

FeatureMatrix MfccExtractor::compute(std::span<const float> signal) {
  return append_deltas(compute_static(signal), impl_->config.delta_window);
}

std::vector<std::vector<float>> MfccExtractor::filterbank() const {
  const auto bins = static_cast<std::size_t>(impl_->nfft / 2 + 1);
  std::vector<std::vector<float>> fb;
  for (std::size_t f = 0; f < impl_->filter_weights.size(); ++f) {
    std::vector<float> row(bins, 0.0F);
    const auto first = static_cast<std::size_t>(impl_->filter_first_bin[f]);
    for (std::size_t i = 0; i < impl_->filter_weights[f].size(); ++i)
      row[first + i] = impl_->filter_weights[f][i];
    fb.push_back(std::move(row));
  }
  return fb;
}

void delta_frame(std::span<const float* const> rows, int dims, std::span<float> out) {
  const int k_max = static_cast<int>(rows.size() / 2);
  double denominator = 0.0;
  for (int k = 1; k <= k_max; ++k) denominator += 2.0 * k * k;
  for (int d = 0; d < dims; ++d) {
    double num = 0.0;
    for (int k = 1; k <= k_max; ++k)
      num += k * (static_cast<double>(rows[static_cast<std::size_t>(k_max + k)][d]) -
                  rows[static_cast<std::size_t>(k_max - k)][d]);
    out[static_cast<std::size_t>(d)] = static_cast<float>(num / denominator);
  }
}

FeatureMatrix append_deltas(const FeatureMatrix& statics, int window) {
  const Eigen::Index frames = statics.rows();
  const Eigen::Index dims = statics.cols();
  if (window <= 0) return statics;
  FeatureMatrix out(frames, 2 * dims);
  out.leftCols(dims) = statics;
  std::vector<const float*> rows(static_cast<std::size_t>(2 * window + 1));
  for (Eigen::Index t = 0; t < frames; ++t) {
    for (int k = -window; k <= window; ++k) {
      const Eigen::Index r = std::clamp<Eigen::Index>(t + k, 0, frames - 1);  // edges replicated
      rows[static_cast<std::size_t>(k + window)] = statics.row(r).data();
    }
    std::vector<float> d(static_cast<std::size_t>(dims));
    delta_frame(rows, static_cast<int>(dims), d);
    for (Eigen::Index j = 0; j < dims; ++j) out(t, dims + j) = d[static_cast<std::size_t>(j)];
  }
  return out;
}

void normalise(FeatureMatrix& x, Normalisation how) {
  if (how == Normalisation::kNone || x.rows() == 0) return;
  const Eigen::RowVectorXf mean = x.colwise().mean();
  x.rowwise() -= mean;
  if (how == Normalisation::kMeanVariance && x.rows() >= 2) {
    const Eigen::RowVectorXf sd =
        (x.array().square().colwise().sum() / static_cast<float>(x.rows())).sqrt().max(1e-6F);
    x.array().rowwise() /= sd.array();
  }
}

std::string describe(const MfccConfig& c) {
  return fmt::format(
      "mfcc {} Hz, {}/{} ms, pre {}, {} mel {}-{} Hz, c1-c{}, deltas +-{}{}{}", c.sample_rate_hz,
      c.frame_ms, c.hop_ms, c.preemphasis, c.mel_filters, c.min_hz, c.max_hz, c.cepstra,
      c.delta_window,
      c.dynamic_range_db > 0.0 ? fmt::format(", range {} dB", c.dynamic_range_db) : std::string(),
      c.noise_window_ms > 0.0
          ? fmt::format(", noise subtraction {} ms min x{} -{}x floor {}", c.noise_window_ms,
                        c.noise_bias, c.over_subtraction, c.spectral_floor)
          : std::string());
}

std::string describe(Normalisation how) {
  switch (how) {
    case Normalisation::kNone:
      return "no normalisation";
    case Normalisation::kMean:
      return "cepstral mean normalisation";
    case Normalisation::kMeanVariance:
      break;
  }
  return "cepstral mean and variance normalisation";
}

}  // namespace sigtrack::speaker
