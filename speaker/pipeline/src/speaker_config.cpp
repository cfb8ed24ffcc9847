#include "sigtrack/speaker/speaker_config.hpp"

namespace sigtrack::speaker {

std::string feature_signature(const SpeechFeatureConfig& f) {
  return describe(f.mfcc) + "; " + describe(f.normalisation) +
         (f.normalisation_window_ms > 0.0 && f.normalisation != Normalisation::kNone
              ? " over " + std::to_string(static_cast<long>(f.normalisation_window_ms)) +
                    " ms of speech"
              : std::string());
}

namespace {

// A `[min, max]` pair within [lo, hi].
void read_range(const config::Section& s, const std::string& key, double& min, double& max,
                double lo, double hi) {
  if (!s.has(key)) return;
  const auto v = s.get<std::vector<double>>(key, {});
  if (v.size() != 2) throw s.error(key, "expected [min, max]");
  for (std::size_t i = 0; i < 2; ++i)
    if (!(v[i] >= lo && v[i] <= hi))
      throw s.error_at_element(
          key, i, "expected a value in " + std::to_string(lo) + " .. " + std::to_string(hi));
  if (v[0] > v[1]) throw s.error(key, "expected min <= max");
  min = v[0];
  max = v[1];
}

}  // namespace

SpeakerConfig load_speaker_config(const config::Section& s, double cycle_ms) {
  SpeakerConfig c;
  c.sample_rate_hz = s.get_in_range<int>("sample_rate_hz", c.sample_rate_hz, 8000, 192000);
  auto& em = c.background.em;
  em.components = s.get_in_range<int>("gmm_components", em.components, 1, 4096);
  c.identification.n_best = s.get_in_range<int>("n_best_speakers", c.identification.n_best, 1, 100);

  if (const auto f = s.optional_section("features")) {
    c.features.mfcc = load_mfcc_config(*f);
    c.features.normalisation = load_normalisation(*f);
    c.features.normalisation_window_ms = f->get_in_range<double>(
        "normalisation_window_ms", c.features.normalisation_window_ms, 0.0, 3'600'000.0);
  }
  if (const auto v = s.optional_section("vad")) c.features.vad = load_vad_config(*v);
  if (c.features.vad.method == VadConfig::Method::kWebRtc) {
    const int r = c.features.mfcc.sample_rate_hz;
    if (r != 8000 && r != 16000 && r != 32000 && r != 48000)
      throw(s.optional_section("features") ? s.section("features") : s)
          .error("sample_rate_hz",
                 "the webrtc voice detector runs at the feature rate and takes "
                 "8000, 16000, 32000 or 48000 Hz (or use vad.method: energy)");
  }
  if (const auto b = s.optional_section("background_model")) {
    em.iterations = b->get_in_range<int>("em_iterations", em.iterations, 1, 1000);
    em.split_iterations = b->get_in_range<int>("split_iterations", em.split_iterations, 0, 100);
    em.tolerance = b->get_in_range<double>("tolerance", em.tolerance, 0.0, 10.0);
    em.variance_floor = b->get_in_range<double>("variance_floor", em.variance_floor, 1e-6, 1.0);
    em.split_offset = b->get_in_range<double>("split_offset", em.split_offset, 0.01, 2.0);
    c.background.max_frames =
        b->get_in_range<int>("max_frames", c.background.max_frames, 100, 10'000'000);
  }
  if (const auto e = s.optional_section("enrolment")) {
    c.enrolment.map.relevance_factor =
        e->get_in_range<double>("relevance_factor", c.enrolment.map.relevance_factor, 0.0, 1e6);
    c.enrolment.min_speech_s =
        e->get_in_range<double>("min_speech_s", c.enrolment.min_speech_s, 0.1, 36'000.0);
    if (const auto a = e->optional_section("augmentation")) {
      auto& g = c.enrolment.augmentation;
      g.copies = a->get_in_range<int>("copies", g.copies, 0, 100);
      g.share = a->get_in_range<double>("share", g.share, 0.0, 1.0);
      g.condition_s = a->get_in_range<double>("condition_s", g.condition_s, 1.0, 36'000.0);
      read_range(*a, "rt60_s", g.rt60_min_s, g.rt60_max_s, 0.0, 10.0);
      read_range(*a, "direct_to_reverberant_db", g.direct_to_reverberant_min_db,
                 g.direct_to_reverberant_max_db, -60.0, 60.0);
      read_range(*a, "snr_db", g.snr_min_db, g.snr_max_db, -20.0, 100.0);
    }
  }
  auto& id = c.identification;
  if (cycle_ms > 0.0) id.cycle_ms = cycle_ms;
  if (const auto i = s.optional_section("identification")) {
    id.top_c = i->get_in_range<int>("top_c", id.top_c, 0, 4096);
    id.unknown_llr_threshold =
        i->get_in_range<double>("unknown_llr_threshold", id.unknown_llr_threshold, -100.0, 100.0);
    id.posterior_scale = i->get_in_range<double>("posterior_scale", id.posterior_scale, 1e-6, 10.0);
    id.window_ms = i->get_in_range<double>("window_ms", id.window_ms, 10.0, 600'000.0);
    id.min_voiced_ms = i->get_in_range<double>("min_voiced_ms", id.min_voiced_ms, 10.0, 600'000.0);
    id.reset_after_silence_ms = i->get_in_range<double>(
        "reset_after_silence_ms", id.reset_after_silence_ms, 0.0, 3'600'000.0);
    if (id.min_voiced_ms > id.window_ms)
      throw i->error("min_voiced_ms", "must not exceed window_ms");
  }
  return c;
}

}  // namespace sigtrack::speaker
