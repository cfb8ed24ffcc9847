#include "sigtrack/audition/localizer.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "interaural_util.hpp"

namespace sigtrack::audition {
namespace {

// Azimuths closer than this (degrees) to the centre band's edge count as inside it: the grid
// values are sums of decimal steps.
constexpr double kAzimuthEpsilon_deg = 1e-9;
// Distances whose spread is below this fraction of their mean do not vary: rounding noise, not
// evidence (a numerical guard, not a parameter of the method).
constexpr double kRelativeSpreadFloor = 1e-12;

// Boost.Math evaluates double functions in long double by default (x87, slow); double precision
// is all Eq. (2) needs. About 3 x faster per localization.
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;

void check_model(const std::shared_ptr<const InterauralModel>& model, const char* who) {
  if (model == nullptr) throw std::invalid_argument(std::string(who) + ": no head model");
}

// The first `count` hypotheses in the order `better(a, b)`.
template <class Better>
std::vector<std::size_t> ranked(std::size_t size, int count, Better better) {
  std::vector<std::size_t> order(size);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto keep = std::min(size, static_cast<std::size_t>(std::max(count, 0)));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                    better);
  order.resize(keep);
  return order;
}

}  // namespace

std::vector<double> ipd_distances(std::span<const InterauralBin> bins, const InterauralModel& model,
                                  std::span<const double> azimuths_deg, double ipd_max_hz,
                                  IpdWeighting weighting, int* used) {
  std::vector<double> d(azimuths_deg.size(), 0.0);
  std::vector<double> ipd(azimuths_deg.size());  // the model at one bin's frequency
  double weight_sum = 0.0;
  int n = 0;
  for (const InterauralBin& bin : bins) {
    const double f = bin.frequency_hz;
    const double magnitude = std::abs(bin.cross);
    if (!(f > 0.0) || !(f < ipd_max_hz) || !(magnitude > 0.0)) continue;
    // Eq. (1) averages over the harmonics (1/n); ours may weight each by its energy.
    const double w = weighting == IpdWeighting::kEqual ? 1.0 : magnitude;
    const double p_s = std::arg(bin.cross);
    model.at_frequency(f, azimuths_deg, ipd, {});
    for (std::size_t i = 0; i < azimuths_deg.size(); ++i) {
      // The difference of two phases is only known modulo 2 pi: take the nearest branch.
      const double e = wrap_rad(ipd[i] - p_s);
      d[i] += w * e * e / f;
    }
    weight_sum += w;
    ++n;
  }
  if (weight_sum > 0.0) {
    for (double& v : d) v /= weight_sum;
  }
  if (used != nullptr) *used = n;
  return d;
}

IpdBelief ipd_belief(std::span<const double> distances, IpdBeliefSpread spread) {
  const std::size_t n = distances.size();
  IpdBelief out{std::vector<double>(n, 0.5), std::vector<double>(n, 0.5)};
  if (n < 2) return out;
  const double m =
      std::accumulate(distances.begin(), distances.end(), 0.0) / static_cast<double>(n);
  double s = 0.0;  // "the variance of d(theta)": over the n hypotheses (population variance)
  for (double d : distances) s += (d - m) * (d - m);
  s /= static_cast<double>(n);
  const double denominator = spread == IpdBeliefSpread::kStandardError
                                 ? std::sqrt(s / static_cast<double>(n))
                                 : std::sqrt(s);
  if (!(denominator > kRelativeSpreadFloor * std::abs(m))) return out;
  const boost::math::normal_distribution<double, DoublePolicy> standard_normal(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = (distances[i] - m) / denominator;
    // Eq. (2) as printed integrates up to z, which gives the highest belief to the LARGEST
    // distance; a belief in a hypothesis must fall with its distance, so BF_IPD = 1 - Phi(z).
    out.belief[i] = boost::math::cdf(boost::math::complement(standard_normal, z));
    out.doubt[i] = boost::math::cdf(standard_normal, z);
  }
  return out;
}

double iid_sum_db(std::span<const InterauralBin> bins, double min_hz, double max_hz, int* used) {
  double sum = 0.0;
  int n = 0;
  for (const InterauralBin& bin : bins) {
    if (bin.frequency_hz < min_hz || bin.frequency_hz > max_hz) continue;
    if (!(bin.power_left > 0.0) || !(bin.power_right > 0.0)) continue;
    sum += 10.0 * std::log10(bin.power_left / bin.power_right);
    ++n;
  }
  if (used != nullptr) *used = n;
  return sum;
}

