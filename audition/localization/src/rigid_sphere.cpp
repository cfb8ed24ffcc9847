#include "sigtrack/audition/rigid_sphere.hpp"

#include <boost/math/policies/policy.hpp>
#include <boost/math/special_functions/bessel.hpp>
#include <boost/math/special_functions/bessel_prime.hpp>
#include <boost/math/special_functions/legendre.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "interaural_util.hpp"

namespace sigtrack::audition {
namespace {

// For large orders at small mu, y_m and y_m' overflow: a term whose denominator is infinite is
// zero, so ask Boost.Math for inf instead of an exception. In double, not promoted to long double
// (Boost's default): the series stops at 1e-13 of its largest term, well above double's rounding,
// and long double made the table of a head the largest part of sig-sound's start.
using SeriesPolicy = boost::math::policies::policy<
    boost::math::policies::overflow_error<boost::math::policies::ignore_error>,
    boost::math::policies::promote_double<false>>;

// The series is summed until this many successive coefficients are below kRelativeTolerance of
// the largest one (|P_m| <= 1, so the rest adds less than that), with a hard limit on terms.
// These are properties of the numerical method, not of the head, hence not configuration.
constexpr double kRelativeTolerance = 1e-13;
constexpr int kQuietTermsToStop = 3;
constexpr int kMaxTerms = 5000;

std::complex<double> sph_hankel1(unsigned m, double x) {
  return {boost::math::sph_bessel(m, x, SeriesPolicy()),
          boost::math::sph_neumann(m, x, SeriesPolicy())};
}

std::complex<double> sph_hankel1_prime(unsigned m, double x) {
  return {boost::math::sph_bessel_prime(m, x, SeriesPolicy()),
          boost::math::sph_neumann_prime(m, x, SeriesPolicy())};
}

}  // namespace

SphereScattering::SphereScattering(double mu, double rho) {
  if (!(mu > 0.0) || !std::isfinite(mu)) {
    throw std::invalid_argument("SphereScattering: mu = k a must be > 0, got " +
                                std::to_string(mu));
  }
  if (rho != 0.0 && !(rho > 1.0)) {
    throw std::invalid_argument(
        "SphereScattering: the source must lie outside the sphere (rho = r / a > 1), got " +
        std::to_string(rho));
  }
  using namespace std::complex_literals;
  // Duda & Martens (1998), Eq. (1) (point source) and its plane-wave limit.
  const std::complex<double> point_factor =
      rho > 0.0 ? -(rho / mu) * std::exp(-1i * mu * rho) : std::complex<double>{};
  std::complex<double> minus_i_power = 1i;  // (-i)^(m-1) at m = 0
  double largest = 0.0;
  int quiet = 0;
  for (unsigned m = 0; m < static_cast<unsigned>(kMaxTerms); ++m) {
    const std::complex<double> dh = sph_hankel1_prime(m, mu);
    const double order = 2.0 * m + 1.0;
    std::complex<double> c;
    if (!std::isfinite(std::abs(dh))) {
      c = 0.0;  // 1 / h_m'(mu) underflows: this and all later terms vanish
    } else if (rho > 0.0) {
      c = point_factor * order * sph_hankel1(m, mu * rho) / dh;
    } else {
      c = minus_i_power * order / (mu * mu * dh);
    }
    if (!std::isfinite(c.real()) || !std::isfinite(c.imag())) {
      throw std::runtime_error("SphereScattering: the series overflowed at term " +
                               std::to_string(m) + " (mu " + std::to_string(mu) + ", rho " +
                               std::to_string(rho) + ")");
    }
    coefficients_.push_back(c);
    minus_i_power *= -1i;
    const double size = std::abs(c);
    largest = std::max(largest, size);
    // 1 / h_m'(mu) falls off faster than any power once m exceeds mu (and h_m(mu rho) grows
    // only like rho^-m slower), so the terms can only be negligible from there on.
    quiet = (static_cast<double>(m) > mu && size < kRelativeTolerance * largest) ? quiet + 1 : 0;
    if (quiet >= kQuietTermsToStop) return;
  }
  throw std::runtime_error("SphereScattering: the series did not converge in " +
                           std::to_string(kMaxTerms) + " terms (mu " + std::to_string(mu) +
                           ", rho " + std::to_string(rho) + ")");
}

std::complex<double> SphereScattering::response(double cos_incidence) const {
  const double x = std::clamp(cos_incidence, -1.0, 1.0);
  std::complex<double> sum = 0.0;
  double p_prev = 1.0;  // P_0
  double p = x;         // P_1
  for (std::size_t m = 0; m < coefficients_.size(); ++m) {
    if (m == 0) {
      sum += coefficients_[0] * p_prev;
    } else {
      sum += coefficients_[m] * p;
      const double next = boost::math::legendre_next(static_cast<unsigned>(m), x, p, p_prev);
      p_prev = p;
      p = next;
    }
  }
  // The series uses e^(-i omega t); the DFT convention is its conjugate.
  return std::conj(sum);
}

std::complex<double> SphereHead::left(double azimuth_deg, double frequency_hz) const {
  const double mu = 2.0 * std::numbers::pi * frequency_hz * radius_m / speed_of_sound_m_s;
  const double rho = source_distance_m > 0.0 ? source_distance_m / radius_m : 0.0;
  return SphereScattering(mu, rho).response(std::sin(geometry::deg_to_rad(azimuth_deg)));
}

std::complex<double> SphereHead::right(double azimuth_deg, double frequency_hz) const {
  const double mu = 2.0 * std::numbers::pi * frequency_hz * radius_m / speed_of_sound_m_s;
  const double rho = source_distance_m > 0.0 ? source_distance_m / radius_m : 0.0;
  return SphereScattering(mu, rho).response(-std::sin(geometry::deg_to_rad(azimuth_deg)));
}

InterauralTable tabulate_sphere(const SphereHead& head, const AzimuthGridConfig& azimuth,
                                double frequency_step_hz, double max_frequency_hz) {
  if (!(frequency_step_hz > 0.0) || !(max_frequency_hz > 0.0)) {
    throw std::invalid_argument("tabulate_sphere: frequency step and maximum must be > 0");
  }
  InterauralTable t;
  const std::vector<double> azimuths = azimuth.azimuths_deg();
  t.azimuth_min_deg = azimuth.min_deg;
  t.azimuth_step_deg = azimuth.step_deg;
  t.azimuth_count = static_cast<int>(azimuths.size());
  t.frequency_step_hz = frequency_step_hz;
  t.frequency_count = static_cast<int>(std::ceil(max_frequency_hz / frequency_step_hz)) + 1;
  t.ipd_rad.assign(t.index(t.azimuth_count, 0), 0.0);
  t.iid_db.assign(t.ipd_rad.size(), 0.0);
  t.description = "rigid sphere, radius " + std::to_string(head.radius_m) + " m, " +
                  (head.source_distance_m > 0.0
                       ? "point source at " + std::to_string(head.source_distance_m) + " m"
                       : std::string("plane wave"));
  const double rho = head.source_distance_m > 0.0 ? head.source_distance_m / head.radius_m : 0.0;
  for (int k = 1; k < t.frequency_count; ++k) {
    const double mu =
        2.0 * std::numbers::pi * t.frequency_hz(k) * head.radius_m / head.speed_of_sound_m_s;
    const SphereScattering series(mu, rho);  // one series per frequency, all azimuths
    for (int i = 0; i < t.azimuth_count; ++i) {
      const double s = std::sin(geometry::deg_to_rad(azimuths[static_cast<std::size_t>(i)]));
      const std::complex<double> hl = series.response(s);
      const std::complex<double> hr = series.response(-s);
      const double wrapped = std::arg(hl * std::conj(hr));
      // Unwrap along frequency: from 0 Hz (IPD 0) each step changes the IPD by 2 pi df ITD,
      // far less than pi for any step the configuration allows.
      const double previous = t.ipd_rad[t.index(i, k - 1)];
      t.ipd_rad[t.index(i, k)] = previous + wrap_rad(wrapped - previous);
      t.iid_db[t.index(i, k)] = 20.0 * std::log10(std::abs(hl) / std::abs(hr));
    }
  }
  return t;
}

}  // namespace sigtrack::audition
