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

// Multi-condition training (TrainingMaterial, speech_features.hpp): besides the clean material,
// `copies` copies of it reverberated with a synthetic room impulse response (a direct impulse and
// an exponentially decaying Gaussian tail) and with white noise added. Each condition (RT60,
// direct-to-reverberant ratio, SNR) is drawn uniformly from the ranges for every condition_s of
// audio, so the models see many rooms, not one.
struct AugmentationConfig {
  int copies = 0;             // 0: clean material only
  double share = 1.0;         // of the recordings each copy covers (taken evenly)
  double condition_s = 30.0;  // audio per drawn condition (and per normalisation of a copy)
  double rt60_min_s = 0.2, rt60_max_s = 0.8;
  double direct_to_reverberant_min_db = -6.0, direct_to_reverberant_max_db = 6.0;
  double snr_min_db = 5.0, snr_max_db = 20.0;  // white noise below the active speech level
};

struct EnrolmentConfig {
  MapConfig map;               // relevance factor 16 (Reynolds 2000)
  double min_speech_s = 30.0;  // ours: less voiced speech than this is refused
  // Multi-condition training (ours): also train on copies of the material in simulated rooms.
  AugmentationConfig augmentation;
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
