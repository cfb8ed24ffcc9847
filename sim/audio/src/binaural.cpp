#include "sigtrack/sim/binaural.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

namespace sigtrack::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// ln(1000): amplitude falls by 60 dB over one RT60.
constexpr double kLn1000 = 6.907755278982137;

// FFTW's planner is not thread-safe; execution is.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

using Spectrum = std::vector<std::complex<float>>;

// A real FFT of one size with its plans made once and its own aligned buffers.
class RealFft {
 public:
  explicit RealFft(std::size_t n) : n_(n) {
    time_ = fftwf_alloc_real(n);
    freq_ = fftwf_alloc_complex(n / 2 + 1);
    const std::lock_guard lock(fftw_planner_mutex());
    forward_ = fftwf_plan_dft_r2c_1d(static_cast<int>(n), time_, freq_, FFTW_ESTIMATE);
    inverse_ = fftwf_plan_dft_c2r_1d(static_cast<int>(n), freq_, time_, FFTW_ESTIMATE);
  }
  ~RealFft() {
    const std::lock_guard lock(fftw_planner_mutex());
    fftwf_destroy_plan(forward_);
    fftwf_destroy_plan(inverse_);
    fftwf_free(time_);
    fftwf_free(freq_);
  }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return n_; }
  std::size_t bins() const { return n_ / 2 + 1; }
  float* time() { return time_; }

  // Spectrum of time() (which the caller filled).
  void forward(Spectrum& out) {
    fftwf_execute(forward_);
    out.resize(bins());
    const auto* f = reinterpret_cast<const std::complex<float>*>(freq_);
    std::copy(f, f + bins(), out.begin());
  }
  // time() = IFFT(a * b) scaled by 1/n.
  void inverse_product(const Spectrum& a, const Spectrum& b) {
    auto* f = reinterpret_cast<std::complex<float>*>(freq_);
    const float scale = 1.0F / static_cast<float>(n_);
    for (std::size_t k = 0; k < bins(); ++k) f[k] = a[k] * b[k] * scale;
    fftwf_execute(inverse_);
  }

 private:
  std::size_t n_;
  float* time_;
  fftwf_complex* freq_;
  fftwf_plan forward_;
  fftwf_plan inverse_;
};

struct Vec3 {
  double x, y, z;
};

Vec3 head_vector(const SourceState& s) {
  const double az = s.azimuth_deg * kDegToRad;
  const double el = s.elevation_deg * kDegToRad;
  return {s.distance_m * std::cos(el) * std::cos(az), s.distance_m * std::cos(el) * std::sin(az),
          s.distance_m * std::sin(el)};
}

