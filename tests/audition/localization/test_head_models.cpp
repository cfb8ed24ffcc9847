// Head models: the epipolar and free-field formulas by hand, the rigid sphere's limits (Kuhn
// 1977 at low frequency, Woodworth at high frequency), the KEMAR SOFA table's plausibility and
// the calibration file round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>

#include "../../support/temp_dir.hpp"
#include "sigtrack/audition/interaural_model.hpp"
#include "sigtrack/audition/measured_tables.hpp"
#include "sigtrack/audition/rigid_sphere.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::audition {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius_m = 0.09;
constexpr double kC_m_s = 343.0;
constexpr const char* kKemar = "/usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa";

double rad(double deg) { return deg * kPi / 180.0; }

TEST(EpipolarModel, WoodworthPathDifference) {
  const EpipolarModel m(geometry::HeadModel(kRadius_m, kC_m_s));
  // 500 Hz, 30 deg: 2 pi 500 * 0.09 (pi/6 + 1/2) / 343 = 3141.59 * 0.09 * 1.02360 / 343
  //   = 0.84378 rad.
  EXPECT_NEAR(m.ipd_rad(30.0, 500.0), 2 * kPi * 500 * 0.09 * (kPi / 6 + 0.5) / 343, 1e-12);
  EXPECT_NEAR(m.ipd_rad(30.0, 500.0), 0.84378, 1e-5);
  EXPECT_NEAR(m.ipd_rad(-30.0, 500.0), -m.ipd_rad(30.0, 500.0), 1e-12);  // left positive
  EXPECT_EQ(m.iid_db(60.0, 2000.0), 0.0);
}

TEST(FreeFieldModel, SineOfAzimuth) {
  const FreeFieldModel m(0.18, kC_m_s);
  // 500 Hz, 30 deg: 2 pi 500 * 0.18 * 0.5 / 343 = 0.82433 rad.
  EXPECT_NEAR(m.ipd_rad(30.0, 500.0), 0.82433, 1e-5);
  EXPECT_NEAR(m.ipd_rad(-90.0, 1000.0), -2 * kPi * 1000 * 0.18 / 343, 1e-12);
  EXPECT_EQ(m.iid_db(60.0, 2000.0), 0.0);
}

TEST(SphereScattering, PressureLimits) {
  // ka -> 0: the sphere is acoustically invisible, |H| = 1 everywhere (to O(ka)).
  const SphereScattering low(0.01, 0.0);
  for (double c : {1.0, 0.0, -1.0}) EXPECT_NEAR(std::abs(low.response(c)), 1.0, 0.02);
  // ka >> 1: the lit pole sees pressure doubling (+6 dB) from the reflection.
  const SphereScattering high(50.0, 0.0);
  EXPECT_NEAR(std::abs(high.response(1.0)), 2.0, 0.01);
  // A point source far away is a plane wave (Duda & Martens: rho -> infinity), to O(1/(k r)):
  // at r = 50 m and mu = 1 (k r = 556) within 0.5 %.
  const SphereScattering plane(1.0, 0.0);
  const SphereScattering far(1.0, 50.0 / kRadius_m);
  for (double c : {1.0, 0.3, -1.0}) {
    EXPECT_NEAR(std::abs(far.response(c) / plane.response(c) - 1.0), 0.0, 5e-3) << c;
  }
  EXPECT_THROW(SphereScattering(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(SphereScattering(1.0, 0.9), std::invalid_argument);  // source inside the head
}

TEST(SphereScattering, LitEarLeadsInDftConvention) {
  // A source on the left: the left ear's response leads (positive phase, DFT convention), so
  // IPD = arg(H_L conj(H_R)) > 0 and the left ear is louder.
  const SphereHead head{kRadius_m, kC_m_s, 0.0};
  // At 300 Hz the IPD (about 0.8 rad) is below pi, so its wrapped value has the sign.
  const auto hl = head.left(60.0, 300.0);
  const auto hr = head.right(60.0, 300.0);
  EXPECT_GT(std::arg(hl * std::conj(hr)), 0.0);
  EXPECT_GT(std::abs(hl), std::abs(hr));
}

class SphereTable : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    AzimuthGridConfig grid;  // -90..90 step 5
    model_ = new TabulatedModel(
        tabulate_sphere(SphereHead{kRadius_m, kC_m_s, 0.0}, grid, 10.0, 12500.0));
  }
  static void TearDownTestSuite() { delete model_; }
  static double itd_s(double az, double f) { return model_->ipd_rad(az, f) / (2 * kPi * f); }
  static TabulatedModel* model_;
};
TabulatedModel* SphereTable::model_ = nullptr;

