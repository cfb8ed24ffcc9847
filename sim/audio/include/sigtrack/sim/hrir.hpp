#pragma once
// Head-related impulse responses for the binaural renderer: one interface, two backends —
// measured dummy-head data read from a SOFA file, and a rigid-sphere head model — so that a
// localizer is never tested only on the head it was tuned on.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

struct MYSOFA_EASY;

namespace sigtrack::sim {

// One impulse response per ear, same length, at sample_rate_hz().
struct HrirPair {
  std::vector<float> left;
  std::vector<float> right;
};

// Directions are relative to the head, REP 103: azimuth 0 = ahead, positive = to the left;
// elevation positive = up.
class HrirSet {
 public:
  virtual ~HrirSet() = default;
  virtual HrirPair hrir(double azimuth_deg, double elevation_deg) const = 0;
  virtual int sample_rate_hz() const = 0;
  virtual std::size_t length() const = 0;  // taps per ear
};

// Where Debian's libmysofa1 installs the MIT KEMAR (normal pinna) measurements.
inline constexpr const char* kKemarSofaPath = "/usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa";

// Measured HRIRs from a SOFA file. libmysofa resamples to the target rate on open and
// interpolates between the measured directions on each query.
class SofaHrirSet final : public HrirSet {
 public:
  // Throws std::runtime_error naming the path (and the package) when the file can't be read.
  explicit SofaHrirSet(const std::string& path = kKemarSofaPath, int sample_rate_hz = 48000);
  ~SofaHrirSet() override;
  SofaHrirSet(const SofaHrirSet&) = delete;
  SofaHrirSet& operator=(const SofaHrirSet&) = delete;

  HrirPair hrir(double azimuth_deg, double elevation_deg) const override;
  int sample_rate_hz() const override { return sample_rate_hz_; }
  std::size_t length() const override { return filter_length_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int sample_rate_hz_;
  std::size_t filter_length_{0};
  float measurement_radius_m_{1.0F};
  MYSOFA_EASY* easy_{nullptr};
  mutable std::mutex mutex_;  // libmysofa's query writes into scratch buffers of `easy_`
};

// Rigid spherical head (Brown & Duda 1998, "A structural model for binaural sound synthesis",
// IEEE Trans. Speech Audio Process. 6(5)): per ear a pure delay from Woodworth's ray model,
// realised as a windowed-sinc fractional delay, followed by the one-pole/one-zero head-shadow
// filter H(s) = (alpha(theta) s + beta) / (s + beta), beta = 2c/a, bilinear-transformed.
// theta is the angle between the source and the ear; ears at azimuth +-90 deg.
class SphereHrirSet final : public HrirSet {
 public:
  struct Params {
    double head_radius_m = 0.0875;  // Brown & Duda's average head
    double speed_of_sound_m_s = 343.0;
    int sample_rate_hz = 48000;
    std::size_t length = 256;
    double alpha_min = 0.1;        // Brown & Duda: shadow depth at theta_min
    double theta_min_deg = 150.0;  // Brown & Duda: angle of the deepest shadow
  };
  SphereHrirSet() : SphereHrirSet(Params{}) {}
  explicit SphereHrirSet(const Params& params);

  HrirPair hrir(double azimuth_deg, double elevation_deg) const override;
  int sample_rate_hz() const override { return params_.sample_rate_hz; }
  std::size_t length() const override { return params_.length; }
  const Params& params() const { return params_; }

  // Woodworth's interaural delay a/c (phi + sin phi) for the lateral angle phi of the
  // direction (positive: the left ear leads).
  double woodworth_itd_s(double azimuth_deg, double elevation_deg) const;

 private:
  Params params_;
};

}  // namespace sigtrack::sim
