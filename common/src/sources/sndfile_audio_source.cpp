// file: audio through libsndfile: WAV, FLAC, AIFF, Ogg and the rest it reads, any sample format
// (integer samples come back normalised to [-1, 1) by libsndfile itself).

#include <sndfile.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

#include "details/audio_backends.hpp"
#include "details/pacer.hpp"
#include "sigtrack/sources/recording_time.hpp"

namespace sigtrack::sources::details {
namespace {

struct SndfileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};

std::string format_name(SNDFILE* file, int format) {
  SF_FORMAT_INFO info{};
  info.format = format;
  if (sf_command(file, SFC_GET_FORMAT_INFO, &info, sizeof(info)) != 0 || info.name == nullptr) {
    return "format 0x" + std::to_string(format);
  }
  return info.name;
}

class SndfileAudioSource final : public AudioSource {
 public:
  SndfileAudioSource(const InputUri& uri, const AudioSourceOptions& options, clock::Clock& clock)
      : text_(uri.text), pacer_(options.pace, clock) {
    const std::filesystem::path path(uri.target);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw SourceError(text_ + ": no such audio file");
    }
    SF_INFO info{};
    file_.reset(sf_open(path.c_str(), SFM_READ, &info));
    if (!file_) {
      throw SourceError(text_ + ": libsndfile cannot read it: " + sf_strerror(nullptr));
    }
    if (info.samplerate <= 0 || info.channels <= 0) {
      throw SourceError(text_ + ": no sample rate or channel count in the file");
    }
    format_ = {info.samplerate, info.channels};
    total_frames_ = info.frames;
    container_ = format_name(file_.get(), info.format & SF_FORMAT_TYPEMASK);
    encoding_ = format_name(file_.get(), info.format & SF_FORMAT_SUBMASK);

    if (options.expect_sample_rate_hz && *options.expect_sample_rate_hz != format_.sample_rate_hz) {
      throw SourceError(text_ + " is " + std::to_string(format_.sample_rate_hz) + " Hz, expected " +
                        std::to_string(*options.expect_sample_rate_hz) +
                        " Hz (resample it first, e.g. with sox)");
    }
    if (options.expect_channels && *options.expect_channels != format_.channels) {
      throw SourceError(text_ + " has " + std::to_string(format_.channels) +
                        " channels, expected " + std::to_string(*options.expect_channels));
    }
    start_time_ns_ = recording_times(path, options.start_time_ns).start_time_ns;
  }

  AudioFormat format() const override { return format_; }

  std::optional<AudioBlock> read(std::size_t frames) override {
    if (frames == 0) throw std::invalid_argument("AudioSource::read: frames must be > 0");
    AudioBlock block;
    block.format = format_;
    block.first_frame_index = next_frame_;
    block.capture_time_ns = start_time_ns_ + frame_offset_ns(next_frame_, format_.sample_rate_hz);
    block.samples.resize(frames * static_cast<std::size_t>(format_.channels));
    const sf_count_t got =
        sf_readf_float(file_.get(), block.samples.data(), static_cast<sf_count_t>(frames));
    if (got <= 0) {
      if (sf_error(file_.get()) != SF_ERR_NO_ERROR) {
        throw SourceError(text_ + ": read failed: " + sf_strerror(file_.get()));
      }
      return std::nullopt;
    }
    const auto n = static_cast<std::uint64_t>(got);
    block.samples.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(format_.channels));
    // A block is due when its last frame has been "captured".
    pacer_.anchor(frame_offset_ns(next_frame_, format_.sample_rate_hz));
    pacer_.wait_until(frame_offset_ns(next_frame_ + n, format_.sample_rate_hz));
    next_frame_ += n;
    return block;
  }

  std::string describe() const override {
    return text_ + " (" + std::to_string(format_.sample_rate_hz) + " Hz, " +
           std::to_string(format_.channels) + " ch, " + std::to_string(total_frames_) +
           " frames, " + container_ + ", " + encoding_ + ")";
  }

 private:
  std::string text_;
  std::unique_ptr<SNDFILE, SndfileCloser> file_;
  AudioFormat format_;
  sf_count_t total_frames_ = 0;
  std::string container_, encoding_;
  clock::Nanos start_time_ns_ = 0;
  std::uint64_t next_frame_ = 0;
  Pacer pacer_;
};

}  // namespace

std::unique_ptr<AudioSource> open_sndfile_audio_source(const InputUri& uri,
                                                       const AudioSourceOptions& options,
                                                       clock::Clock& clock) {
  return std::make_unique<SndfileAudioSource>(uri, options, clock);
}

}  // namespace sigtrack::sources::details
