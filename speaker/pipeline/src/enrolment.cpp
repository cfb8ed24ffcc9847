#include "sigtrack/speaker/enrolment.hpp"

#include <fmt/format.h>

namespace sigtrack::speaker {

FeatureMatrix pool_frames(const std::vector<FeatureMatrix>& recordings) {
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;
  for (const auto& r : recordings) {
    if (r.rows() == 0) continue;
    if (cols != 0 && r.cols() != cols)
      throw std::invalid_argument("recordings with different feature sizes");
    cols = r.cols();
    rows += r.rows();
  }
  FeatureMatrix out(rows, cols);
  Eigen::Index at = 0;
  for (const auto& r : recordings) {
    if (r.rows() == 0) continue;
    out.middleRows(at, r.rows()) = r;
    at += r.rows();
  }
  return out;
}

FeatureMatrix subsample_frames(const FeatureMatrix& x, int max_frames) {
  if (max_frames <= 0 || x.rows() <= max_frames) return x;
  FeatureMatrix out(max_frames, x.cols());
  for (Eigen::Index i = 0; i < max_frames; ++i) out.row(i) = x.row(i * x.rows() / max_frames);
  return out;
}

DiagonalGmm train_background_model(const std::vector<FeatureMatrix>& recordings,
                                   const BackgroundModelConfig& config, double hop_s,
                                   EmReport* report) {
  const FeatureMatrix pooled = pool_frames(recordings);
  const int m = config.em.components;
  const auto dims = pooled.cols() > 0 ? pooled.cols() : 1;
  const double need_frames = 2.0 * m * (2.0 * static_cast<double>(dims) + 1.0);
  if (static_cast<double>(pooled.rows()) < need_frames)
    throw NotEnoughSpeech(
        fmt::format("too little speech for a background model of {} Gaussians: {:.1f} s voiced, "
                    "{:.1f} s needed",
                    m, static_cast<double>(pooled.rows()) * hop_s, need_frames * hop_s),
        static_cast<double>(pooled.rows()) * hop_s, need_frames * hop_s);
  return train_gmm(subsample_frames(pooled, config.max_frames), config.em, report);
}

EnrolledSpeaker enrol_speaker(std::string name, const DiagonalGmm& ubm,
                              const std::vector<FeatureMatrix>& recordings,
                              const EnrolmentConfig& config, double hop_s, double speech_s) {
  const FeatureMatrix pooled = pool_frames(recordings);
  if (speech_s < 0.0) speech_s = static_cast<double>(pooled.rows()) * hop_s;
  if (speech_s < config.min_speech_s)
    throw NotEnoughSpeech(
        fmt::format("too little speech to enrol '{}': {:.1f} s of voiced speech, {:.1f} s needed "
                    "(speaker.enrolment.min_speech_s)",
                    name, speech_s, config.min_speech_s),
        speech_s, config.min_speech_s);
  if (pooled.cols() != ubm.dims())
    throw std::invalid_argument(fmt::format(
        "features have {} coefficients, the background model {}", pooled.cols(), ubm.dims()));
  EnrolledSpeaker s;
  s.name = std::move(name);
  s.means = map_adapt_means(ubm, pooled, config.map);
  s.speech_s = speech_s;
  return s;
}

}  // namespace sigtrack::speaker
