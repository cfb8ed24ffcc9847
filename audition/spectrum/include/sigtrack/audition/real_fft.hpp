#pragma once
// A real FFT of one size with FFTW plans made once (FFTW is the Debian library for it). FFTW's
// planner is not thread-safe (its executor is): every plan of the Audition module is made and
// destroyed under fftw_planner_mutex(), as sim/audio does with its own.

#include <complex>
#include <memory>
#include <mutex>

namespace sigtrack::audition {

// The one mutex the Audition module's FFTW planning takes.
std::mutex& fftw_planner_mutex();

class RealFft {
 public:
  // n > 0. Plans r2c and c2r with FFTW_ESTIMATE (no measuring: a node starts in milliseconds).
  explicit RealFft(int n);
  ~RealFft();
  RealFft(RealFft&&) noexcept;
  RealFft& operator=(RealFft&&) noexcept;
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  int size() const;
  int bins() const;  // n / 2 + 1
  // The transform's own (SIMD-aligned) buffers: fill time() then forward(), or freq() then
  // inverse(). FFTW's conventions: no scaling either way (inverse(forward(x)) = n x), and the
  // c2r transform overwrites freq().
  float* time();
  std::complex<float>* freq();
  void forward();
  void inverse();

 private:
  struct Plans;
  std::unique_ptr<Plans> plans_;
};

}  // namespace sigtrack::audition