TEST_F(SphereTable, LowFrequencyItdIsKuhnsThreeAOverC) {
  // Kuhn (1977): for ka << 1 the ITD is 3 a/c sin theta, 1.5 x the free-field 2 a/c sin theta.
  // At 50 Hz (ka = 0.08) the O((ka)^2) correction is below 0.5 %.
  for (double az : {10.0, 30.0, 60.0, 90.0, -45.0}) {
    const double kuhn = 3.0 * kRadius_m / kC_m_s * std::sin(rad(az));
    EXPECT_NEAR(itd_s(az, 50.0) / kuhn, 1.0, 5e-3) << az;
  }
}

TEST_F(SphereTable, HighFrequencyItdTendsToWoodworth) {
  // For ka >> 1 the phase delay approaches the ray path a/c (theta + sin theta) (Woodworth),
  // slowly (creeping waves): within 5 % at 12 kHz (ka = 19.8); at 1.5 kHz it is still 5-15 %
  // above, and at 50 Hz 17-50 % above (the Kuhn regime): the convergence must be visible.
  for (double az : {10.0, 30.0, 60.0, 90.0}) {
    const double woodworth = kRadius_m / kC_m_s * (rad(az) + std::sin(rad(az)));
    EXPECT_NEAR(itd_s(az, 12000.0) / woodworth, 1.0, 0.05) << az;
    EXPECT_GT(itd_s(az, 50.0) / woodworth, itd_s(az, 12000.0) / woodworth + 0.1) << az;
  }
}

TEST_F(SphereTable, LevelDifferenceGrowsWithFrequencyAndHasTheSourcesSign) {
  EXPECT_NEAR(model_->iid_db(90.0, 20.0), 0.0, 0.01);
  EXPECT_GT(model_->iid_db(90.0, 3000.0), 3.0);  // head shadow at ka = 5
  EXPECT_GT(model_->iid_db(90.0, 3000.0), model_->iid_db(90.0, 500.0));
  for (double az : {20.0, 45.0, 90.0}) {
    EXPECT_NEAR(model_->iid_db(-az, 2000.0), -model_->iid_db(az, 2000.0), 1e-9) << az;
    EXPECT_NEAR(model_->ipd_rad(-az, 700.0), -model_->ipd_rad(az, 700.0), 1e-9) << az;
  }
  EXPECT_NEAR(model_->ipd_rad(0.0, 1000.0), 0.0, 1e-12);
}

TEST_F(SphereTable, InterpolationMatchesTheSeriesBetweenGridPoints) {
  // 1234.5 Hz lies between the 10 Hz columns; IPD is smooth in f: linear interpolation error
  // ~ (df)^2 / 8 * IPD'' is below 1e-4 rad.
  const SphereHead head{kRadius_m, kC_m_s, 0.0};
  const double f = 1234.5;
  const double direct = std::arg(head.left(60.0, f) * std::conj(head.right(60.0, f)));
  // The series gives the IPD modulo 2 pi, the table unwrapped (about 2 pi 1234.5 * 0.6 ms).
  const double table = model_->ipd_rad(60.0, f);
  EXPECT_GT(table, kPi);
  EXPECT_NEAR(std::remainder(table - direct, 2 * kPi), 0.0, 1e-4);
  const double iid =
      20.0 * std::log10(std::abs(head.left(60.0, f)) / std::abs(head.right(60.0, f)));
  EXPECT_NEAR(model_->iid_db(60.0, f), iid, 1e-3);
}

