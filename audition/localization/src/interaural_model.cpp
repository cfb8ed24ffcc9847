#include "sigtrack/audition/interaural_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sigtrack/audition/measured_tables.hpp"
#include "sigtrack/audition/rigid_sphere.hpp"

namespace sigtrack::audition {

double EpipolarModel::ipd_rad(double azimuth_deg, double frequency_hz) const {
  return 2.0 * std::numbers::pi * frequency_hz * head_.itd_s(azimuth_deg);
}

std::string EpipolarModel::describe() const {
  return "auditory epipolar geometry r(theta + sin theta), r = " +
         std::to_string(head_.radius_m()) + " m";
}

FreeFieldModel::FreeFieldModel(double microphone_distance_m, double speed_of_sound_m_s)
    : distance_m_(microphone_distance_m), speed_of_sound_m_s_(speed_of_sound_m_s) {
  if (!(distance_m_ > 0.0) || !(speed_of_sound_m_s_ > 0.0)) {
    throw std::invalid_argument("FreeFieldModel: distance and speed of sound must be > 0");
  }
}

double FreeFieldModel::ipd_rad(double azimuth_deg, double frequency_hz) const {
  const double itd_s =
      distance_m_ * std::sin(geometry::deg_to_rad(azimuth_deg)) / speed_of_sound_m_s_;
  return 2.0 * std::numbers::pi * frequency_hz * itd_s;
}

std::string FreeFieldModel::describe() const {
  return "free-field pair d sin theta, d = " + std::to_string(distance_m_) + " m";
}

void InterauralTable::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("interaural table: " + what);
  };
  if (azimuth_count < 1) fail("needs at least one azimuth");
  if (azimuth_count > 1 && !(azimuth_step_deg > 0.0)) fail("azimuth step must be > 0");
  if (frequency_count < 2) fail("needs at least two frequencies (0 Hz and one more)");
  if (!(frequency_step_hz > 0.0)) fail("frequency step must be > 0");
  const std::size_t n = index(azimuth_count, 0);
  if (ipd_rad.size() != n || iid_db.size() != n) {
    fail("expected " + std::to_string(n) + " values per quantity (" +
         std::to_string(azimuth_count) + " azimuths x " + std::to_string(frequency_count) +
         " frequencies), got " + std::to_string(ipd_rad.size()) + " IPD and " +
         std::to_string(iid_db.size()) + " IID values");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(ipd_rad[i]) || !std::isfinite(iid_db[i])) fail("holds a non-finite value");
  }
}

TabulatedModel::TabulatedModel(InterauralTable table) : table_(std::move(table)) {
  table_.validate();
}

void InterauralModel::at_frequency(double frequency_hz, std::span<const double> azimuths_deg,
                                   std::span<double> ipd_rad_out,
                                   std::span<double> iid_db_out) const {
  for (std::size_t i = 0; i < azimuths_deg.size(); ++i) {
    ipd_rad_out[i] = ipd_rad(azimuths_deg[i], frequency_hz);
    if (!iid_db_out.empty()) iid_db_out[i] = iid_db(azimuths_deg[i], frequency_hz);
  }
}

TabulatedModel::FrequencyPoint TabulatedModel::frequency_point(double frequency_hz) const {
  const InterauralTable& t = table_;
  FrequencyPoint p{std::max(frequency_hz, 0.0), false, 0, 0.0};
  if (p.frequency_hz >= t.max_frequency_hz()) {
    p.above = true;
    return p;
  }
  const double fi = p.frequency_hz / t.frequency_step_hz;
  p.k0 = std::min(static_cast<int>(fi), t.frequency_count - 2);
  p.weight = fi - p.k0;
  return p;
}

TabulatedModel::AzimuthPoint TabulatedModel::azimuth_point(double azimuth_deg) const {
  const InterauralTable& t = table_;
  // Azimuth: linear between the two neighbouring rows, clamped to the grid.
  double ai = t.azimuth_count > 1 ? (azimuth_deg - t.azimuth_min_deg) / t.azimuth_step_deg : 0.0;
  ai = std::clamp(ai, 0.0, static_cast<double>(t.azimuth_count - 1));
  AzimuthPoint p;
  p.a0 = std::min(static_cast<int>(ai), std::max(t.azimuth_count - 2, 0));
  p.a1 = std::min(p.a0 + 1, t.azimuth_count - 1);
  p.weight = ai - p.a0;
  return p;
}

