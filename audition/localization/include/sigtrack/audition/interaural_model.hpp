#pragma once
// Head models: the interaural phase and level difference a source at a given azimuth produces
// at a given frequency. The localizer compares the measured IPD of each harmonic with these
// predictions (paper 1 §4.1: "a hypothesis of IPD P_h for each 5 degree candidate").
//
// Sign conventions (evidence.hpp, DESIGN.md): azimuth positive = to the robot's left;
// IPD = arg(X_L conj(X_R)) and IID = 10 log10(|X_L|^2 / |X_R|^2), both positive for a source on
// the left. The IPD is returned unwrapped (it may exceed pi): the localizer wraps differences.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sigtrack/audition/localization_config.hpp"
#include "sigtrack/geometry/geometry.hpp"

namespace sigtrack::audition {

class InterauralModel {
 public:
  virtual ~InterauralModel() = default;
  virtual double ipd_rad(double azimuth_deg, double frequency_hz) const = 0;
  virtual double iid_db(double azimuth_deg, double frequency_hz) const = 0;
  virtual std::string describe() const = 0;
  // Both at one frequency for each of `azimuths_deg` (a localizer's grid, once per bin): the
  // values of the calls above; a table interpolates the frequency once for all azimuths. An
  // empty `iid_db` asks for the IPD alone.
  virtual void at_frequency(double frequency_hz, std::span<const double> azimuths_deg,
                            std::span<double> ipd_rad, std::span<double> iid_db) const;
};

// The papers' auditory epipolar geometry: a path difference r (theta + sin theta) round a head of
// radius r (Woodworth's ITD, geometry::HeadModel), IPD = 2 pi f ITD. It carries no level: IID 0.
class EpipolarModel final : public InterauralModel {
 public:
  explicit EpipolarModel(geometry::HeadModel head) : head_(head) {}
  double ipd_rad(double azimuth_deg, double frequency_hz) const override;
  double iid_db(double, double) const override { return 0.0; }
  std::string describe() const override;

 private:
  geometry::HeadModel head_;
};

// Two microphones `distance_m` apart in free field: path difference d sin theta; IID 0.
class FreeFieldModel final : public InterauralModel {
 public:
  FreeFieldModel(double microphone_distance_m, double speed_of_sound_m_s);
  double ipd_rad(double azimuth_deg, double frequency_hz) const override;
  double iid_db(double, double) const override { return 0.0; }
  std::string describe() const override;

 private:
  double distance_m_;
  double speed_of_sound_m_s_;
};

// IPD and IID tabulated on a uniform azimuth grid x a uniform frequency grid f_k = k * step
// (k = 0 .. frequency_count - 1, so the first column is 0 Hz where IPD = IID = 0 by definition).
// The IPD of each azimuth is unwrapped along frequency. Row-major: [azimuth][frequency].
struct InterauralTable {
  double azimuth_min_deg = -90.0;
  double azimuth_step_deg = 5.0;
  int azimuth_count = 0;
  double frequency_step_hz = 0.0;
  int frequency_count = 0;
  std::vector<double> ipd_rad;
  std::vector<double> iid_db;
  std::string description;  // what it was made from

  double azimuth_deg(int i) const { return azimuth_min_deg + azimuth_step_deg * i; }
  double frequency_hz(int k) const { return frequency_step_hz * k; }
  double max_frequency_hz() const { return frequency_hz(frequency_count - 1); }
  std::size_t index(int azimuth_index, int frequency_index) const {
    return static_cast<std::size_t>(azimuth_index) * static_cast<std::size_t>(frequency_count) +
           static_cast<std::size_t>(frequency_index);
  }
  // Throws std::invalid_argument naming what is inconsistent (sizes, steps, counts).
  void validate() const;
};

// A model read from a table, interpolated linearly in azimuth and frequency. Azimuths outside the
// grid are clamped to it; above the table's highest frequency the IPD keeps its phase delay
// (IPD proportional to f) and the IID its last value.
class TabulatedModel final : public InterauralModel {
 public:
  explicit TabulatedModel(InterauralTable table);
  double ipd_rad(double azimuth_deg, double frequency_hz) const override;
  double iid_db(double azimuth_deg, double frequency_hz) const override;
  std::string describe() const override { return table_.description; }
  void at_frequency(double frequency_hz, std::span<const double> azimuths_deg,
                    std::span<double> ipd_rad, std::span<double> iid_db) const override;
  const InterauralTable& table() const { return table_; }

 private:
  // Where a frequency falls between the table's columns.
  struct FrequencyPoint {
    double frequency_hz;
    bool above;  // at or above the last column (see the header comment)
    int k0;
    double weight;  // of column k0 + 1
  };
  FrequencyPoint frequency_point(double frequency_hz) const;
  // Where an azimuth falls between the table's rows.
  struct AzimuthPoint {
    int a0 = 0;
    int a1 = 0;
    double weight = 0.0;  // of row a1
  };
  AzimuthPoint azimuth_point(double azimuth_deg) const;
  double lookup(const std::vector<double>& values, const AzimuthPoint& a, const FrequencyPoint& f,
                bool phase) const;
  InterauralTable table_;
};

// Tabulates any model on the given grids (e.g. to write a calibration file from a model).
InterauralTable tabulate(const InterauralModel& model, const AzimuthGridConfig& azimuth,
                         double frequency_step_hz, double max_frequency_hz);

// The model the configuration names. The sphere is tabulated on the azimuth grid up to
// config.max_frequency_hz(); `sofa` and `calibration` read their files (throwing
// std::runtime_error with the path when they cannot be read).
std::shared_ptr<const InterauralModel> make_interaural_model(const LocalizationConfig& config);

}  // namespace sigtrack::audition
