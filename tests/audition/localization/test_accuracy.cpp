// Localization accuracy on synthetic evidence: each head model on evidence it generated (the
// method's self-consistency, with phase noise), and the crossing rule of issue 4 -- evidence
// from the measured KEMAR HRIRs localized with the rigid sphere, evidence from the sphere
// localized with the KEMAR table -- always next to the GCC-PHAT baseline on the same head model.
// A head model is never tested on the data it was built from.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sigtrack/audition/interaural_model.hpp"
#include "sigtrack/audition/localizer.hpp"
#include "sigtrack/audition/measured_tables.hpp"
#include "sigtrack/audition/rigid_sphere.hpp"
#include "sigtrack/sim/hrir.hpp"

namespace sigtrack::audition {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kFs = 48000;
constexpr double kF0_hz = 150.0;              // a typical voice fundamental (issue 4's example)
constexpr double kStftBin_hz = kFs / 2048.0;  // GCC-PHAT bins: a 2048-point STFT at 48 kHz
const std::vector<double> kTestAzimuths = {-80, -60, -40, -20, 0, 20, 40, 60, 80};

// Complex ear responses of some head at (azimuth, frequency).
using EarPair =
    std::function<std::pair<std::complex<double>, std::complex<double>>(double, double)>;

// Ear responses that realise a model's IPD and IID exactly (the level split evenly).
EarPair from_model(const InterauralModel& m) {
  return [&m](double az, double f) {
    const double half_iid = m.iid_db(az, f) / 40.0;  // |H_L| / |H_R| = 10^(IID / 20)
    return std::pair{std::polar(std::pow(10.0, half_iid), m.ipd_rad(az, f) / 2.0),
                     std::polar(std::pow(10.0, -half_iid), -m.ipd_rad(az, f) / 2.0)};
  };
}

// The bins a localizer sees for a source at `az`, at the given frequencies.
std::vector<InterauralBin> bins_at(const EarPair& ears, double az,
                                   const std::vector<double>& frequencies_hz) {
  std::vector<InterauralBin> out;
  for (double f : frequencies_hz) {
    const auto [hl, hr] = ears(az, f);
    out.push_back({f, hl * std::conj(hr), std::norm(hl), std::norm(hr), 1});
  }
  return out;
}

std::vector<double> harmonics_up_to(double max_hz) {
  std::vector<double> f;
  for (double h = kF0_hz; h <= max_hz + 1e-9; h += kF0_hz) f.push_back(h);
  return f;
}

std::vector<double> stft_bins(double min_hz, double max_hz) {
  std::vector<double> f;
  for (int k = 1; k * kStftBin_hz <= max_hz; ++k) {
    if (k * kStftBin_hz >= min_hz) f.push_back(k * kStftBin_hz);
  }
  return f;
}

LocalizationConfig config_for(LocalizationMethod method) {
  LocalizationConfig cfg;  // the papers' defaults: 5 deg in +-90, IPD < 1.5 kHz, IID 1.5-3 kHz
  cfg.method = method;
  return cfg;
}

struct Errors {
  std::vector<double> abs_deg;
  double mean() const {
    double s = 0;
    for (double e : abs_deg) s += e;
    return s / static_cast<double>(abs_deg.size());
  }
  double max() const {
    double m = 0;
    for (double e : abs_deg) m = std::max(m, e);
    return m;
  }
  std::string list() const {
    std::string s;
    for (double e : abs_deg) s += std::to_string(static_cast<int>(e)) + " ";
    return s;
  }
};

// Localizes a source at each test azimuth; `bins_for(az)` makes its evidence.
Errors run(const Localizer& loc,
           const std::function<std::vector<InterauralBin>(double)>& bins_for) {
  Errors e;
  for (double az : kTestAzimuths) {
    const LocalizationResult r = loc.localize(bins_for(az));
    e.abs_deg.push_back(r.n_best.empty() ? 180.0 : std::abs(r.n_best.front().azimuth_deg - az));
  }
  return e;
}

void report(const std::string& what, const Errors& e) {
  std::printf("%-58s mean %5.2f  max %4.1f deg  [%s]\n", what.c_str(), e.mean(), e.max(),
              e.list().c_str());
  ::testing::Test::RecordProperty(what, std::to_string(e.mean()));
}

// ---- Each model on its own synthetic evidence ------------------------------------------------

struct NamedModel {
  std::string name;
  std::shared_ptr<const InterauralModel> model;
};

std::vector<NamedModel> analytic_models() {
  LocalizationConfig cfg;
  std::vector<NamedModel> out;
  for (auto [kind, name] : {std::pair{HeadModelKind::kEpipolar, "epipolar"},
                            std::pair{HeadModelKind::kFreeField, "free_field"},
                            std::pair{HeadModelKind::kSphere, "sphere"}}) {
    cfg.head.kind = kind;
    out.push_back({name, make_interaural_model(cfg)});
  }
  return out;
}

// Phase noise of 0.1 rad per harmonic (deterministic seed): a clean harmonic at about 20 dB SNR.
constexpr double kPhaseNoise_rad = 0.1;

std::vector<InterauralBin> with_phase_noise(std::vector<InterauralBin> bins, std::mt19937& rng,
                                            double sigma_rad) {
  std::normal_distribution<double> noise(0.0, sigma_rad);
  for (auto& b : bins) b.cross *= std::polar(1.0, noise(rng));
  return bins;
}

TEST(SelfConsistency, EachModelLocalizesItsOwnEvidenceWithin5Degrees) {
  for (const auto& [name, model] : analytic_models()) {
    const EarPair ears = from_model(*model);
    // Exact evidence: the true hypothesis has d = 0 and must come first.
    const PaperLocalizer paper(config_for(LocalizationMethod::kPaper), model);
    const Errors exact =
        run(paper, [&](double az) { return bins_at(ears, az, harmonics_up_to(3000)); });
    EXPECT_EQ(exact.max(), 0.0) << name;
    // With phase noise: within one grid step (5 deg), for the paper and for GCC-PHAT.
    std::mt19937 rng(4);
    const Errors noisy = run(paper, [&](double az) {
      return with_phase_noise(bins_at(ears, az, harmonics_up_to(3000)), rng, kPhaseNoise_rad);
    });
    report("self " + name + ", paper, 0.1 rad noise", noisy);
    EXPECT_LE(noisy.max(), 5.0) << name;
    const GccPhatLocalizer gcc(config_for(LocalizationMethod::kGccPhat), model);
    const Errors g = run(gcc, [&](double az) {
      return with_phase_noise(bins_at(ears, az, stft_bins(90, 3000)), rng, kPhaseNoise_rad);
    });
    report("self " + name + ", GCC-PHAT, 0.1 rad noise", g);
    EXPECT_LE(g.max(), 5.0) << name;
  }
}

TEST(SelfConsistency, IntegratingFramesBeatsSingleFrames) {
  // Twenty frames with 0.6 rad phase noise each: the summed cross-spectra (evidence over the F0
  // track) localize within 5 deg, single frames do worse on average.
  LocalizationConfig cfg = config_for(LocalizationMethod::kPaper);
  cfg.head.kind = HeadModelKind::kSphere;
  const auto model = make_interaural_model(cfg);
  const EarPair ears = from_model(*model);
  const PaperLocalizer loc(cfg, model);
  std::mt19937 rng(7);
  Errors single;
  Errors integrated;
  for (double az : kTestAzimuths) {
    std::vector<HarmonicEvidence> frames;
    for (int i = 0; i < 20; ++i) {
      frames.push_back(
          {kF0_hz, with_phase_noise(bins_at(ears, az, harmonics_up_to(3000)), rng, 0.6)});
      single.abs_deg.push_back(
          std::abs(loc.localize(frames.back()).n_best.front().azimuth_deg - az));
    }
    integrated.abs_deg.push_back(
        std::abs(loc.localize(accumulate_harmonics(frames)).n_best.front().azimuth_deg - az));
  }
  report("sphere, 0.6 rad noise, single frames", single);
  report("sphere, 0.6 rad noise, 20 frames summed", integrated);
  EXPECT_LE(integrated.max(), 5.0);
  EXPECT_LT(integrated.mean(), single.mean());
}

// ---- Crossed head models -----------------------------------------------------------------------

constexpr const char* kKemar = "/usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa";

// KEMAR's ear responses at exactly frequency f: the DTFT of the measured HRIR pair (direct sum,
// not the FFT path the SOFA table uses), from sim/audio's reader.
EarPair kemar_ears(const sim::SofaHrirSet& set) {
  // The evidence asks for one azimuth at many frequencies in a row: keep the last HRIR pair.
  auto last = std::make_shared<std::pair<double, sim::HrirPair>>(std::nan(""), sim::HrirPair{});
  return [&set, last](double az, double f) {
    if (last->first != az) *last = {az, set.hrir(az, 0.0)};
    const sim::HrirPair& h = last->second;
    auto dtft = [f](const std::vector<float>& ir) {
      std::complex<double> sum = 0.0;
      for (std::size_t n = 0; n < ir.size(); ++n) {
        sum += static_cast<double>(ir[n]) *
               std::polar(1.0, -2.0 * kPi * f * static_cast<double>(n) / kFs);
      }
      return sum;
    };
    return std::pair{dtft(h.left), dtft(h.right)};
  };
}

EarPair sphere_ears() {
  const SphereHead head{0.09, 343.0, 0.0};  // the series itself, not the table
  return [head](double az, double f) { return std::pair{head.left(az, f), head.right(az, f)}; };
}

class Crossed : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kKemar))
        << kKemar << " is missing: install the Debian package libmysofa1 (scripts/setup.sh)";
  }
};

