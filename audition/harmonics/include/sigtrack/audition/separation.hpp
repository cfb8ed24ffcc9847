#pragma once
// Separation by harmonic structure (issue 4, step 4; paper 1 §4.1: "By applying Inverse FFT to a
// set of peaks in harmonicity, a harmonic sound is separated from a mixture of sounds").
//
// Per frame, every harmonic peak of the tracks given owns its bin +-half_width_bins (where two
// peaks' ranges overlap, the peak whose main lobe puts more power in the bin owns it); a track's
// spectrum is the frame's mono spectrum on the bins its peaks own and zero elsewhere; its inverse
// FFT, windowed again, is overlap-added at the frame's position and divided by the window's squared
// sum (weighted overlap-add: an unmasked spectrum gives the input back exactly).
//
// Mono = the mean of the ears' magnitudes with the left ear's phase: averaging the complex
// values would comb-filter the source by its own interaural delay (a 0.7 ms delay cancels at
// 714 Hz).
//
// A track's signal starts at its first frame's first sample. Frames where a live track had no
// group add nothing (its samples there are the earlier frames' tails, then silence); a track's
// state is dropped once its last frame's tail is out (frame_size / hop_size frames later) and a
// later frame of the same track starts a new chunk run.

#include <cstdint>
#include <span>
#include <vector>

#include "sigtrack/audition/f0_tracks.hpp"
#include "sigtrack/audition/harmonics_config.hpp"
#include "sigtrack/audition/stft.hpp"
#include "sigtrack/clock/clock.hpp"

namespace sigtrack::audition {

// hop_size finished samples of one track's separated signal.
struct SeparatedChunk {
  std::uint64_t track_id = 0;
  std::uint64_t first_sample_index = 0;  // stream position of samples[0]
  clock::Nanos capture_time_ns = 0;      // capture time of samples[0]
  std::vector<float> samples;
  bool last = false;  // the track's state ends here (no more tail)
};

class HarmonicSeparator {
 public:
  // `stft` must be the transform that made the frames (its window and scaling are inverted);
  // it must outlive the separator. Throws std::invalid_argument for a bad config.
  HarmonicSeparator(Stft& stft, const SeparationConfig& config);

  // One frame and the track updates of that frame to separate (e.g. the voiced ones). Returns
  // the chunks completed by it: one per track with state (updated now or in its tail).
  std::vector<SeparatedChunk> process(const StftFrame& frame,
                                      std::span<const F0TrackUpdate> updates);
  // The remaining tails of every track (end of stream).
  std::vector<SeparatedChunk> flush();

 private:
  struct TrackState {
    std::uint64_t id;
    std::uint64_t next_sample;  // stream index of ola[0]: the first sample not yet emitted
    clock::Nanos next_time_ns;
    int frames_since_update;
    std::vector<double> ola;  // frame_size samples: overlap-add accumulator from next_sample
  };

  SeparatedChunk emit(TrackState& s, std::size_t count, const StftFrame* frame);
  TrackState& state_for(std::uint64_t id, const StftFrame& frame);

  Stft& stft_;
  SeparationConfig config_;
  int hop_;
  int n_;
  int tail_frames_;
  std::vector<TrackState> states_;
  std::vector<int> owner_;  // per bin: index into the frame's updates, -1 none
  std::vector<double> owner_power_;
  std::vector<std::complex<float>> mono_;
  std::vector<std::complex<float>> masked_;
  std::vector<float> time_;
};

}  // namespace sigtrack::audition