Vec3 rotate_z(const Vec3& v, double yaw_deg) {
  const double c = std::cos(yaw_deg * kDegToRad);
  const double s = std::sin(yaw_deg * kDegToRad);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

// An image source of the shoebox: per axis, position 2 n L + sign * s, which took
// |2n| reflections for sign +1 and |2n - 1| for sign -1 (Allen & Berkley 1979).
struct Image {
  std::array<int, 3> n;
  std::array<int, 3> sign;
  int order;
};

std::vector<Image> enumerate_images(int max_order) {
  std::vector<Image> images;
  for (int nx = -1; nx <= 1; ++nx)
    for (int sx : {1, -1})
      for (int ny = -1; ny <= 1; ++ny)
        for (int sy : {1, -1})
          for (int nz = -1; nz <= 1; ++nz)
            for (int sz : {1, -1}) {
              auto reflections = [](int n, int s) {
                return s > 0 ? std::abs(2 * n) : std::abs(2 * n - 1);
              };
              const int order = reflections(nx, sx) + reflections(ny, sy) + reflections(nz, sz);
              if (order <= max_order) images.push_back({{nx, ny, nz}, {sx, sy, sz}, order});
            }
  // Direct path first (order 0; the renderer relies on it), then by order.
  std::stable_sort(images.begin(), images.end(),
                   [](const Image& a, const Image& b) { return a.order < b.order; });
  return images;
}

using PathState = PropagationPath;

class Geometry {
 public:
  explicit Geometry(const RenderOptions& options) : options_(options) {
    if (options.room) {
      const auto& room = *options.room;
      images_ = enumerate_images(std::clamp(room.max_reflection_order, 0, 2));
      reflection_ = std::sqrt(std::max(0.0, 1.0 - sabine_absorption(room)));
    } else {
      images_ = enumerate_images(0);
    }
  }
  std::size_t path_count() const { return images_.size(); }

  // All paths for a source relative to the head and the head's yaw in the room.
  void at(const SourceState& s, double yaw, std::vector<PathState>& out) const {
    out.resize(images_.size());
    const Vec3 v = head_vector(s);
    if (!options_.room) {
      out[0] = state_of(v, 0);
      return;
    }
    const auto& room = *options_.room;
    const Vec3 w = rotate_z(v, yaw);
    const auto& h = room.head_position_m;
    const std::array<double, 3> src{h[0] + w.x, h[1] + w.y, h[2] + w.z};
    for (std::size_t i = 0; i < images_.size(); ++i) {
      const auto& im = images_[i];
      std::array<double, 3> rel{};
      for (int a = 0; a < 3; ++a) {
        const auto ai = static_cast<std::size_t>(a);
        rel[ai] = 2.0 * im.n[ai] * room.size_m[ai] + im.sign[ai] * src[ai] - h[ai];
      }
      out[i] = state_of(rotate_z({rel[0], rel[1], rel[2]}, -yaw), im.order);
    }
  }

 private:
  PathState state_of(const Vec3& head_frame, int order) const {
    const double r = std::sqrt(head_frame.x * head_frame.x + head_frame.y * head_frame.y +
                               head_frame.z * head_frame.z);
    PathState p{};
    p.azimuth_deg = std::atan2(head_frame.y, head_frame.x) * kRadToDeg;
    p.elevation_deg = r > 0 ? std::asin(std::clamp(head_frame.z / r, -1.0, 1.0)) * kRadToDeg : 0.0;
    p.delay_s = r / options_.speed_of_sound_m_s;
    p.gain = std::pow(reflection_, order) * options_.reference_distance_m /
             std::max(r, options_.min_distance_m);
    p.reflection_order = order;
    return p;
  }

  RenderOptions options_;
  std::vector<Image> images_;
  double reflection_{1.0};
};

// The head's yaw in the room at t (0 when anechoic or no yaw function is given).
double head_yaw_at(const RenderOptions& options, double t_s) {
  return options.room && options.room->head_yaw_deg_at ? options.room->head_yaw_deg_at(t_s) : 0.0;
}

// Band-limited fractional delay: a 16-tap Kaiser-windowed sinc (cutoff 0.9 x Nyquist, flat to
// within 0.1 dB up to ~16 kHz) at 1024 fractional phases. Cheaper interpolators (linear,
// cubic Lagrange) dull the treble by an amount that depends on the fractional delay, so a
// moving source would flutter in colour.
constexpr int kInterpHalf = 8;
constexpr int kInterpPhases = 1024;

const std::vector<float>& interpolation_table() {
  static const std::vector<float> table = [] {
    constexpr double kCutoff = 0.9;
    constexpr double kBeta = 6.0;
    std::vector<float> t(static_cast<std::size_t>((kInterpPhases + 1) * 2 * kInterpHalf));
    for (int ph = 0; ph <= kInterpPhases; ++ph) {
      const double f = static_cast<double>(ph) / kInterpPhases;
      double sum = 0.0;
      std::array<double, 2 * kInterpHalf> taps{};
      for (int j = 0; j < 2 * kInterpHalf; ++j) {
        const double x = static_cast<double>(j - kInterpHalf + 1) - f;  // tap offset from p
        const double arg = std::numbers::pi * kCutoff * x;
        const double sinc = std::abs(x) < 1e-12 ? 1.0 : std::sin(arg) / arg;
        const double r = x / kInterpHalf;
        const double w = std::abs(r) < 1.0
                             ? std::cyl_bessel_i(0.0, kBeta * std::sqrt(1.0 - r * r)) /
                                   std::cyl_bessel_i(0.0, kBeta)
                             : 0.0;
        taps[static_cast<std::size_t>(j)] = sinc * w;
        sum += sinc * w;
      }
      for (int j = 0; j < 2 * kInterpHalf; ++j) {
        t[static_cast<std::size_t>(ph * 2 * kInterpHalf + j)] =
            static_cast<float>(taps[static_cast<std::size_t>(j)] / sum);
      }
    }
    return t;
  }();
  return table;
}

// x at fractional index p (zero outside the signal).
float sample_at(const std::vector<float>& x, const std::vector<float>& table, double p) {
  const double fl = std::floor(p);
  auto i = static_cast<long>(fl);
  const auto phase = static_cast<long>(std::lround((p - fl) * kInterpPhases));
  const float* h = table.data() + phase * 2 * kInterpHalf;
  const long first = i - kInterpHalf + 1;
  const auto n = static_cast<long>(x.size());
  float acc = 0.0F;
  if (first >= 0 && first + 2 * kInterpHalf <= n) {
    const float* s = x.data() + first;
    for (int j = 0; j < 2 * kInterpHalf; ++j) acc += s[j] * h[j];
    return acc;
  }
  for (int j = 0; j < 2 * kInterpHalf; ++j) {
    const long k = first + j;
    if (k >= 0 && k < n) acc += x[static_cast<std::size_t>(k)] * h[j];
  }
  return acc;
}

// Whole-signal FFT convolution of x with two filters (the late tail: fixed, long).
void add_convolution(const std::vector<float>& x, const std::vector<float>& hl,
                     const std::vector<float>& hr, StereoSignal& out) {
  const std::size_t n = next_pow2(x.size() + std::max(hl.size(), hr.size()));
  RealFft fft(n);
  Spectrum xs;
  Spectrum hs;
  std::fill(fft.time(), fft.time() + n, 0.0F);
  std::copy(x.begin(), x.end(), fft.time());
  fft.forward(xs);
  for (int ear = 0; ear < 2; ++ear) {
    const auto& h = ear == 0 ? hl : hr;
    auto& y = ear == 0 ? out.left : out.right;
    std::fill(fft.time(), fft.time() + n, 0.0F);
    std::copy(h.begin(), h.end(), fft.time());
    fft.forward(hs);
    fft.inverse_product(xs, hs);
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += fft.time()[i];
  }
}

// Room constant R = S alpha / (1 - alpha): the diffuse field's intensity is 4 W / R.
double room_constant(const ShoeboxRoom& room) {
  const auto& d = room.size_m;
  const double surface = 2.0 * (d[0] * d[1] + d[0] * d[2] + d[1] * d[2]);
  const double alpha = std::min(sabine_absorption(room), 0.99);
  return surface * alpha / (1.0 - alpha);
}

void add_late_tail(const std::vector<float>& mono, const RenderOptions& options,
                   const std::vector<PathState>& paths_at_start, int fs, StereoSignal& out) {
  const auto& room = *options.room;
  if (!room.late_tail || room.rt60_s <= 0.0) return;
  // The tail takes over where the image sources stop.
  double t_mix = 0.0;
  for (const auto& p : paths_at_start) t_mix = std::max(t_mix, p.delay_s);
  const double t_end = t_mix + 1.2 * room.rt60_s;  // down to -72 dB
  const auto start = static_cast<std::size_t>(t_mix * fs);
  const auto len = static_cast<std::size_t>(t_end * fs);
  const auto fade = static_cast<std::size_t>(0.005 * fs);  // 5 ms onset, no step
  // Diffuse energy relative to the direct sound at the reference distance (intensities
  // 4W/R vs W/(4 pi r_ref^2)), the part arriving after t_mix of an exponential decay.
  const double r_ref = options.reference_distance_m;
  const double energy = 16.0 * std::numbers::pi * r_ref * r_ref / room_constant(room) *
                        std::exp(-2.0 * kLn1000 * t_mix / room.rt60_s);
  std::mt19937_64 rng(options.seed ^ 0x7a11a11ULL);
  std::normal_distribution<float> gauss(0.0F, 1.0F);
  std::vector<float> h[2];
  for (auto& ear : h) {  // independent noise per ear: decorrelated left/right
    ear.assign(len, 0.0F);
    double sum = 0.0;
    for (std::size_t i = start; i < len; ++i) {
      const double t = static_cast<double>(i) / fs;
      double env = std::exp(-kLn1000 * t / room.rt60_s);
      if (i - start < fade)
        env *= 0.5 - 0.5 * std::cos(std::numbers::pi * static_cast<double>(i - start) / fade);
      ear[i] = static_cast<float>(env) * gauss(rng);
      sum += static_cast<double>(ear[i]) * ear[i];
    }
    const double scale = sum > 0 ? std::sqrt(energy / sum) : 0.0;
    for (auto& v : ear) v = static_cast<float>(v * scale);
  }
  add_convolution(mono, h[0], h[1], out);
}

}  // namespace