TEST_F(Crossed, KemarEvidenceLocalizedWithTheSphere) {
  const sim::SofaHrirSet kemar(kKemar, kFs);
  const EarPair ears = kemar_ears(kemar);
  LocalizationConfig cfg = config_for(LocalizationMethod::kPaper);
  cfg.head.kind = HeadModelKind::kSphere;  // 9 cm sphere (DATA.md's fit to KEMAR's delays)
  const auto sphere = make_interaural_model(cfg);
  const PaperLocalizer paper(cfg, sphere);
  const Errors p = run(paper, [&](double az) { return bins_at(ears, az, harmonics_up_to(3000)); });
  report("KEMAR evidence, sphere model, paper", p);
  const GccPhatLocalizer gcc(config_for(LocalizationMethod::kGccPhat), sphere);
  const Errors g = run(gcc, [&](double az) { return bins_at(ears, az, stft_bins(90, 3000)); });
  report("KEMAR evidence, sphere model, GCC-PHAT", g);
  // Bounds: KEMAR's low-frequency ITD differs from a 9 cm sphere's by up to ~10 % at 60-90 deg
  // (pinnae, torso, ears behind the centre), and near 90 deg the ITD curve is flat (a 10 %
  // delay error is a 15-20 deg angle error there). Mean within 5 deg, every source within 15.
  EXPECT_LE(p.mean(), 5.0);
  EXPECT_LE(p.max(), 15.0);
  EXPECT_LE(g.mean(), 5.0);
  EXPECT_LE(g.max(), 15.0);
}

