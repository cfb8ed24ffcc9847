#pragma once
// Recorded speech as renderer input: WAV files read with libsndfile and resampled with libsoxr.
#include <filesystem>
#include <vector>

namespace sigtrack::sim {

// Where Debian's asterisk-core-sounds-en-wav puts one professional voice (8 kHz mono WAV).
inline constexpr const char* kAsteriskEnVoiceDir = "/usr/share/asterisk/sounds/en_US_f_Allison";

// One mono (channels are averaged) WAV file at sample_rate_hz. Throws naming the path.
std::vector<float> load_mono(const std::filesystem::path& wav, int sample_rate_hz = 48000);

// Concatenates the folder's *.wav files in name order, starting at file index `first_file`,
// until `seconds` are filled. Throws naming the folder (and the Debian package) when absent.
std::vector<float> load_voice(const std::filesystem::path& voice_dir, double seconds,
                              std::size_t first_file = 0, int sample_rate_hz = 48000);

}  // namespace sigtrack::sim
