// Interaural tables from a SOFA file's measured head-related impulse responses.
#include <fftw3.h>
#include <mysofa.h>

#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "interaural_util.hpp"
#include "sigtrack/audition/measured_tables.hpp"

namespace sigtrack::audition {
namespace {

// |H|^2 below this counts as this (a spectral zero would give an infinite IID).
constexpr double kPowerFloor = 1e-30;

struct SofaCloser {
  void operator()(MYSOFA_EASY* e) const { mysofa_close(e); }
};
struct PlanDestroyer {
  void operator()(fftwf_plan_s* p) const { fftwf_destroy_plan(p); }
};
struct FftwFree {
  void operator()(void* p) const { fftwf_free(p); }
};

}  // namespace

InterauralTable tabulate_sofa(const std::filesystem::path& path, const AzimuthGridConfig& azimuth,
                              double elevation_deg, int sample_rate_hz, int fft_size,
                              double max_frequency_hz) {
  int filter_length = 0;
  int err = 0;
  // The table only needs the interaural phase and level up to a few kHz, where the file's own
  // sampling rate serves as well as ours: open it at that rate, as measured, for resampling 710
  // HRIR pairs from 44.1 to 48 kHz took 0.35 s of every start. Loudness normalisation (one
  // factor for both ears) changes neither phase nor level difference: skipped too.
  float file_rate_hz = static_cast<float>(sample_rate_hz);
  if (MYSOFA_HRTF* header = mysofa_load(path.c_str(), &err); header != nullptr) {
    if (err == MYSOFA_OK && header->DataSamplingRate.elements >= 1 &&
        header->DataSamplingRate.values[0] > 0.0F)
      file_rate_hz = header->DataSamplingRate.values[0];
    mysofa_free(header);
  }
  err = 0;
  std::unique_ptr<MYSOFA_EASY, SofaCloser> easy(
      mysofa_open_advanced(path.c_str(), file_rate_hz, &filter_length, &err, false,
                           MYSOFA_DEFAULT_NEIGH_STEP_ANGLE, MYSOFA_DEFAULT_NEIGH_STEP_RADIUS));
  if (easy == nullptr || err != MYSOFA_OK) {
    throw std::runtime_error("cannot read the SOFA file '" + path.string() + "' (libmysofa error " +
                             std::to_string(err) +
                             "); the MIT KEMAR file ships with the Debian package libmysofa1 "
                             "(scripts/setup.sh installs it)");
  }
  if (filter_length > fft_size) {
    throw std::runtime_error(
        "SOFA file '" + path.string() + "': its HRIRs have " + std::to_string(filter_length) +
        " taps, more than audition.localization.sofa.fft_size (" + std::to_string(fft_size) + ")");
  }
  // Queries are cartesian: ask at the measurement distance so the nearest-neighbour search
  // compares directions, not radii (as sim/audio does).
  const float* p0 = easy->hrtf->SourcePosition.values;
  float radius_m = std::sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]);
  if (!(radius_m > 0.0F)) radius_m = 1.0F;

  const auto n = static_cast<std::size_t>(fft_size);
  const std::size_t bins = n / 2 + 1;
  std::unique_ptr<float, FftwFree> in(static_cast<float*>(fftwf_malloc(sizeof(float) * n)));
  std::unique_ptr<fftwf_complex, FftwFree> out(
      static_cast<fftwf_complex*>(fftwf_malloc(sizeof(fftwf_complex) * bins)));
  std::unique_ptr<fftwf_plan_s, PlanDestroyer> plan(
      fftwf_plan_dft_r2c_1d(fft_size, in.get(), out.get(), FFTW_ESTIMATE));
  auto spectrum = [&](const std::vector<float>& ir) {
    std::fill(in.get(), in.get() + n, 0.0F);
    std::copy(ir.begin(), ir.end(), in.get());
    fftwf_execute(plan.get());
    std::vector<std::complex<double>> h(bins);
    for (std::size_t k = 0; k < bins; ++k) h[k] = {out.get()[k][0], out.get()[k][1]};
    return h;
  };

  InterauralTable t;
  const std::vector<double> azimuths = azimuth.azimuths_deg();
  t.azimuth_min_deg = azimuth.min_deg;
  t.azimuth_step_deg = azimuth.step_deg;
  t.azimuth_count = static_cast<int>(azimuths.size());
  t.frequency_step_hz = static_cast<double>(file_rate_hz) / fft_size;
  t.frequency_count =
      std::min(static_cast<int>(bins),
               static_cast<int>(std::ceil(max_frequency_hz / t.frequency_step_hz)) + 1);
  t.ipd_rad.assign(t.index(t.azimuth_count, 0), 0.0);
  t.iid_db.assign(t.ipd_rad.size(), 0.0);
  t.description = "SOFA " + path.string() + ", elevation " + std::to_string(elevation_deg) +
                  " deg, " + std::to_string(fft_size) + "-point FFT at " +
                  std::to_string(static_cast<int>(file_rate_hz)) + " Hz";

  const double el = geometry::deg_to_rad(elevation_deg);
  std::vector<float> left(static_cast<std::size_t>(filter_length));
  std::vector<float> right(left.size());
  for (int i = 0; i < t.azimuth_count; ++i) {
    const double az = geometry::deg_to_rad(azimuths[static_cast<std::size_t>(i)]);
    float delay_left_s = 0.0F;
    float delay_right_s = 0.0F;
    // SOFA and REP 103 agree: x ahead, y left, z up.
    mysofa_getfilter_float(easy.get(), static_cast<float>(std::cos(el) * std::cos(az)) * radius_m,
                           static_cast<float>(std::cos(el) * std::sin(az)) * radius_m,
                           static_cast<float>(std::sin(el)) * radius_m, left.data(), right.data(),
                           &delay_left_s, &delay_right_s);
    const auto hl = spectrum(left);
    const auto hr = spectrum(right);
    for (int k = 1; k < t.frequency_count; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double f = t.frequency_hz(k);
      // Onsets stored apart from the IRs (zero for KEMAR) delay each ear: exact in phase.
      const double delay_phase =
          -2.0 * std::numbers::pi * f * (static_cast<double>(delay_left_s) - delay_right_s);
      const double wrapped = std::arg(hl[kk] * std::conj(hr[kk])) + delay_phase;
      // Unwrap along frequency from 0 Hz: one FFT bin changes the IPD by 2 pi df ITD, about
      // 0.06 rad for df = 11.7 Hz and a 0.8 ms ITD.
      const double previous = t.ipd_rad[t.index(i, k - 1)];
      t.ipd_rad[t.index(i, k)] = previous + wrap_rad(wrapped - previous);
      const double pl = std::max(std::norm(hl[kk]), kPowerFloor);
      const double pr = std::max(std::norm(hr[kk]), kPowerFloor);
      t.iid_db[t.index(i, k)] = 10.0 * std::log10(pl / pr);
    }
  }
  return t;
}

}  // namespace sigtrack::audition