TEST_F(Crossed, KemarEvidenceWithThePapersEpipolarGeometry) {
  // The papers' r(theta + sin theta) under-predicts the low-frequency delay of a real head by up
  // to 1.5 x (Kuhn 1977), so on KEMAR's harmonics below 1.5 kHz it places lateral sources too
  // far out. It must do worse than the frequency-dependent sphere on the same evidence.
  const sim::SofaHrirSet kemar(kKemar, kFs);
  const EarPair ears = kemar_ears(kemar);
  LocalizationConfig cfg = config_for(LocalizationMethod::kPaper);
  cfg.head.kind = HeadModelKind::kEpipolar;
  const PaperLocalizer epipolar(cfg, make_interaural_model(cfg));
  const Errors e =
      run(epipolar, [&](double az) { return bins_at(ears, az, harmonics_up_to(3000)); });
  report("KEMAR evidence, epipolar model, paper", e);
  const GccPhatLocalizer gcc(config_for(LocalizationMethod::kGccPhat), make_interaural_model(cfg));
  const Errors g = run(gcc, [&](double az) { return bins_at(ears, az, stft_bins(90, 3000)); });
  report("KEMAR evidence, epipolar model, GCC-PHAT", g);
  cfg.head.kind = HeadModelKind::kSphere;
  const PaperLocalizer sphere(cfg, make_interaural_model(cfg));
  const Errors s = run(sphere, [&](double az) { return bins_at(ears, az, harmonics_up_to(3000)); });
  EXPECT_GT(e.mean(), s.mean());
}