TEST(TabulatedModel, InterpolatesClampsAndExtrapolates) {
  InterauralTable t;
  t.azimuth_min_deg = 0.0;
  t.azimuth_step_deg = 10.0;
  t.azimuth_count = 2;
  t.frequency_step_hz = 100.0;
  t.frequency_count = 3;           // 0, 100, 200 Hz
  t.ipd_rad = {0, 1, 2, 0, 3, 6};  // az 0: 0, 1, 2; az 10: 0, 3, 6
  t.iid_db = {0, 0, 4, 0, 0, 8};
  const TabulatedModel m(t);
  EXPECT_NEAR(m.ipd_rad(5.0, 150.0), 0.5 * 1.5 + 0.5 * 4.5, 1e-12);  // bilinear
  EXPECT_NEAR(m.ipd_rad(20.0, 100.0), 3.0, 1e-12);                   // azimuth clamped
  EXPECT_NEAR(m.ipd_rad(0.0, 400.0), 4.0, 1e-12);  // above the table: same phase delay
  EXPECT_NEAR(m.iid_db(10.0, 400.0), 8.0, 1e-12);  // and the last level
  t.iid_db.pop_back();
  EXPECT_THROW(TabulatedModel{t}, std::invalid_argument);
}

TEST(SofaTable, KemarIsPlausibleAndLateralised) {
  ASSERT_TRUE(std::filesystem::exists(kKemar))
      << kKemar << " is missing: install the Debian package libmysofa1 (scripts/setup.sh)";
  AzimuthGridConfig grid;
  const TabulatedModel m(tabulate_sofa(kKemar, grid, 0.0, 48000, 4096, 3500.0));
  // DATA.md: KEMAR's broadband interaural delays at 30/60/90 deg are about 0.25/0.52/0.73 ms.
  // Below 1 kHz the phase delay is larger (the Kuhn regime; the sphere's 3a/c gives 0.39, 0.68,
  // 0.79 ms at 300 Hz): accept 1.1-1.8 x the broadband value at 300 Hz.
  const double broadband_s[] = {0.25e-3, 0.52e-3, 0.73e-3};
  const double az[] = {30.0, 60.0, 90.0};
  for (int i = 0; i < 3; ++i) {
    const double itd = m.ipd_rad(az[i], 300.0) / (2 * kPi * 300.0);
    EXPECT_GT(itd, 1.1 * broadband_s[i]) << az[i];
    EXPECT_LT(itd, 1.8 * broadband_s[i]) << az[i];
    // The dummy head is nearly left-right symmetric: within 10 % of the mirror image.
    EXPECT_NEAR(m.ipd_rad(-az[i], 300.0), -m.ipd_rad(az[i], 300.0), 0.1 * m.ipd_rad(az[i], 300.0));
    // The near ear is louder in the IID band (1.5-3 kHz): KEMAR shadows by several dB.
    EXPECT_GT(m.iid_db(az[i], 2500.0), 3.0) << az[i];
    EXPECT_LT(m.iid_db(-az[i], 2500.0), -3.0) << az[i];
  }
  EXPECT_NE(m.describe().find("MIT_KEMAR"), std::string::npos);
}

TEST(SofaTable, MissingFileNamesPathAndPackage) {
  try {
    tabulate_sofa("/nonexistent/head.sofa", AzimuthGridConfig{}, 0.0, 48000, 4096, 3000.0);
    FAIL() << "opened a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/head.sofa"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("libmysofa"), std::string::npos);
  }
}

TEST(CalibrationFile, RoundTripKeepsEveryValue) {
  const testing::TempDir dir("aloc");
  AzimuthGridConfig grid{-90.0, 90.0, 15.0};
  const InterauralTable t = tabulate_sphere(SphereHead{kRadius_m, kC_m_s, 0.0}, grid, 50.0, 3000.0);
  const auto path = dir / "head.yaml";
  write_calibration_file(path, t);
  const InterauralTable back = read_calibration_file(path);
  EXPECT_EQ(back.azimuth_count, t.azimuth_count);
  EXPECT_EQ(back.frequency_count, t.frequency_count);
  EXPECT_DOUBLE_EQ(back.azimuth_min_deg, t.azimuth_min_deg);
  EXPECT_DOUBLE_EQ(back.azimuth_step_deg, t.azimuth_step_deg);
  EXPECT_DOUBLE_EQ(back.frequency_step_hz, t.frequency_step_hz);
  EXPECT_EQ(back.description, t.description);
  ASSERT_EQ(back.ipd_rad.size(), t.ipd_rad.size());
  for (std::size_t i = 0; i < t.ipd_rad.size(); ++i) {
    // 17 significant digits read back the same double.
    EXPECT_EQ(back.ipd_rad[i], t.ipd_rad[i]) << i;
    EXPECT_EQ(back.iid_db[i], t.iid_db[i]) << i;
  }
}

