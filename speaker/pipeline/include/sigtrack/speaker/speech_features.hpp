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

// A synthetic room impulse response at `sample_rate_hz`: a unit direct impulse, then Gaussian
// noise decaying by 60 dB over rt60_s (the diffuse tail of a room, Schroeder's statistical
// model) with direct_to_reverberant_db less energy than the direct sound; rt60_s long, seeded.
// rt60_s <= 0: the unit impulse alone.
std::vector<float> synthetic_room_response(int sample_rate_hz, double rt60_s,
                                           double direct_to_reverberant_db, std::uint64_t seed);

// One talker's training material (enrolment, or a talker's share of the background model):
// the voiced frames of each recording added, clean and (augmentation.copies > 0) in simulated
// rooms with noise (AugmentationConfig). take() gives them normalised as the pipeline normalises
// a stream: the clean frames with the statistics of all of them, each copy's frames with those
// of the condition_s of audio that shared one simulated room.
class TrainingMaterial {
 public:
  TrainingMaterial(const SpeechFeatureConfig& features, const AugmentationConfig& augmentation,
                   std::uint64_t seed);
  void add(std::span<const float> mono, int sample_rate_hz);
  double voiced_s() const { return voiced_s_; }  // of the clean material
  std::vector<FeatureMatrix> take();

 private:
  struct Copy {
    std::uint64_t seed = 0;       // the noise, per talker
    std::uint64_t room_seed = 0;  // the conditions drawn, the same for every talker
    int conditions = 0;           // drawn so far
    int rate = 0;                 // the rate rir was made at
    double rt60_s = 0.0, drr_db = 0.0, snr_db = 0.0;
    std::vector<float> rir;
    double audio_s = 0.0;  // in the current condition
    std::vector<FeatureMatrix> current, done;
  };
  void draw(Copy& c, int sample_rate_hz);
  void close(Copy& c);

  SpeechFeatureExtractor extractor_;
  AugmentationConfig augmentation_;
  std::vector<FeatureMatrix> clean_;
  std::vector<Copy> copies_;
  double voiced_s_ = 0.0;
  std::uint64_t recordings_ = 0;
};

// Normalises the voiced frames of one talker's recordings (of one condition) as the config says:
// each over itself (normalisation_window_ms 0), or all with the statistics of all of them (the
// long-term statistics the pipeline keeps of a stream).
void normalise_recordings(std::vector<FeatureMatrix>& recordings,
                          const SpeechFeatureConfig& config);

// Rows of `x` where `keep` is true.
FeatureMatrix select_rows(const FeatureMatrix& x, const std::vector<bool>& keep);

}  // namespace sigtrack::speaker