DirectionFn sampled_direction(std::vector<double> times_s, std::vector<SourceState> states) {
  if (times_s.empty() || times_s.size() != states.size()) {
    throw std::invalid_argument("sampled_direction: need as many times as states, at least one");
  }
  if (!std::is_sorted(times_s.begin(), times_s.end())) {
    throw std::invalid_argument("sampled_direction: times must ascend");
  }
  return [t = std::move(times_s), s = std::move(states)](double time_s) -> SourceState {
    if (time_s <= t.front()) return s.front();
    if (time_s >= t.back()) return s.back();
    const auto hi =
        static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time_s) - t.begin());
    const std::size_t lo = hi - 1;
    const double f = t[hi] > t[lo] ? (time_s - t[lo]) / (t[hi] - t[lo]) : 0.0;
    // Azimuth along the shorter way round.
    double daz = std::remainder(s[hi].azimuth_deg - s[lo].azimuth_deg, 360.0);
    return {s[lo].azimuth_deg + f * daz,
            s[lo].elevation_deg + f * (s[hi].elevation_deg - s[lo].elevation_deg),
            s[lo].distance_m + f * (s[hi].distance_m - s[lo].distance_m)};
  };
}

std::vector<PropagationPath> propagation_paths(const SourceState& source, double head_yaw_deg,
                                               const RenderOptions& options) {
  const Geometry geometry(options);
  std::vector<PropagationPath> out;
  geometry.at(source, head_yaw_deg, out);
  return out;
}

