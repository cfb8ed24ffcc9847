#include "sigtrack/speaker/identifier.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace sigtrack::speaker {

namespace {

const DiagonalGmm& require_ubm(const SpeakerDatabase& db) {
  if (!db.ubm)
    throw std::invalid_argument(
        "the speaker database has no background model (run `sig-speaker train-ubm` first)");
  return *db.ubm;
}

std::vector<Eigen::MatrixXf> speaker_means(const SpeakerDatabase& db) {
  std::vector<Eigen::MatrixXf> out;
  for (const auto& s : db.speakers) out.push_back(s.means);
  return out;
}

}  // namespace

SpeakerIdentifier::SpeakerIdentifier(const SpeakerDatabase& db, const IdentificationConfig& config)
    : config_(config), scorer_(require_ubm(db), speaker_means(db), config.top_c) {
  for (const auto& s : db.speakers) names_.push_back(s.name);
}

Eigen::VectorXd SpeakerIdentifier::llr_per_frame(const FeatureMatrix& window) const {
  if (window.rows() == 0) return Eigen::VectorXd::Zero(static_cast<Eigen::Index>(names_.size()));
  return scorer_.llr_sums(window) / static_cast<double>(window.rows());
}

Identification SpeakerIdentifier::identify(const FeatureMatrix& window) const {
  Identification out;
  out.frames = static_cast<std::size_t>(window.rows());
  const Eigen::VectorXd llr = llr_per_frame(window);
  const auto n = static_cast<std::size_t>(llr.size());
  const double frames = static_cast<double>(window.rows());
  // Hypotheses 0..n-1: the speakers; n: unknown.
  std::vector<double> logit(n + 1);
  for (std::size_t i = 0; i < n; ++i)
    logit[i] = config_.posterior_scale * frames * llr(static_cast<Eigen::Index>(i));
  logit[n] = config_.posterior_scale * frames * config_.unknown_llr_threshold;
  const double mx = *std::max_element(logit.begin(), logit.end());
  double sum = 0.0;
  for (const double l : logit) sum += std::exp(l - mx);
  std::vector<std::size_t> order(n + 1);
  std::iota(order.begin(), order.end(), 0);
  // Unknown sorts after a speaker of the same score (a tie is not a rejection).
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return logit[a] > logit[b]; });
  for (const auto i : order) {
    if (static_cast<int>(out.n_best.size()) >= config_.n_best) break;
    SpeakerHypothesis h;
    h.name = i == n ? std::string(kUnknownSpeaker) : names_[i];
    h.probability = std::exp(logit[i] - mx) / sum;
    h.llr_per_frame = i == n ? config_.unknown_llr_threshold : llr(static_cast<Eigen::Index>(i));
    out.n_best.push_back(std::move(h));
  }
  out.unknown = order.front() == n;
  for (const auto i : order) {
    if (i != n) {
      out.best_enrolled = static_cast<int>(i);
      break;
    }
  }
  return out;
}

}  // namespace sigtrack::speaker