TEST_F(Crossed, SphereEvidenceLocalizedWithTheKemarTable) {
  LocalizationConfig cfg = config_for(LocalizationMethod::kPaper);
  cfg.head.kind = HeadModelKind::kSofa;
  cfg.head.sofa_path = kKemar;
  const auto kemar = make_interaural_model(cfg);
  const EarPair ears = sphere_ears();
  const PaperLocalizer paper(cfg, kemar);
  const Errors p = run(paper, [&](double az) { return bins_at(ears, az, harmonics_up_to(3000)); });
  report("sphere evidence, KEMAR model, paper", p);
  const GccPhatLocalizer gcc(config_for(LocalizationMethod::kGccPhat), kemar);
  const Errors g = run(gcc, [&](double az) { return bins_at(ears, az, stft_bins(90, 3000)); });
  report("sphere evidence, KEMAR model, GCC-PHAT", g);
  // Same mismatch seen from the other side: same bounds.
  EXPECT_LE(p.mean(), 5.0);
  EXPECT_LE(p.max(), 15.0);
  EXPECT_LE(g.mean(), 5.0);
  EXPECT_LE(g.max(), 15.0);
}

TEST_F(Crossed, IidBeliefPicksTheSideOfLateralSources) {
  // Front and back are not resolvable with two ears (hypotheses span +-90 only), but the side
  // is: for every source beyond the +-30 deg centre band, Table 1 gives its side 0.65.
  const sim::SofaHrirSet kemar_set(kKemar, kFs);
  const LocalizationConfig cfg = config_for(LocalizationMethod::kPaper);
  const PaperLocalizer loc(cfg, make_interaural_model(cfg));
  for (const auto& [name, ears] : {std::pair{std::string("KEMAR"), kemar_ears(kemar_set)},
                                   std::pair{std::string("sphere"), sphere_ears()}}) {
    for (double az : {-80.0, -60.0, -40.0, 40.0, 60.0, 80.0}) {
      const PaperScores s = loc.score(bins_at(ears, az, harmonics_up_to(3000)));
      EXPECT_EQ(s.iid_bins, 11) << name;  // 1500, 1650, ..., 3000 Hz
      EXPECT_EQ(s.iid_sum_db > 0.0, az > 0.0) << name << " az " << az << " I " << s.iid_sum_db;
      for (std::size_t i = 0; i < s.azimuths_deg.size(); ++i) {
        const double h = s.azimuths_deg[i];
        if (std::abs(h) <= cfg.iid.centre_half_width_deg) continue;
        EXPECT_EQ(s.bf_iid[i], (h > 0) == (az > 0) ? 0.65 : 0.35) << name << " az " << az;
      }
    }
  }
}

}  // namespace
}  // namespace sigtrack::audition
