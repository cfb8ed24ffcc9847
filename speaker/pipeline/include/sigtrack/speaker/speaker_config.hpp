#pragma once
// The Speaker module's settings: the `speaker` section of config/speaker.yaml, every number with
// where it comes from (paper 2 §3.3 and Table 2; Reynolds et al. 2000; ours).
#include <cstdint>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/speaker/gmm.hpp"
#include "sigtrack/speaker/mfcc.hpp"
#include "sigtrack/speaker/vad.hpp"

namespace sigtrack::speaker {

struct SpeechFeatureConfig {
  MfccConfig mfcc;
  VadConfig vad;
  Normalisation normalisation = Normalisation::kMean;
  // The span the normalisation statistics come from. 0: the decision window itself (and each
  // recording at enrolment). > 0: the last this many ms of voiced speech of the stream (at
  // enrolment: all of a speaker's material), so a short window is not stripped of what its
  // own mean holds of the talker.
  double normalisation_window_ms = 0.0;
};

// What a speaker database must have been made with to be scored with these features (the
// VAD is not part of it: it picks frames, it does not change them).
std::string feature_signature(const SpeechFeatureConfig& features);

struct BackgroundModelConfig {
  EmConfig em;             // em.components = speaker.gmm_components (M, paper 2 Eq. (7))
  int max_frames = 20000;  // ours: EM on at most this many frames, taken evenly
};

struct EnrolmentConfig {
  MapConfig map;               // relevance factor 16 (Reynolds 2000)
  double min_speech_s = 30.0;  // ours: less voiced speech than this is refused
  // Multi-condition training (ours): the background model and every speaker are trained on
  // each recording clean and with white noise at these SNRs (SpeechFeatureExtractor::training).
  std::vector<double> noise_snr_db;
};

struct IdentificationConfig {
  int n_best = 5;  // paper 2 §3.3: "a list of 5-best speakers"
  int top_c = 5;   // Reynolds 2000: the 5 best background components per frame
  // A window whose best speaker's mean per-frame log-likelihood ratio against the background
  // model is below this is "unknown" (open set).
  double unknown_llr_threshold = 0.0;
  // Reliability: softmax of posterior_scale x (summed LLR) over the speakers and "unknown".
  // Frames overlap (25 ms every 10 ms) and deltas span 50 ms, so summed frame log-likelihoods
  // overstate the evidence; the scale makes the posterior honest (ours).
  double posterior_scale = 0.1;
  double cycle_ms = 200.0;       // paper 2, Table 2: an event every 200 ms (node.cycle_ms)
  double window_ms = 2000.0;     // ours: the voiced speech a decision uses
  double min_voiced_ms = 500.0;  // ours: no decision on less
  double reset_after_silence_ms = 1000.0;  // ours: a pause this long may end a talker's turn
};

struct SpeakerConfig {
  int sample_rate_hz = 48000;  // the microphones (paper 2 §3.1: 48 kHz); live capture rate
  SpeechFeatureConfig features;
  BackgroundModelConfig background;
  EnrolmentConfig enrolment;
  IdentificationConfig identification;
};

// Reads the `speaker` section; `cycle_ms` is node.cycle_ms. ConfigError (file:line:key) for a
// bad value.
SpeakerConfig load_speaker_config(const config::Section& speaker, double cycle_ms);

}  // namespace sigtrack::speaker
