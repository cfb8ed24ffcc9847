#include "sigtrack/audition/real_fft.hpp"

#include <fftw3.h>

#include <stdexcept>
#include <string>

namespace sigtrack::audition {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

struct RealFft::Plans {
  int n = 0;
  float* time = nullptr;
  fftwf_complex* freq = nullptr;
  fftwf_plan forward = nullptr;
  fftwf_plan inverse = nullptr;

  explicit Plans(int size) : n(size) {
    time = fftwf_alloc_real(static_cast<std::size_t>(n));
    freq = fftwf_alloc_complex(static_cast<std::size_t>(n / 2 + 1));
    if (time == nullptr || freq == nullptr) {
      release();
      throw std::bad_alloc();
    }
    const std::lock_guard lock(fftw_planner_mutex());
    forward = fftwf_plan_dft_r2c_1d(n, time, freq, FFTW_ESTIMATE);
    inverse = fftwf_plan_dft_c2r_1d(n, freq, time, FFTW_ESTIMATE);
    if (forward == nullptr || inverse == nullptr) {
      release_locked();
      throw std::runtime_error("RealFft: FFTW could not plan a real transform of size " +
                               std::to_string(n));
    }
  }
  ~Plans() { release(); }
  Plans(const Plans&) = delete;
  Plans& operator=(const Plans&) = delete;

  void release() {
    const std::lock_guard lock(fftw_planner_mutex());
    release_locked();
  }
  void release_locked() {
    if (forward != nullptr) fftwf_destroy_plan(forward);
    if (inverse != nullptr) fftwf_destroy_plan(inverse);
    if (time != nullptr) fftwf_free(time);
    if (freq != nullptr) fftwf_free(freq);
    forward = inverse = nullptr;
    time = nullptr;
    freq = nullptr;
  }
};

RealFft::RealFft(int n) {
  if (n <= 0) throw std::invalid_argument("RealFft: size must be > 0, got " + std::to_string(n));
  plans_ = std::make_unique<Plans>(n);
}
RealFft::~RealFft() = default;
RealFft::RealFft(RealFft&&) noexcept = default;
RealFft& RealFft::operator=(RealFft&&) noexcept = default;

int RealFft::size() const { return plans_->n; }
int RealFft::bins() const { return plans_->n / 2 + 1; }
float* RealFft::time() { return plans_->time; }
std::complex<float>* RealFft::freq() {
  // fftwf_complex is float[2], layout-compatible with std::complex<float> (FFTW manual 4.1.1).
  return reinterpret_cast<std::complex<float>*>(plans_->freq);
}
void RealFft::forward() { fftwf_execute(plans_->forward); }
void RealFft::inverse() { fftwf_execute(plans_->inverse); }

}  // namespace sigtrack::audition
