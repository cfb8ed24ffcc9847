#pragma once
// The features of one recording, as enrolment and the tests use them: mono audio at any rate ->
// resampled to the feature rate (libsoxr) -> voice activity (10 ms frames) -> MFCC + deltas for
// every frame -> the voiced frames (a frame is voiced when the 10 ms VAD frame holding its
// centre is) -> normalised (normalise_recordings: each recording by itself, or all of a talker's
// recordings together). The streaming pipeline computes the same frames.
#include <span>

#include "sigtrack/speaker/feature_matrix.hpp"
#include "sigtrack/speaker/speaker_config.hpp"

namespace sigtrack::speaker {

struct VoicedFeatures {
  FeatureMatrix frames;          // voiced frames only, not normalised
  std::size_t total_frames = 0;  // every frame of the recording
  double voiced_s = 0.0;         // voiced frames x hop
};

class SpeechFeatureExtractor {
 public:
  explicit SpeechFeatureExtractor(const SpeechFeatureConfig& config);

  const SpeechFeatureConfig& config() const { return config_; }
  int dims() const { return mfcc_.dims(); }
  double hop_s() const { return config_.mfcc.hop_ms / 1000.0; }

  // A fresh voice activity detector for each call (a recording is its own stream).
  VoicedFeatures voiced(std::span<const float> mono, int sample_rate_hz);
  std::vector<FeatureMatrix> training(std::span<const float> mono, int sample_rate_hz,
                                      const std::vector<double>& noise_snr_db, std::uint64_t seed,
                                      double* voiced_s = nullptr);

 private:
  SpeechFeatureConfig config_;
  MfccExtractor mfcc_;
};

// Active speech level: the RMS over the 10 ms frames within 40 dB of the loudest (pauses left
// out, after ITU-T P.56 in its simplest form). 0 for silence.
double active_speech_rms(std::span<const float> x, int sample_rate_hz);
// x plus white Gaussian noise snr_db below its active speech level (seeded, deterministic).
std::vector<float> add_noise_at_snr(std::span<const float> x, int sample_rate_hz, double snr_db,
                                    std::uint64_t seed);

// Normalises the voiced frames of one talker's recordings (of one condition) as the config says:
// each over itself (normalisation_window_ms 0), or all with the statistics of all of them (the
// long-term statistics the pipeline keeps of a stream).
void normalise_recordings(std::vector<FeatureMatrix>& recordings,
                          const SpeechFeatureConfig& config);

// Rows of `x` where `keep` is true.
FeatureMatrix select_rows(const FeatureMatrix& x, const std::vector<bool>& keep);

}  // namespace sigtrack::speaker
