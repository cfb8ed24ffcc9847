#include "sigtrack/speaker/vad.hpp"

#include <webrtc/modules/audio_processing/include/audio_processing.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sigtrack::speaker {

double frame_level_dbfs(std::span<const float> frame) {
  double sum = 0.0;
  for (const float x : frame) sum += static_cast<double>(x) * x;
  if (frame.empty() || sum <= 0.0) return -200.0;
  return std::max(-200.0, 10.0 * std::log10(sum / static_cast<double>(frame.size())));
}

namespace {

webrtc::VoiceDetection::Likelihood to_webrtc(VadConfig::Likelihood l) {
  switch (l) {
    case VadConfig::Likelihood::kVeryLow:
      return webrtc::VoiceDetection::kVeryLowLikelihood;
    case VadConfig::Likelihood::kLow:
      return webrtc::VoiceDetection::kLowLikelihood;
    case VadConfig::Likelihood::kModerate:
      return webrtc::VoiceDetection::kModerateLikelihood;
    case VadConfig::Likelihood::kHigh:
      break;
  }
  return webrtc::VoiceDetection::kHighLikelihood;
}

const char* likelihood_name(VadConfig::Likelihood l) {
  switch (l) {
    case VadConfig::Likelihood::kVeryLow:
      return "very low";
    case VadConfig::Likelihood::kLow:
      return "low";
    case VadConfig::Likelihood::kModerate:
      return "moderate";
    case VadConfig::Likelihood::kHigh:
      break;
  }
  return "high";
}

}  // namespace

struct VoiceActivityDetector::Impl {
  VadConfig config;
  int sample_rate_hz = 0;
  int frame_samples = 0;
  // webrtc
  std::unique_ptr<webrtc::AudioProcessing> apm;
  std::vector<float> scratch;
  // energy rule
  bool have_floor = false;
  double floor_dbfs = 0.0;
  int hangover_left = 0;
  int hangover_frames = 0;

  void make_apm() {
    apm.reset(webrtc::AudioProcessing::Create());
    if (!apm) throw std::runtime_error("WebRTC AudioProcessing::Create failed");
    // Only the detector runs; every other component stays off (their default).
    if (apm->voice_detection()->Enable(true) != webrtc::AudioProcessing::kNoError ||
        apm->voice_detection()->set_likelihood(to_webrtc(config.webrtc_likelihood)) !=
            webrtc::AudioProcessing::kNoError ||
        apm->voice_detection()->set_frame_size_ms(10) != webrtc::AudioProcessing::kNoError)
      throw std::runtime_error("WebRTC voice detection could not be configured");
  }

  bool webrtc_frame(std::span<const float> frame) {
    const webrtc::StreamConfig stream(sample_rate_hz, 1);
    const float* src[1] = {frame.data()};
    float* dst[1] = {scratch.data()};
    const int err = apm->ProcessStream(src, stream, stream, dst);
    if (err != webrtc::AudioProcessing::kNoError)
      throw std::runtime_error("WebRTC voice detection failed on a frame (error " +
                               std::to_string(err) + ")");
    return apm->voice_detection()->stream_has_voice();
  }

  bool energy_frame(double level_dbfs) {
    const double frame_s = 0.01;
    if (!have_floor || level_dbfs < floor_dbfs) {
      floor_dbfs = level_dbfs;  // a quieter frame: the floor follows at once
      have_floor = true;
    } else {
      floor_dbfs = std::min(level_dbfs, floor_dbfs + config.floor_rise_db_per_s * frame_s);
    }
    if (level_dbfs > floor_dbfs + config.energy_threshold_db) {
      hangover_left = hangover_frames;
      return true;
    }
    if (hangover_left > 0) {
      --hangover_left;
      return true;
    }
    return false;
  }
};

VoiceActivityDetector::VoiceActivityDetector(const VadConfig& config, int sample_rate_hz)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->sample_rate_hz = sample_rate_hz;
  if (sample_rate_hz < 1000 || sample_rate_hz % 100 != 0)
    throw std::invalid_argument(
        "voice activity detection needs a rate in whole 100 Hz >= 1 kHz, not " +
        std::to_string(sample_rate_hz) + " Hz");
  impl_->frame_samples = sample_rate_hz / 100;
  impl_->scratch.resize(static_cast<std::size_t>(impl_->frame_samples));
  impl_->hangover_frames = static_cast<int>(std::lround(config.hangover_ms / 10.0));
  if (config.method == VadConfig::Method::kWebRtc) {
    if (sample_rate_hz != 8000 && sample_rate_hz != 16000 && sample_rate_hz != 32000 &&
        sample_rate_hz != 48000)
      throw std::invalid_argument(
          "WebRTC's voice activity detector takes 8000, 16000, 32000 or "
          "48000 Hz, not " +
          std::to_string(sample_rate_hz) + " Hz");
    impl_->make_apm();
  }
}

VoiceActivityDetector::~VoiceActivityDetector() = default;
VoiceActivityDetector::VoiceActivityDetector(VoiceActivityDetector&&) noexcept = default;
VoiceActivityDetector& VoiceActivityDetector::operator=(VoiceActivityDetector&&) noexcept = default;

int VoiceActivityDetector::sample_rate_hz() const { return impl_->sample_rate_hz; }
int VoiceActivityDetector::frame_samples() const { return impl_->frame_samples; }

bool VoiceActivityDetector::process(std::span<const float> frame) {
  if (static_cast<int>(frame.size()) != impl_->frame_samples)
    throw std::invalid_argument("voice activity detection takes frames of " +
                                std::to_string(impl_->frame_samples) + " samples, got " +
                                std::to_string(frame.size()));
  const double level = frame_level_dbfs(frame);
  // Both detectors see every frame, so their state follows the stream.
  const bool speech = impl_->config.method == VadConfig::Method::kWebRtc
                          ? impl_->webrtc_frame(frame)
                          : impl_->energy_frame(level);
  return speech && level >= impl_->config.min_level_dbfs;
}

std::vector<bool> VoiceActivityDetector::label(std::span<const float> signal) {
  const auto n = static_cast<std::size_t>(impl_->frame_samples);
  std::vector<bool> labels;
  labels.reserve(signal.size() / n);
  for (std::size_t i = 0; i + n <= signal.size(); i += n)
    labels.push_back(process(signal.subspan(i, n)));
  return labels;
}

void VoiceActivityDetector::reset() {
  impl_->have_floor = false;
  impl_->hangover_left = 0;
  if (impl_->config.method == VadConfig::Method::kWebRtc) impl_->make_apm();
}

std::string VoiceActivityDetector::describe() const {
  const auto& c = impl_->config;
  std::string s =
      c.method == VadConfig::Method::kWebRtc
          ? std::string("webrtc (") + likelihood_name(c.webrtc_likelihood) + " likelihood)"
          : "energy (" + std::to_string(static_cast<int>(c.energy_threshold_db)) +
                " dB over the floor, hangover " + std::to_string(static_cast<int>(c.hangover_ms)) +
                " ms)";
  return s + ", " + std::to_string(impl_->sample_rate_hz) + " Hz, min " +
         std::to_string(static_cast<int>(c.min_level_dbfs)) + " dBFS";
}

}  // namespace sigtrack::speaker
