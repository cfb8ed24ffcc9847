#pragma once
// The recorded voices the Speaker tests use (../shared/DATA.md): the five distinct Asterisk
// speakers and Allison again in Spanish, 8 kHz WAV files from Debian packages. Header-only;
// links sigtrack::sim_audio (load_mono) and libsndfile.
//
// Enrolment rule (sim/README.md): a voice's files in byte order of their path relative to the
// voice folder; the files that start in the first 5 minutes are for training, the rest are
// held out for testing. A missing folder is a failure naming the package, never a skip.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "sigtrack/sim/voice.hpp"

namespace sigtrack::speaker::testing {

namespace fs = std::filesystem;

inline const fs::path kAsteriskSounds = "/usr/share/asterisk/sounds";

struct Voice {
  std::string name;     // the speaker
  std::string folder;   // under kAsteriskSounds
  std::string package;  // the Debian package that installs it
};

// The five distinct speakers (DATA.md).
inline const std::vector<Voice>& five_voices() {
  static const std::vector<Voice> v = {
      {"Allison", "en_US_f_Allison", "asterisk-core-sounds-en-wav"},
      {"June", "fr_CA_f_June", "asterisk-core-sounds-fr-wav"},
      {"Carlo", "it_IT_m_Carlo", "asterisk-core-sounds-it-wav"},
      {"IvrvoiceRU", "ru_RU_f_IvrvoiceRU", "asterisk-core-sounds-ru-wav"},
      {"Menardi", "it_IT_f_Menardi", "asterisk-prompt-it-menardi-wav"},
  };
  return v;
}

// Allison in Spanish: the same speaker in another language; none of it is ever trained on.
inline const Voice kSpanishAllison{"Allison", "es_MX_f_Allison", "asterisk-core-sounds-es-wav"};

inline double wav_duration_s(const fs::path& wav) {
  SF_INFO info{};
  SNDFILE* f = sf_open(wav.c_str(), SFM_READ, &info);
  if (f == nullptr) return 0.0;
  sf_close(f);
  return static_cast<double>(info.frames) / info.samplerate;
}

struct VoiceFiles {
  std::vector<fs::path> train;  // the files that start in the first train_s seconds
  std::vector<fs::path> test;   // the rest
  double train_s = 0.0;         // their durations
  double test_s = 0.0;
};

// Empty lists (and a failed expectation naming the package) when the folder is missing.
inline VoiceFiles voice_files(const Voice& v, double train_s = 300.0) {
  VoiceFiles out;
  const fs::path dir = kAsteriskSounds / v.folder;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    ADD_FAILURE() << dir << " is missing: install the Debian package " << v.package
                  << " (scripts/setup.sh)";
    return out;
  }
  std::vector<std::string> rel;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".wav")
      rel.push_back(fs::relative(e.path(), dir).string());
  std::sort(rel.begin(), rel.end());
  double t = 0.0;
  for (const auto& r : rel) {
    const double d = wav_duration_s(dir / r);
    if (t < train_s) {
      out.train.push_back(dir / r);
      out.train_s += d;
    } else {
      out.test.push_back(dir / r);
      out.test_s += d;
    }
    t += d;
  }
  return out;
}

// The samples of a file at `rate` (8 kHz: as recorded).
inline std::vector<float> load(const fs::path& wav, int rate = 8000) {
  return sim::load_mono(wav, rate);
}

}  // namespace sigtrack::speaker::testing