double sabine_absorption(const ShoeboxRoom& room) {
  const auto& d = room.size_m;
  if (d[0] <= 0 || d[1] <= 0 || d[2] <= 0)
    throw std::invalid_argument("ShoeboxRoom: size must be > 0");
  const double volume = d[0] * d[1] * d[2];
  const double surface = 2.0 * (d[0] * d[1] + d[0] * d[2] + d[1] * d[2]);
  if (room.rt60_s <= 0.0) return 1.0;  // no reverberation: walls absorb everything
  // Sabine: RT60 = 0.161 V / (S alpha).
  return std::clamp(0.161 * volume / (surface * room.rt60_s), 0.0, 1.0);
}

struct BinauralStream::Impl {
  struct Path {
    std::vector<float> history;  // the last n samples of this path's delayed, scaled input
    Spectrum left_old, right_old;
    double azimuth_deg = 0, elevation_deg = 0;  // of the HRIR in left_old / right_old
  };

  Impl(const std::vector<float>& mono_in, const HrirSet& hrirs_in, const RenderOptions& options_in,
       const SourceState& at_start_in, double yaw_at_start, std::size_t start_sample)
      : mono(mono_in),
        hrirs(hrirs_in),
        options(options_in),
        fs(hrirs_in.sample_rate_hz()),
        block(options_in.block_size),
        // Overlap-save: each block's FFT holds the block and the taps - 1 samples before it.
        fft(next_pow2(options_in.block_size + hrirs_in.length() - 1)),
        geometry(options_in),
        next(start_sample),
        table(interpolation_table()) {
    const std::size_t n = fft.size();
    geometry.at(at_start_in, yaw_at_start, at_start);
    state.resize(geometry.path_count());
    for (std::size_t i = 0; i < state.size(); ++i) {
      Path& p = state[i];
      p.history.assign(n, 0.0F);
      p.azimuth_deg = at_start[i].azimuth_deg;
      p.elevation_deg = at_start[i].elevation_deg;
      hrir_spectra(p.azimuth_deg, p.elevation_deg, p.left_old, p.right_old);
      if (start_sample == 0) continue;  // nothing before the input's first sample
      // Joining a running scene: the history as if the path had been like this all along.
      const double delay = at_start[i].delay_s * fs;
      for (std::size_t j = 0; j < n; ++j) {
        const double index = static_cast<double>(start_sample) - static_cast<double>(n - j) - delay;
        p.history[j] = static_cast<float>(at_start[i].gain * sample_at(mono, table, index));
      }
    }
    y_old.resize(block);
    y_new.resize(block);
  }

