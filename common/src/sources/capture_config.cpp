#include "sigtrack/sources/capture_config.hpp"

#include <set>

namespace sigtrack::sources {

CaptureOptions load_capture_options(const config::Section& capture, int sample_rate_hz) {
  CaptureOptions o;
  o.sample_rate_hz = sample_rate_hz;
  o.sample_bits = capture.get_in_range<int>("sample_bits", o.sample_bits, 16, 32);
  if (o.sample_bits != 16 && o.sample_bits != 32)
    throw capture.error("sample_bits", "must be 16 or 32");
  o.channel_map = capture.get<std::vector<int>>("channel_map", o.channel_map);
  if (o.channel_map.size() != 2 && o.channel_map.size() != 4)
    throw capture.error("channel_map",
                        "needs 2 entries (left, right ear) or 4 (and inner left, inner right)");
  const std::set<int> distinct(o.channel_map.begin(), o.channel_map.end());
  if (distinct.size() != o.channel_map.size() || *distinct.begin() < 0)
    throw capture.error("channel_map", "entries must be distinct device channels >= 0");
  o.device_channels = capture.get_in_range<int>("device_channels", o.device_channels, 0, 64);
  if (o.device_channels != 0 && *distinct.rbegin() >= o.device_channels)
    throw capture.error("channel_map", "names a channel >= device_channels");
  o.period_frames = capture.get_in_range<int>("period_frames", o.period_frames, 16, 1 << 20);
  o.buffer_frames =
      capture.get_in_range<int>("buffer_frames", o.buffer_frames, 2 * o.period_frames, 1 << 24);
  o.read_timeout_ms = capture.get_in_range<int>("read_timeout_ms", o.read_timeout_ms, 10, 600'000);
  o.xrun_log_interval_ms =
      capture.get_in_range<int>("xrun_log_interval_ms", o.xrun_log_interval_ms, 0, 3'600'000);
  return o;
}

}  // namespace sigtrack::sources
