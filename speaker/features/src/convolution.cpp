#include "sigtrack/speaker/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <complex>
#include <memory>

#include "fftw_planner.hpp"

namespace sigtrack::speaker {

std::vector<float> convolve(std::span<const float> x, std::span<const float> h) {
  if (x.empty() || h.empty()) return {};
  const std::size_t out_n = x.size() + h.size() - 1;
  std::size_t n = 1;
  while (n < out_n) n *= 2;
  const std::size_t bins = n / 2 + 1;
  struct Free {
    void operator()(void* p) const { fftwf_free(p); }
  };
  std::unique_ptr<float, Free> a(fftwf_alloc_real(n)), b(fftwf_alloc_real(n));
  std::unique_ptr<fftwf_complex, Free> fa(fftwf_alloc_complex(bins)), fb(fftwf_alloc_complex(bins));
  fftwf_plan pa, pb, inv;
  {
    const std::lock_guard lock(fftw_planner_mutex());
    pa = fftwf_plan_dft_r2c_1d(static_cast<int>(n), a.get(), fa.get(), FFTW_ESTIMATE);
    pb = fftwf_plan_dft_r2c_1d(static_cast<int>(n), b.get(), fb.get(), FFTW_ESTIMATE);
    inv = fftwf_plan_dft_c2r_1d(static_cast<int>(n), fa.get(), a.get(), FFTW_ESTIMATE);
  }
  std::fill(a.get(), a.get() + n, 0.0F);
  std::fill(b.get(), b.get() + n, 0.0F);
  std::copy(x.begin(), x.end(), a.get());
  std::copy(h.begin(), h.end(), b.get());
  fftwf_execute(pa);
  fftwf_execute(pb);
  for (std::size_t k = 0; k < bins; ++k) {
    const std::complex<float> p = std::complex<float>(fa.get()[k][0], fa.get()[k][1]) *
                                  std::complex<float>(fb.get()[k][0], fb.get()[k][1]);
    fa.get()[k][0] = p.real();
    fa.get()[k][1] = p.imag();
  }
  fftwf_execute(inv);  // unnormalised: n times the convolution
  std::vector<float> y(a.get(), a.get() + out_n);
  const float scale = 1.0F / static_cast<float>(n);
  for (auto& v : y) v *= scale;
  {
    const std::lock_guard lock(fftw_planner_mutex());
    fftwf_destroy_plan(pa);
    fftwf_destroy_plan(pb);
    fftwf_destroy_plan(inv);
  }
  return y;
}

}  // namespace sigtrack::speaker