  void hrir_spectra(double az, double el, Spectrum& left, Spectrum& right) {
    const std::size_t n = fft.size();
    const HrirPair h = hrirs.hrir(az, el);
    for (int ear = 0; ear < 2; ++ear) {
      const auto& ir = ear == 0 ? h.left : h.right;
      std::fill(fft.time(), fft.time() + n, 0.0F);
      std::copy(ir.begin(), ir.begin() + static_cast<std::ptrdiff_t>(std::min(ir.size(), n)),
                fft.time());
      fft.forward(ear == 0 ? left : right);
    }
  }

  void render_block(const SourceState& source_at_end, double yaw_at_end, std::span<float> left,
                    std::span<float> right) {
    const std::size_t n = fft.size();
    const std::size_t count = std::min({block, left.size(), right.size()});
    const std::size_t n0 = next;
    geometry.at(source_at_end, yaw_at_end, at_end);
    for (std::size_t i = 0; i < state.size(); ++i) {
      Path& p = state[i];
      const PathState& a = at_start[i];
      const PathState& b = at_end[i];
      // Delay and gain change linearly across the block (a moving source: Doppler, no steps).
      std::copy(p.history.begin() + static_cast<std::ptrdiff_t>(block), p.history.end(),
                p.history.begin());
      float* fresh = p.history.data() + (n - block);
      for (std::size_t j = 0; j < block; ++j) {
        const double f = static_cast<double>(j) / static_cast<double>(block);
        const double delay = (a.delay_s + f * (b.delay_s - a.delay_s)) * fs;
        const double gain = a.gain + f * (b.gain - a.gain);
        fresh[j] =
            static_cast<float>(gain * sample_at(mono, table, static_cast<double>(n0 + j) - delay));
      }
      std::copy(p.history.begin(), p.history.end(), fft.time());
      fft.forward(x_spec);

      // Refresh the HRIR only when the path's direction has moved by more than the threshold
      // (the crossfade keeps either way smooth); reflections tolerate coarser steps.
      const double threshold =
          i == 0 ? options.hrir_update_deg : options.reflection_hrir_update_deg;
      const double turned = std::max(std::abs(std::remainder(b.azimuth_deg - p.azimuth_deg, 360.0)),
                                     std::abs(b.elevation_deg - p.elevation_deg));
      const bool moved = turned > threshold;
      for (int ear = 0; ear < 2; ++ear) {
        Spectrum& old_spec = ear == 0 ? p.left_old : p.right_old;
        std::span<float> y = ear == 0 ? left : right;
        fft.inverse_product(x_spec, old_spec);
        std::copy(fft.time() + (n - block), fft.time() + n, y_old.begin());
        if (!moved) {
          for (std::size_t j = 0; j < count; ++j) y[j] += y_old[j];
          continue;
        }
        if (ear == 0) hrir_spectra(b.azimuth_deg, b.elevation_deg, left_new, right_new);
        fft.inverse_product(x_spec, ear == 0 ? left_new : right_new);
        std::copy(fft.time() + (n - block), fft.time() + n, y_new.begin());
        // Both are exact outputs of a fixed filter; a linear crossfade from the HRIR at the
        // block's start to the one at its end makes the response continuous in time.
        for (std::size_t j = 0; j < count; ++j) {
          const float w = static_cast<float>(j + 1) / static_cast<float>(block);
          y[j] += (1.0F - w) * y_old[j] + w * y_new[j];
        }
      }
      if (moved) {
        std::swap(p.left_old, left_new);
        std::swap(p.right_old, right_new);
        p.azimuth_deg = b.azimuth_deg;
        p.elevation_deg = b.elevation_deg;
      }
    }
    std::swap(at_start, at_end);
    next += block;
  }

  const std::vector<float>& mono;
  const HrirSet& hrirs;
  RenderOptions options;
  int fs;
  std::size_t block;
  RealFft fft;
  Geometry geometry;
  std::size_t next;
  const std::vector<float>& table;
  std::vector<Path> state;
  std::vector<PathState> at_start, at_end;
  Spectrum x_spec, left_new, right_new;
  std::vector<float> y_old, y_new;
};

