#include "sigtrack/sim/voice.hpp"

#include <sndfile.h>
#include <soxr.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sigtrack::sim {

std::vector<float> load_mono(const std::filesystem::path& wav, int sample_rate_hz) {
  SF_INFO info{};
  SNDFILE* file = sf_open(wav.c_str(), SFM_READ, &info);
  if (file == nullptr) {
    throw std::runtime_error("cannot read WAV '" + wav.string() + "': " + sf_strerror(nullptr));
  }
  std::vector<float> interleaved(static_cast<std::size_t>(info.frames * info.channels));
  const sf_count_t got = sf_readf_float(file, interleaved.data(), info.frames);
  sf_close(file);
  const auto channels = static_cast<std::size_t>(info.channels);
  std::vector<float> mono(static_cast<std::size_t>(got));
  for (std::size_t i = 0; i < mono.size(); ++i) {
    float sum = 0.0F;
    for (std::size_t c = 0; c < channels; ++c) sum += interleaved[i * channels + c];
    mono[i] = sum / static_cast<float>(channels);
  }
  if (info.samplerate == sample_rate_hz || mono.empty()) return mono;

  // libsoxr's high-quality preset: a linear-phase band-limited resampler.
  const double ratio = static_cast<double>(sample_rate_hz) / info.samplerate;
  std::vector<float> out(static_cast<std::size_t>(static_cast<double>(mono.size()) * ratio + 1.0));
  std::size_t done = 0;
  const soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  const soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
  const soxr_error_t err =
      soxr_oneshot(info.samplerate, sample_rate_hz, 1, mono.data(), mono.size(), nullptr,
                   out.data(), out.size(), &done, &io, &quality, nullptr);
  if (err != nullptr) {
    throw std::runtime_error("resampling '" + wav.string() + "' failed: " + std::string(err));
  }
  out.resize(done);
  return out;
}

std::vector<float> load_voice(const std::filesystem::path& voice_dir, double seconds,
                              std::size_t first_file, int sample_rate_hz) {
  std::error_code ec;
  if (!std::filesystem::is_directory(voice_dir, ec)) {
    throw std::runtime_error("voice folder '" + voice_dir.string() +
                             "' is missing; the Asterisk voices come with the Debian packages "
                             "asterisk-core-sounds-en-wav (and -fr/-it/-ru): run scripts/setup.sh");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(voice_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".wav") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error("no .wav files in '" + voice_dir.string() + "'");
  const auto want = static_cast<std::size_t>(seconds * sample_rate_hz);
  std::vector<float> voice;
  voice.reserve(want);
  // Wraps round the folder when it holds less speech than asked for.
  for (std::size_t i = first_file; voice.size() < want; ++i) {
    const auto part = load_mono(files[i % files.size()], sample_rate_hz);
    voice.insert(voice.end(), part.begin(), part.end());
    if (i > first_file + 100 * files.size()) break;  // only silence in the folder
  }
  voice.resize(want, 0.0F);
  return voice;
}

}  // namespace sigtrack::sim