TEST(CalibrationFile, MalformedFileNamesLineAndKey) {
  const testing::TempDir dir("aloc");
  const auto path = dir.write("bad.yaml",
                              "interaural_calibration:\n"
                              "  format_version: 1\n"
                              "  frequency_step_hz: 100\n"
                              "  frequency_count: 3\n"
                              "  directions:\n"
                              "    - {azimuth_deg: -10, ipd_rad: [0, -1, -2], iid_db: [0, 0, 0]}\n"
                              "    - {azimuth_deg: 10, ipd_rad: [0, 1], iid_db: [0, 0, 0]}\n");
  try {
    read_calibration_file(path);
    FAIL() << "read a table with a short row";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.key(), "interaural_calibration.directions[1].ipd_rad");
    EXPECT_NE(e.detail().find("expected frequency_count = 3"), std::string::npos) << e.what();
  }
  const auto typo = dir.write("typo.yaml",
                              "interaural_calibration:\n"
                              "  format_version: 1\n"
                              "  frequency_step_hz: 100\n"
                              "  frequency_count: 2\n"
                              "  directions:\n"
                              "    - {azimuth_deg: 0, ipd_rad: [0, 0], iid_db: [0, 0], idd: 1}\n");
  try {
    read_calibration_file(typo);
    FAIL() << "accepted an unknown key";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_NE(std::string(e.what()).find("idd"), std::string::npos) << e.what();
  }
}

TEST(MakeInterauralModel, RefusesACalibrationTableShortOfTheBands) {
  const testing::TempDir dir("aloc");
  LocalizationConfig cfg;
  cfg.head.kind = HeadModelKind::kCalibration;
  cfg.head.calibration_path = dir / "short.yaml";
  // Up to 2 kHz only; the IID and GCC-PHAT bands reach 3 kHz.
  write_calibration_file(cfg.head.calibration_path, tabulate(FreeFieldModel(0.18, kC_m_s),
                                                             AzimuthGridConfig{}, 100.0, 2000.0));
  try {
    make_interaural_model(cfg);
    FAIL() << "accepted a table that stops at 2 kHz";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("short.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3000"), std::string::npos) << e.what();
  }
}

TEST(MakeInterauralModel, EveryKindFromConfig) {
  LocalizationConfig cfg;
  cfg.head.kind = HeadModelKind::kEpipolar;
  const auto epi = make_interaural_model(cfg);
  EXPECT_NEAR(epi->ipd_rad(30.0, 500.0), 0.84378, 1e-5);
  cfg.head.kind = HeadModelKind::kFreeField;
  EXPECT_NEAR(make_interaural_model(cfg)->ipd_rad(30.0, 500.0), 0.82433, 1e-5);
  cfg.head.kind = HeadModelKind::kSphere;
  const auto sphere = make_interaural_model(cfg);
  // Kuhn's limit again, through the configured table (10 Hz steps up to 3 kHz).
  EXPECT_NEAR(sphere->ipd_rad(90.0, 20.0) / (2 * kPi * 20.0), 3 * kRadius_m / kC_m_s, 1e-5);
  // A calibration file written from the sphere gives the sphere back.
  const testing::TempDir dir("aloc");
  cfg.head.calibration_path = dir / "cal.yaml";
  write_calibration_file(cfg.head.calibration_path,
                         dynamic_cast<const TabulatedModel&>(*sphere).table());
  cfg.head.kind = HeadModelKind::kCalibration;
  EXPECT_EQ(make_interaural_model(cfg)->ipd_rad(37.0, 777.0), sphere->ipd_rad(37.0, 777.0));
  cfg.head.kind = HeadModelKind::kSofa;
  cfg.head.sofa_path = kKemar;
  EXPECT_GT(make_interaural_model(cfg)->ipd_rad(60.0, 500.0), 0.0);
}

}  // namespace
}  // namespace sigtrack::audition