BinauralStream::BinauralStream(const std::vector<float>& mono, const HrirSet& hrirs,
                               const RenderOptions& options, const SourceState& at_start,
                               double head_yaw_deg_at_start, std::size_t start_sample) {
  if (options.block_size < 16) throw std::invalid_argument("BinauralStream: block_size < 16");
  impl_ =
      std::make_unique<Impl>(mono, hrirs, options, at_start, head_yaw_deg_at_start, start_sample);
}
BinauralStream::~BinauralStream() = default;
BinauralStream::BinauralStream(BinauralStream&&) noexcept = default;
BinauralStream& BinauralStream::operator=(BinauralStream&&) noexcept = default;

std::size_t BinauralStream::block_size() const { return impl_->block; }
int BinauralStream::sample_rate_hz() const { return impl_->fs; }
std::size_t BinauralStream::next_sample() const { return impl_->next; }

void BinauralStream::render_block(const SourceState& at_end, double head_yaw_deg_at_end,
                                  std::span<float> left, std::span<float> right) {
  impl_->render_block(at_end, head_yaw_deg_at_end, left, right);
}

StereoSignal render_late_tail(const std::vector<float>& mono, const SourceState& at_start,
                              double head_yaw_deg_at_start, int sample_rate_hz,
                              const RenderOptions& options) {
  StereoSignal out;
  out.sample_rate_hz = sample_rate_hz;
  out.left.assign(mono.size(), 0.0F);
  out.right.assign(mono.size(), 0.0F);
  if (!options.room || mono.empty()) return out;
  std::vector<PathState> paths;
  Geometry(options).at(at_start, head_yaw_deg_at_start, paths);
  add_late_tail(mono, options, paths, sample_rate_hz, out);
  return out;
}

StereoSignal render_source(const std::vector<float>& mono, const DirectionFn& direction_at,
                           const HrirSet& hrirs, const RenderOptions& options) {
  if (!direction_at) throw std::invalid_argument("render_source: no direction function");
  if (options.block_size < 16) throw std::invalid_argument("render_source: block_size < 16");
  const int fs = hrirs.sample_rate_hz();
  StereoSignal out;
  out.sample_rate_hz = fs;
  out.left.assign(mono.size(), 0.0F);
  out.right.assign(mono.size(), 0.0F);
  if (mono.empty()) return out;

  const SourceState at_start = direction_at(0.0);
  const double yaw_at_start = head_yaw_at(options, 0.0);
  BinauralStream stream(mono, hrirs, options, at_start, yaw_at_start);
  const std::size_t block = options.block_size;
  for (std::size_t n0 = 0; n0 < mono.size(); n0 += block) {
    const std::size_t count = std::min(block, mono.size() - n0);
    const double t_end = static_cast<double>(n0 + block) / fs;
    stream.render_block(direction_at(t_end), head_yaw_at(options, t_end),
                        std::span<float>(out.left).subspan(n0, count),
                        std::span<float>(out.right).subspan(n0, count));
  }
  if (options.room) {
    // 0 + x is exact: the same bytes as convolving into `out` directly.
    const StereoSignal tail = render_late_tail(mono, at_start, yaw_at_start, fs, options);
    for (std::size_t i = 0; i < mono.size(); ++i) {
      out.left[i] += tail.left[i];
      out.right[i] += tail.right[i];
    }
  }
  return out;
}

void add_background_noise(StereoSignal& signal, double rms, std::uint64_t seed) {
  if (rms <= 0.0) return;
  std::mt19937_64 rng(seed ^ 0xb0c9a5eULL);
  std::normal_distribution<float> gauss(0.0F, static_cast<float>(rms));
  for (auto& v : signal.left) v += gauss(rng);
  for (auto& v : signal.right) v += gauss(rng);
}

StereoSignal render_binaural(const std::vector<float>& mono, const DirectionFn& direction_at,
                             const HrirSet& hrirs, const RenderOptions& options) {
  StereoSignal out = render_source(mono, direction_at, hrirs, options);
  add_background_noise(out, options.background_noise_rms, options.seed);
  return out;
}

}  // namespace sigtrack::sim
