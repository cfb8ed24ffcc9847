#include "sigtrack/sim/hrir.hpp"

#include <mysofa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sigtrack::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Unit vector of a head-frame direction: x ahead, y left, z up (REP 103 and SOFA agree).
std::array<double, 3> unit_vector(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * kDegToRad;
  const double el = elevation_deg * kDegToRad;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

// Shifts `ir` later by `delay_samples` (rounded): SOFA files may store the onset separately.
void apply_integer_delay(std::vector<float>& ir, double delay_samples) {
  const auto shift = static_cast<std::ptrdiff_t>(std::lround(delay_samples));
  if (shift <= 0) return;
  const auto n = static_cast<std::ptrdiff_t>(ir.size());
  for (std::ptrdiff_t i = n - 1; i >= 0; --i) {
    ir[static_cast<std::size_t>(i)] =
        i - shift >= 0 ? ir[static_cast<std::size_t>(i - shift)] : 0.0F;
  }
}

}  // namespace

SofaHrirSet::SofaHrirSet(const std::string& path, int sample_rate_hz)
    : path_(path), sample_rate_hz_(sample_rate_hz) {
  int filter_length = 0;
  int err = 0;
  easy_ = mysofa_open(path.c_str(), static_cast<float>(sample_rate_hz), &filter_length, &err);
  if (easy_ == nullptr || err != MYSOFA_OK) {
    if (easy_ != nullptr) mysofa_close(easy_);
    throw std::runtime_error("cannot read the SOFA HRTF file '" + path + "' (libmysofa error " +
                             std::to_string(err) +
                             "); the MIT KEMAR file ships with the Debian package libmysofa-dev "
                             "(via libmysofa1): run scripts/setup.sh");
  }
  filter_length_ = static_cast<std::size_t>(filter_length);
  // Queries are cartesian; ask at the distance the directions were measured at so that the
  // nearest-neighbour search compares directions, not radii.
  const float* p = easy_->hrtf->SourcePosition.values;
  measurement_radius_m_ = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  if (!(measurement_radius_m_ > 0.0F)) measurement_radius_m_ = 1.0F;
}

SofaHrirSet::~SofaHrirSet() {
  if (easy_ != nullptr) mysofa_close(easy_);
}

HrirPair SofaHrirSet::hrir(double azimuth_deg, double elevation_deg) const {
  const auto u = unit_vector(azimuth_deg, elevation_deg);
  HrirPair pair{std::vector<float>(filter_length_), std::vector<float>(filter_length_)};
  float delay_left_s = 0.0F;
  float delay_right_s = 0.0F;
  {
    const std::lock_guard lock(mutex_);
    mysofa_getfilter_float(easy_, static_cast<float>(u[0]) * measurement_radius_m_,
                           static_cast<float>(u[1]) * measurement_radius_m_,
                           static_cast<float>(u[2]) * measurement_radius_m_, pair.left.data(),
                           pair.right.data(), &delay_left_s, &delay_right_s);
  }
  // libmysofa returns the separately stored onsets in seconds (zero for KEMAR, whose IRs hold it).
  apply_integer_delay(pair.left, delay_left_s * sample_rate_hz_);
  apply_integer_delay(pair.right, delay_right_s * sample_rate_hz_);
  return pair;
}

SphereHrirSet::SphereHrirSet(const Params& params) : params_(params) {
  if (params_.head_radius_m <= 0.0 || params_.speed_of_sound_m_s <= 0.0 ||
      params_.sample_rate_hz <= 0 || params_.length < 64) {
    throw std::invalid_argument(
        "SphereHrirSet: radius, speed of sound and rate must be > 0 and length >= 64");
  }
}

double SphereHrirSet::woodworth_itd_s(double azimuth_deg, double elevation_deg) const {
  const auto u = unit_vector(azimuth_deg, elevation_deg);
  // Lateral angle: the angle between the source and the median plane.
  const double phi = std::asin(std::clamp(u[1], -1.0, 1.0));
  return params_.head_radius_m / params_.speed_of_sound_m_s * (phi + std::sin(phi));
}

HrirPair SphereHrirSet::hrir(double azimuth_deg, double elevation_deg) const {
  const auto u = unit_vector(azimuth_deg, elevation_deg);
  const double a_over_c = params_.head_radius_m / params_.speed_of_sound_m_s;
  const double fs = params_.sample_rate_hz;
  constexpr int kSincHalfWidth = 16;  // taps each side of the fractional-delay kernel
  const double theta_min = params_.theta_min_deg * kDegToRad;
  const double beta = 2.0 / a_over_c;  // Brown & Duda: beta = 2 omega0 = 2c/a
  const double k = 2.0 * fs;           // bilinear transform

  auto one_ear = [&](double ear_y) {
    // Angle between the source direction and the ear's axis (ears at +-y).
    const double theta = std::acos(std::clamp(u[1] * ear_y, -1.0, 1.0));
    // Woodworth: the direct ray for a lit ear, the ray wrapping round the sphere for a shadowed
    // one;
    // + a/c so the earliest ear has delay 0, + the kernel half-width so the filter is causal.
    const double tau = theta < std::numbers::pi / 2 ? -a_over_c * std::cos(theta)
                                                    : a_over_c * (theta - std::numbers::pi / 2);
    const double delay = (tau + a_over_c) * fs + kSincHalfWidth;
    std::vector<double> x(params_.length, 0.0);
    const auto first = static_cast<long>(std::floor(delay)) - kSincHalfWidth + 1;
    for (long n = std::max(0L, first); n <= first + 2 * kSincHalfWidth - 1; ++n) {
      if (n >= static_cast<long>(x.size())) break;
      const double t = static_cast<double>(n) - delay;
      const double sinc =
          std::abs(t) < 1e-12 ? 1.0 : std::sin(std::numbers::pi * t) / (std::numbers::pi * t);
      const double hann = 0.5 + 0.5 * std::cos(std::numbers::pi * t / kSincHalfWidth);
      x[static_cast<std::size_t>(n)] = std::abs(t) < kSincHalfWidth ? sinc * hann : 0.0;
    }
    // Head shadow: alpha = 2 (+6 dB) facing the ear, alpha_min at theta_min.
    const double alpha =
        (1.0 + params_.alpha_min / 2.0) +
        (1.0 - params_.alpha_min / 2.0) * std::cos(theta / theta_min * std::numbers::pi);
    const double b0 = (alpha * k + beta) / (k + beta);
    const double b1 = (beta - alpha * k) / (k + beta);
    const double a1 = (beta - k) / (k + beta);
    std::vector<float> y(params_.length);
    double x1 = 0.0;
    double y1 = 0.0;
    for (std::size_t n = 0; n < x.size(); ++n) {
      const double yn = b0 * x[n] + b1 * x1 - a1 * y1;
      x1 = x[n];
      y1 = yn;
      y[n] = static_cast<float>(yn);
    }
    return y;
  };
  return HrirPair{one_ear(1.0), one_ear(-1.0)};
}

}  // namespace sigtrack::sim
