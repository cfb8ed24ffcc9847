#include "sigtrack/speaker/resampler.hpp"

#include <soxr.h>

#include <stdexcept>
#include <string>

namespace sigtrack::speaker {

struct Resampler::Impl {
  soxr_t soxr = nullptr;
  std::vector<float> buffer;
  ~Impl() {
    if (soxr != nullptr) soxr_delete(soxr);
  }
};

namespace {

soxr_t make_soxr(int in_hz, int out_hz) {
  soxr_error_t err = nullptr;
  const soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  const soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
  soxr_t s = soxr_create(in_hz, out_hz, 1, &err, &io, &quality, nullptr);
  if (err != nullptr || s == nullptr)
    throw std::runtime_error("libsoxr cannot resample " + std::to_string(in_hz) + " Hz to " +
                             std::to_string(out_hz) + " Hz: " + (err ? err : "unknown error"));
  return s;
}

}  // namespace

Resampler::Resampler(int input_rate_hz, int output_rate_hz)
    : input_rate_hz_(input_rate_hz),
      output_rate_hz_(output_rate_hz),
      impl_(std::make_unique<Impl>()) {
  if (input_rate_hz <= 0 || output_rate_hz <= 0)
    throw std::invalid_argument("resampling needs positive rates, got " +
                                std::to_string(input_rate_hz) + " Hz -> " +
                                std::to_string(output_rate_hz) + " Hz");
  if (!passthrough()) impl_->soxr = make_soxr(input_rate_hz, output_rate_hz);
}

Resampler::~Resampler() = default;
Resampler::Resampler(Resampler&&) noexcept = default;
Resampler& Resampler::operator=(Resampler&&) noexcept = default;

void Resampler::process(std::span<const float> in, std::vector<float>& out) {
  if (passthrough()) {
    out.insert(out.end(), in.begin(), in.end());
    return;
  }
  if (in.empty()) return;
  const double ratio = static_cast<double>(output_rate_hz_) / input_rate_hz_;
  impl_->buffer.resize(static_cast<std::size_t>(static_cast<double>(in.size()) * ratio) + 64);
  std::size_t used = 0;
  std::size_t done = 0;
  const soxr_error_t err = soxr_process(impl_->soxr, in.data(), in.size(), &used,
                                        impl_->buffer.data(), impl_->buffer.size(), &done);
  if (err != nullptr) throw std::runtime_error(std::string("libsoxr: ") + err);
  out.insert(out.end(), impl_->buffer.begin(), impl_->buffer.begin() + static_cast<long>(done));
  // soxr takes all input when the output has room; the buffer above always has.
  if (used != in.size()) process(in.subspan(used), out);
}

void Resampler::flush(std::vector<float>& out) {
  if (passthrough()) return;
  impl_->buffer.resize(4096);
  for (;;) {
    std::size_t done = 0;
    const soxr_error_t err = soxr_process(impl_->soxr, nullptr, 0, nullptr, impl_->buffer.data(),
                                          impl_->buffer.size(), &done);
    if (err != nullptr) throw std::runtime_error(std::string("libsoxr: ") + err);
    out.insert(out.end(), impl_->buffer.begin(), impl_->buffer.begin() + static_cast<long>(done));
    if (done < impl_->buffer.size()) break;
  }
  soxr_clear(impl_->soxr);  // same configuration, fresh signal
}

std::vector<float> resample(std::span<const float> in, int input_rate_hz, int output_rate_hz) {
  Resampler r(input_rate_hz, output_rate_hz);
  std::vector<float> out;
  out.reserve(
      static_cast<std::size_t>(static_cast<double>(in.size()) * output_rate_hz / input_rate_hz) +
      16);
  r.process(in, out);
  r.flush(out);
  return out;
}

}  // namespace sigtrack::speaker
