// The audio recording and start-hold decorators of recorder.hpp (the video ones are in
// video_recorder.cpp, apart: audio nodes do not link OpenCV).

#include "sigtrack/sources/recorder.hpp"

#include <sndfile.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "details/recording_support.hpp"

namespace sigtrack::sources {
namespace {

namespace fs = std::filesystem;
using details::free_path;
using details::SidecarWriter;
using details::StartHold;

struct SndfileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};

class RecordingAudioSource final : public AudioSource {
 public:
  RecordingAudioSource(std::unique_ptr<AudioSource> inner, const RecorderOptions& options,
                       RecorderFiles* files)
      : inner_(std::move(inner)),
        path_(free_path(options.dir, options.name, ".wav")),
        sidecar_(path_) {
    const auto f = inner_->format();
    SF_INFO info{};
    info.samplerate = f.sample_rate_hz;
    info.channels = f.channels;
    // Float: the samples as read, bit for bit (a float input may exceed [-1, 1]). A WAV holds
    // 4 GB: 5.8 h of 2 channels at 48 kHz, 2.9 h of 4.
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    file_.reset(sf_open(path_.c_str(), SFM_WRITE, &info));
    if (!file_) {
      throw SourceError("recording: libsndfile cannot create " + path_.string() + ": " +
                        sf_strerror(nullptr));
    }
    if (files) *files = {path_, sidecar_.path(), {}};
  }

  AudioFormat format() const override { return inner_->format(); }

  std::optional<AudioBlock> read(std::size_t frames) override {
    auto block = inner_->read(frames);
    if (!block) {
      sf_write_sync(file_.get());
      return block;
    }
    if (!sidecar_.started()) {
      sidecar_.start(block->capture_time_ns, false);
      first_index_ = block->first_frame_index;
      written_ = 0;
    }
    const std::uint64_t at = block->first_frame_index - first_index_;
    if (at > written_) {  // frames the device lost: silence keeps index / rate the capture time
      std::vector<float> zeros(static_cast<std::size_t>(at - written_) *
                               static_cast<std::size_t>(block->format.channels));
      write(zeros.data(), static_cast<sf_count_t>(at - written_));
    }
    write(block->samples.data(), static_cast<sf_count_t>(block->frames()));
    return block;
  }

  std::string describe() const override {
    return inner_->describe() + ", recorded to " + path_.string();
  }

 private:
  void write(const float* samples, sf_count_t frames) {
    if (frames <= 0) return;
    if (sf_writef_float(file_.get(), samples, frames) != frames) {
      throw SourceError("recording: write failed on " + path_.string() + ": " +
                        sf_strerror(file_.get()));
    }
    written_ += static_cast<std::uint64_t>(frames);
  }

  std::unique_ptr<AudioSource> inner_;
  fs::path path_;
  SidecarWriter sidecar_;
  std::unique_ptr<SNDFILE, SndfileCloser> file_;
  std::uint64_t first_index_ = 0;
  std::uint64_t written_ = 0;
};

class HeldAudioSource final : public AudioSource {
 public:
  HeldAudioSource(std::unique_ptr<AudioSource> inner, StartHold hold)
      : inner_(std::move(inner)), hold_(hold) {}
  AudioFormat format() const override { return inner_->format(); }
  std::optional<AudioBlock> read(std::size_t frames) override {
    if (!hold_.before_read()) return std::nullopt;
    return inner_->read(frames);
  }
  std::string describe() const override { return inner_->describe(); }

 private:
  std::unique_ptr<AudioSource> inner_;
  StartHold hold_;
};

}  // namespace

std::unique_ptr<AudioSource> record_audio_source(std::unique_ptr<AudioSource> inner,
                                                 const RecorderOptions& options,
                                                 RecorderFiles* files) {
  return std::make_unique<RecordingAudioSource>(std::move(inner), options, files);
}

bool holds_until_start(const InputUri& uri, Pace pace, const std::optional<clock::Nanos>& start) {
  using S = InputUri::Scheme;
  const bool recording = uri.scheme == S::kFile || uri.scheme == S::kImages ||
                         uri.scheme == S::kPair || uri.scheme == S::kSideBySide;
  return recording && pace == Pace::kRealtime && start.has_value();
}

std::unique_ptr<AudioSource> wrap_node_source(std::unique_ptr<AudioSource> source,
                                              const InputUri& uri,
                                              const AudioSourceOptions& options,
                                              clock::Clock& clock, const fs::path& record_dir,
                                              const std::string& name) {
  return details::wrap<HeldAudioSource>(std::move(source), uri, options, clock, record_dir, name,
                                        &record_audio_source);
}

}  // namespace sigtrack::sources