std::vector<double> iid_belief(std::span<const double> azimuths_deg, double iid_sum_db,
                               bool have_iid, const IidBeliefConfig& config) {
  std::vector<double> out(azimuths_deg.size(), config.belief_centre);
  if (!have_iid) return out;
  // "If the value of I is non-negative, the direction is decided as left."
  const bool left_louder = iid_sum_db >= 0.0;
  for (std::size_t i = 0; i < azimuths_deg.size(); ++i) {
    const double az = azimuths_deg[i];
    if (std::abs(az) <= config.centre_half_width_deg + kAzimuthEpsilon_deg) continue;
    const bool on_left = az > 0.0;
    out[i] = on_left == left_louder ? config.belief_louder_side : config.belief_quieter_side;
  }
  return out;
}

PaperLocalizer::PaperLocalizer(const LocalizationConfig& config,
                               std::shared_ptr<const InterauralModel> model)
    : config_(config), model_(std::move(model)), azimuths_(config.azimuth.azimuths_deg()) {
  check_model(model_, "PaperLocalizer");
}

PaperScores PaperLocalizer::score(std::span<const InterauralBin> bins) const {
  PaperScores s;
  s.azimuths_deg = azimuths_;
  s.distance = ipd_distances(bins, *model_, azimuths_, config_.ipd_max_hz, config_.ipd_weighting,
                             &s.ipd_bins);
  IpdBelief ipd = ipd_belief(s.distance, config_.ipd_belief_spread);
  s.bf_ipd = std::move(ipd.belief);
  s.iid_sum_db = iid_sum_db(bins, config_.iid.min_hz, config_.iid.max_hz, &s.iid_bins);
  s.bf_iid = iid_belief(azimuths_, s.iid_sum_db, s.iid_bins > 0, config_.iid);
  s.combined.resize(azimuths_.size());
  s.doubt.resize(azimuths_.size());
  for (std::size_t i = 0; i < azimuths_.size(); ++i) {
    s.combined[i] = dempster_shafer(s.bf_ipd[i], s.bf_iid[i]);  // Eq. (3)
    s.doubt[i] = ipd.doubt[i] * (1.0 - s.bf_iid[i]);
  }
  return s;
}

LocalizationResult PaperLocalizer::localize(std::span<const InterauralBin> bins) const {
  const PaperScores s = score(bins);
  LocalizationResult r;
  r.ipd_bins = s.ipd_bins;
  r.iid_bins = s.iid_bins;
  r.iid_sum_db = s.iid_sum_db;
  const auto order =
      ranked(azimuths_.size(), config_.n_best_directions, [&](std::size_t a, std::size_t b) {
        if (s.doubt[a] != s.doubt[b]) return s.doubt[a] < s.doubt[b];
        if (s.distance[a] != s.distance[b]) {
          return s.distance[a] < s.distance[b];
        }
        return std::abs(azimuths_[a]) < std::abs(azimuths_[b]);
      });
  for (std::size_t i : order) r.n_best.push_back({azimuths_[i], s.combined[i]});
  return r;
}

GccPhatLocalizer::GccPhatLocalizer(const LocalizationConfig& config,
                                   std::shared_ptr<const InterauralModel> model)
    : config_(config), model_(std::move(model)), azimuths_(config.azimuth.azimuths_deg()) {
  check_model(model_, "GccPhatLocalizer");
}

std::vector<double> GccPhatLocalizer::steered_response(std::span<const InterauralBin> bins,
                                                       int* used) const {
  std::vector<double> score(azimuths_.size(), 0.0);
  std::vector<double> ipd(azimuths_.size());  // the model at one bin's frequency
  int n = 0;
  for (const InterauralBin& bin : bins) {
    const double f = bin.frequency_hz;
    if (f < config_.gcc_phat_min_hz || f > config_.gcc_phat_max_hz) continue;
    if (!(std::abs(bin.cross) > 0.0)) continue;
    // The phase transform keeps only the phase: Re(C/|C| e^{-j ipd}) = cos(arg C - ipd).
    const double phase = std::arg(bin.cross);
    model_->at_frequency(f, azimuths_, ipd, {});
    for (std::size_t i = 0; i < azimuths_.size(); ++i) score[i] += std::cos(phase - ipd[i]);
    ++n;
  }
  if (n > 0) {
    for (double& v : score) v /= n;
  }
  if (used != nullptr) *used = n;
  return score;
}