double TabulatedModel::lookup(const std::vector<double>& values, const AzimuthPoint& a,
                              const FrequencyPoint& f, bool phase) const {
  const InterauralTable& t = table_;
  // Frequency: linear between columns; above the table, see the header.
  auto at_frequency = [&](int row) {
    if (f.above) {
      const double v = values[t.index(row, t.frequency_count - 1)];
      return phase ? v * f.frequency_hz / t.max_frequency_hz() : v;
    }
    return (1.0 - f.weight) * values[t.index(row, f.k0)] +
           f.weight * values[t.index(row, f.k0 + 1)];
  };
  const double v0 = at_frequency(a.a0);
  // On a grid row (the localizers' hypotheses are the table's rows) the next row has weight 0.
  return a.a1 == a.a0 || a.weight == 0.0 ? v0
                                         : (1.0 - a.weight) * v0 + a.weight * at_frequency(a.a1);
}

double TabulatedModel::ipd_rad(double azimuth_deg, double frequency_hz) const {
  return lookup(table_.ipd_rad, azimuth_point(azimuth_deg), frequency_point(frequency_hz), true);
}

double TabulatedModel::iid_db(double azimuth_deg, double frequency_hz) const {
  return lookup(table_.iid_db, azimuth_point(azimuth_deg), frequency_point(frequency_hz), false);
}

void TabulatedModel::at_frequency(double frequency_hz, std::span<const double> azimuths_deg,
                                  std::span<double> ipd_rad_out,
                                  std::span<double> iid_db_out) const {
  const FrequencyPoint f = frequency_point(frequency_hz);
  for (std::size_t i = 0; i < azimuths_deg.size(); ++i) {
    const AzimuthPoint a = azimuth_point(azimuths_deg[i]);
    ipd_rad_out[i] = lookup(table_.ipd_rad, a, f, true);
    if (!iid_db_out.empty()) iid_db_out[i] = lookup(table_.iid_db, a, f, false);
  }
}

InterauralTable tabulate(const InterauralModel& model, const AzimuthGridConfig& azimuth,
                         double frequency_step_hz, double max_frequency_hz) {
  if (!(frequency_step_hz > 0.0) || !(max_frequency_hz > 0.0)) {
    throw std::invalid_argument("tabulate: frequency step and maximum must be > 0");
  }
  InterauralTable t;
  const std::vector<double> azimuths = azimuth.azimuths_deg();
  t.azimuth_min_deg = azimuth.min_deg;
  t.azimuth_step_deg = azimuth.step_deg;
  t.azimuth_count = static_cast<int>(azimuths.size());
  t.frequency_step_hz = frequency_step_hz;
  t.frequency_count = static_cast<int>(std::ceil(max_frequency_hz / frequency_step_hz)) + 1;
  t.description = model.describe();
  t.ipd_rad.resize(t.index(t.azimuth_count, 0));
  t.iid_db.resize(t.ipd_rad.size());
  for (int i = 0; i < t.azimuth_count; ++i) {
    for (int k = 0; k < t.frequency_count; ++k) {
      const double az = azimuths[static_cast<std::size_t>(i)];
      t.ipd_rad[t.index(i, k)] = model.ipd_rad(az, t.frequency_hz(k));
      t.iid_db[t.index(i, k)] = model.iid_db(az, t.frequency_hz(k));
    }
  }
  return t;
}

std::shared_ptr<const InterauralModel> make_interaural_model(const LocalizationConfig& config) {
  const HeadModelConfig& h = config.head;
  switch (h.kind) {
    case HeadModelKind::kEpipolar:
      return std::make_shared<EpipolarModel>(geometry::HeadModel(h.radius_m, h.speed_of_sound_m_s));
    case HeadModelKind::kFreeField:
      return std::make_shared<FreeFieldModel>(h.microphone_distance_m, h.speed_of_sound_m_s);
    case HeadModelKind::kSphere: {
      const SphereHead head{h.radius_m, h.speed_of_sound_m_s, h.sphere_source_distance_m};
      return std::make_shared<TabulatedModel>(tabulate_sphere(
          head, config.azimuth, h.sphere_frequency_step_hz, config.max_frequency_hz()));
    }
    case HeadModelKind::kSofa:
      return std::make_shared<TabulatedModel>(
          tabulate_sofa(h.sofa_path, config.azimuth, h.sofa_elevation_deg, h.sample_rate_hz,
                        h.sofa_fft_size, config.max_frequency_hz()));
    case HeadModelKind::kCalibration: {
      InterauralTable table = read_calibration_file(h.calibration_path);
      // Above its last column a table only extrapolates: refuse one that stops short of the
      // bands the localizer uses (one column of slack for rounding).
      if (table.max_frequency_hz() + table.frequency_step_hz < config.max_frequency_hz()) {
        throw std::runtime_error("calibration file '" + h.calibration_path.string() + "' reaches " +
                                 std::to_string(table.max_frequency_hz()) +
                                 " Hz; the IPD, IID and GCC-PHAT bands need " +
                                 std::to_string(config.max_frequency_hz()) + " Hz");
      }
      return std::make_shared<TabulatedModel>(std::move(table));
    }
  }
  throw std::logic_error("make_interaural_model: unknown head model");
}

}  // namespace sigtrack::audition
