#pragma once
// Linear convolution by FFT (FFTW): for reverberating training speech with a room impulse
// response (multi-condition training, speaker/pipeline augmentation.hpp).
#include <span>
#include <vector>

namespace sigtrack::speaker {

// x * h, x.size() + h.size() - 1 samples (empty when either is empty).
std::vector<float> convolve(std::span<const float> x, std::span<const float> h);

}  // namespace sigtrack::speaker