GccPhatLocalizer::FixedBins GccPhatLocalizer::fixed_bins(std::vector<double> frequencies_hz) const {
  FixedBins t;
  t.frequencies_hz = std::move(frequencies_hz);
  const std::size_t na = azimuths_.size();
  t.cos_ipd.resize(t.frequencies_hz.size() * na);
  t.sin_ipd.resize(t.frequencies_hz.size() * na);
  std::vector<double> ipd(na);
  for (std::size_t k = 0; k < t.frequencies_hz.size(); ++k) {
    model_->at_frequency(t.frequencies_hz[k], azimuths_, ipd, {});
    for (std::size_t i = 0; i < na; ++i) {
      t.cos_ipd[k * na + i] = std::cos(ipd[i]);
      t.sin_ipd[k * na + i] = std::sin(ipd[i]);
    }
  }
  return t;
}

std::vector<double> GccPhatLocalizer::steered_response(const FixedBins& table,
                                                       std::span<const InterauralBin> bins) const {
  if (bins.size() != table.frequencies_hz.size())
    throw std::invalid_argument("GccPhatLocalizer: bins do not match the fixed-bin table");
  const std::size_t na = azimuths_.size();
  const std::size_t nb = bins.size();
  // cos(arg C - ipd) = (Re C cos ipd + Im C sin ipd) / |C|: per azimuth, two dot products over
  // the bins (an absent bin weighs 0), i.e. the tables' transposes times the bins' unit phases.
  Eigen::VectorXd unit_re = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nb));
  Eigen::VectorXd unit_im = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nb));
  int n = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double f = table.frequencies_hz[k];
    if (f < config_.gcc_phat_min_hz || f > config_.gcc_phat_max_hz) continue;
    // sqrt(norm): hypot's care for overflow costs a tenth of the sweep, and an audio
    // cross-spectrum is far from double's range.
    const double magnitude = std::sqrt(std::norm(bins[k].cross));
    if (!(magnitude > 0.0)) continue;
    unit_re[static_cast<Eigen::Index>(k)] = bins[k].cross.real() / magnitude;
    unit_im[static_cast<Eigen::Index>(k)] = bins[k].cross.imag() / magnitude;
    ++n;
  }
  std::vector<double> score(na, 0.0);
  if (n == 0) return score;
  using Table = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto rows = static_cast<Eigen::Index>(nb);
  const auto cols = static_cast<Eigen::Index>(na);
  const Eigen::Map<const Table> cos_ipd(table.cos_ipd.data(), rows, cols);
  const Eigen::Map<const Table> sin_ipd(table.sin_ipd.data(), rows, cols);
  Eigen::Map<Eigen::VectorXd> out(score.data(), cols);
  out.noalias() = cos_ipd.transpose() * unit_re;
  out.noalias() += sin_ipd.transpose() * unit_im;
  out /= static_cast<double>(n);
  return score;
}

LocalizationResult GccPhatLocalizer::localize(std::span<const InterauralBin> bins) const {
  LocalizationResult r;
  const std::vector<double> score = steered_response(bins, &r.ipd_bins);
  r.iid_sum_db = iid_sum_db(bins, config_.iid.min_hz, config_.iid.max_hz, &r.iid_bins);
  const auto order =
      ranked(azimuths_.size(), config_.n_best_directions, [&](std::size_t a, std::size_t b) {
        if (score[a] != score[b]) return score[a] > score[b];
        return std::abs(azimuths_[a]) < std::abs(azimuths_[b]);
      });
  for (std::size_t i : order) r.n_best.push_back({azimuths_[i], std::max(0.0, score[i])});
  return r;
}

double interaural_coherence(const InterauralBin& bin) {
  const double p = bin.power_left * bin.power_right;
  if (!(p > 0.0)) return 0.0;
  return std::min(1.0, std::abs(bin.cross) / std::sqrt(p));
}

HarmonicSrpLocalizer::HarmonicSrpLocalizer(const LocalizationConfig& config,
                                           std::shared_ptr<const InterauralModel> model)
    : config_(config), model_(std::move(model)), azimuths_(config.azimuth.azimuths_deg()) {
  check_model(model_, "HarmonicSrpLocalizer");
}

