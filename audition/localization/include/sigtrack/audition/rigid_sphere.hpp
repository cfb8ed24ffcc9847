#pragma once
// Scattering of a sound wave by a rigid sphere, evaluated on its surface: the classical series
// (Rayleigh; Duda & Martens 1998, "Range dependence of the response of a spherical head model",
// J. Acoust. Soc. Am. 104(5), Eqs. (1)-(2)) in Legendre polynomials and spherical Hankel
// functions. With mu = k a = 2 pi f a / c and Theta the angle between the source direction and
// the ear,
//   plane wave:   H = (1 / mu^2) sum_m (-i)^(m-1) (2m+1) P_m(cos Theta) / h_m'(mu)
//   point source: H = -(rho / mu) e^(-i mu rho) sum_m (2m+1) P_m(cos Theta) h_m(mu rho) / h_m'(mu),
//                 rho = r / a,
// relative to the free-field pressure at the sphere's centre (h_m = j_m + i y_m, time factor
// e^(-i omega t)). We return the complex conjugate, so that a delay tau multiplies by
// e^(-j 2 pi f tau) as in a DFT (evidence.hpp's convention).
//
// This is pure geometry that the simulator could share (to render a sphere head exactly); it
// lives here because common/ is not ours to change. It could move to common/geometry.

#include <complex>
#include <vector>

#include "sigtrack/audition/interaural_model.hpp"

namespace sigtrack::audition {

// The series for one frequency (its coefficients depend on mu and rho only), evaluated at any
// angle of incidence. rho = 0 means a plane wave.
class SphereScattering {
 public:
  // Throws std::invalid_argument for mu <= 0 or 0 < rho <= 1, std::runtime_error if the series
  // does not converge within its term limit.
  SphereScattering(double mu, double rho);
  // Pressure at the surface point whose direction makes angle Theta with the source direction.
  std::complex<double> response(double cos_incidence) const;
  std::size_t terms() const { return coefficients_.size(); }

 private:
  std::vector<std::complex<double>> coefficients_;  // H = sum_m c_m P_m(cos Theta)
};

// Ear responses and interaural differences of a sphere of radius a with the ears at its poles
// (y = +-a, as geometry::HeadModel), for a source on the horizontal plane.
struct SphereHead {
  double radius_m = 0.09;
  double speed_of_sound_m_s = 343.0;
  double source_distance_m = 0.0;  // 0 = plane wave

  // H_left, H_right at this frequency (> 0) and azimuth.
  std::complex<double> left(double azimuth_deg, double frequency_hz) const;
  std::complex<double> right(double azimuth_deg, double frequency_hz) const;
};

// The sphere tabulated on the azimuth grid x 0, step, 2 step, ... up to at least max_hz, the IPD
// unwrapped along frequency from 0 Hz.
InterauralTable tabulate_sphere(const SphereHead& head, const AzimuthGridConfig& azimuth,
                                double frequency_step_hz, double max_frequency_hz);

}  // namespace sigtrack::audition
