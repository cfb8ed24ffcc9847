#pragma once
// What the parts of the Audition module hand each other: the front end (spectrum, harmonics)
// turns frames into harmonic groups with their interaural evidence; the localizer turns the
// evidence into direction beliefs. Plain values, no behaviour.
//
// Sign conventions (DESIGN.md, "Coordinates"): azimuth 0 = ahead, positive = to the robot's left.
// The interaural phase difference is IPD = arg(X_L conj(X_R)) = phase_left - phase_right. A
// source on the left reaches the left ear first: X_R = X_L e^{-j 2 pi f tau} with
// tau = t_right - t_left > 0, so its IPD is +2 pi f tau (positive) and its IID
// 10 log10(|X_L|^2 / |X_R|^2) is positive too.

#include <complex>
#include <cstdint>
#include <vector>

namespace sigtrack::audition {

// The interaural evidence at one frequency, summed over one or more STFT frames. Summing the
// cross-spectrum (not the phases) over a harmonic's track weights each frame by its energy and
// keeps the phase well defined (paper 1 §4.1 localizes per harmonic; we integrate over time).
struct InterauralBin {
  double frequency_hz = 0.0;           // of the peak (sub-bin interpolated) or the STFT bin
  std::complex<double> cross{0.0, 0.0};  // sum of X_L conj(X_R)
  double power_left = 0.0;             // sum of |X_L|^2
  double power_right = 0.0;            // sum of |X_R|^2
  int frames = 0;                      // how many frames were summed
};

// A harmonic group as the localizer sees it: its fundamental and one bin per harmonic peak.
struct HarmonicEvidence {
  double f0_hz = 0.0;
  std::vector<InterauralBin> harmonics;
};

// One direction hypothesis with its belief (paper 1: "n-best directions with reliability").
struct DirectionBelief {
  double azimuth_deg = 0.0;
  double belief = 0.0;  // in [0, 1]
};

}  // namespace sigtrack::audition