std::vector<double> HarmonicSrpLocalizer::steered_response(std::span<const InterauralBin> bins,
                                                           int* used) const {
  const HarmonicSrpConfig& c = config_.harmonic_srp;
  const std::size_t na = azimuths_.size();
  std::vector<double> score(na, 0.0);
  std::vector<double> ipd(na), iid(na);  // the model at one bin's frequency
  double weight_sum = 0.0;
  int n = 0;
  for (const InterauralBin& bin : bins) {
    const double f = bin.frequency_hz;
    const double cross = std::abs(bin.cross);
    if (f < c.min_hz || f > c.max_hz || !(cross > 0.0)) continue;
    const double w = c.weighting == SrpWeighting::kEqual
                         ? 1.0
                         : std::pow(interaural_coherence(bin), c.coherence_exponent);
    if (!(w > 0.0)) continue;
    const double phase = std::arg(bin.cross);
    const double trace = bin.power_left + bin.power_right;
    model_->at_frequency(f, azimuths_, ipd, iid);
    for (std::size_t i = 0; i < na; ++i) {
      if (c.interaural_level && trace > 0.0) {
        score[i] +=
            w * steered_power(bin.power_left, bin.power_right, cross, phase, ipd[i], iid[i]);
      } else {
        score[i] += w * std::cos(phase - ipd[i]);
      }
    }
    weight_sum += w;
    ++n;
  }
  if (weight_sum > 0.0) {
    for (double& v : score) v /= weight_sum;
  }
  if (used != nullptr) *used = n;
  return score;
}

LocalizationResult HarmonicSrpLocalizer::localize(std::span<const InterauralBin> bins) const {
  return localize_mixed(bins, {}, 0.0);
}

LocalizationResult HarmonicSrpLocalizer::localize_mixed(std::span<const InterauralBin> bins,
                                                        std::span<const double> other_response,
                                                        double weight) const {
  LocalizationResult r;
  std::vector<double> score = steered_response(bins, &r.ipd_bins);
  if (weight > 0.0 && other_response.size() == score.size()) {
    for (std::size_t i = 0; i < score.size(); ++i)
      score[i] = (score[i] + weight * other_response[i]) / (1.0 + weight);
  }
  r.iid_sum_db = iid_sum_db(bins, config_.iid.min_hz, config_.iid.max_hz, &r.iid_bins);
  const auto order =
      ranked(azimuths_.size(), config_.n_best_directions, [&](std::size_t a, std::size_t b) {
        if (score[a] != score[b]) return score[a] > score[b];
        return std::abs(azimuths_[a]) < std::abs(azimuths_[b]);
      });
  for (std::size_t i : order) r.n_best.push_back({azimuths_[i], std::clamp(score[i], 0.0, 1.0)});
  return r;
}

std::unique_ptr<Localizer> make_localizer(const LocalizationConfig& config,
                                          std::shared_ptr<const InterauralModel> model) {
  if (model == nullptr) model = make_interaural_model(config);
  if (config.method == LocalizationMethod::kGccPhat) {
    return std::make_unique<GccPhatLocalizer>(config, std::move(model));
  }
  if (config.method == LocalizationMethod::kHarmonicSrp) {
    return std::make_unique<HarmonicSrpLocalizer>(config, std::move(model));
  }
  return std::make_unique<PaperLocalizer>(config, std::move(model));
}

void accumulate(InterauralBin& sum, const InterauralBin& frame) {
  const double w_sum = sum.power_left + sum.power_right;
  const double w_frame = frame.power_left + frame.power_right;
  if (sum.frames == 0 || !(w_sum + w_frame > 0.0)) {
    sum.frequency_hz =
        sum.frames == 0 ? frame.frequency_hz
                        : (sum.frequency_hz * sum.frames + frame.frequency_hz) / (sum.frames + 1);
  } else {
    sum.frequency_hz =
        (sum.frequency_hz * w_sum + frame.frequency_hz * w_frame) / (w_sum + w_frame);
  }
  sum.cross += frame.cross;
  sum.power_left += frame.power_left;
  sum.power_right += frame.power_right;
  sum.frames += std::max(frame.frames, 1);
}

HarmonicEvidence accumulate_harmonics(std::span<const HarmonicEvidence> frames) {
  HarmonicEvidence out;
  std::map<long, InterauralBin> by_number;
  int counted = 0;
  for (const HarmonicEvidence& frame : frames) {
    if (!(frame.f0_hz > 0.0)) continue;
    out.f0_hz += frame.f0_hz;
    ++counted;
    for (const InterauralBin& bin : frame.harmonics) {
      const long number = std::lround(bin.frequency_hz / frame.f0_hz);
      if (number < 1) continue;
      accumulate(by_number[number], bin);
    }
  }
  if (counted > 0) out.f0_hz /= counted;
  for (const auto& [number, bin] : by_number) out.harmonics.push_back(bin);
  return out;
}

}  // namespace sigtrack::audition
