#pragma once
// What the audio and the video recorders (recorder.cpp, video_recorder.cpp) share: the file
// names, the .time.yaml sidecar written as it goes, the start hold and the node-source wrapper.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <system_error>
#include <utility>

#include "sigtrack/sources/recorder.hpp"
#include "sigtrack/sources/recording_time.hpp"

namespace sigtrack::sources::details {

namespace fs = std::filesystem;

// "<dir>/<name><suffix>", or "<dir>/<name>-N<suffix>" when taken (a reopened camera).
inline fs::path free_path(const fs::path& dir, const std::string& name, const std::string& suffix) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw SourceError("recording: cannot create " + dir.string() + ": " + ec.message());
  fs::path p = dir / (name + suffix);
  for (int n = 1; fs::exists(p, ec); ++n) p = dir / (name + "-" + std::to_string(n) + suffix);
  return p;
}

// The .time.yaml of recording_time.hpp, written as it goes: block style, so that the file is
// valid YAML after every flushed line.
class SidecarWriter {
 public:
  explicit SidecarWriter(fs::path media) : path_(sidecar_path(media)) {}

  const fs::path& path() const { return path_; }

  void start(clock::Nanos start_time_ns, bool with_frame_times) {
    out_.open(path_, std::ios::trunc);
    if (!out_) throw SourceError("recording: cannot write " + path_.string());
    out_ << "# written by the recorder (recorder.hpp): capture times on the node's clock\n";
    out_ << "start_time_ns: " << start_time_ns << "\n";
    if (with_frame_times) out_ << "frame_times_ns:\n";
    out_.flush();
    start_ns_ = start_time_ns;
  }

  void frame(clock::Nanos capture_time_ns) {
    out_ << "  - " << (capture_time_ns - start_ns_) << "\n";
    out_.flush();
    if (!out_) throw SourceError("recording: write failed on " + path_.string());
  }

  bool started() const { return out_.is_open(); }

 private:
  fs::path path_;
  std::ofstream out_;
  clock::Nanos start_ns_ = 0;
};

// Sleeps until `start_ns` on the clock, once, before the first read; with a stop predicate, in
// slices of at most kStopPollNs, giving up when it says stop.
class StartHold {
 public:
  static constexpr clock::Nanos kStopPollNs = 50 * clock::kNanosPerMilli;

  StartHold(clock::Clock& clock, clock::Nanos start_ns, std::function<bool()> stop = {})
      : clock_(&clock), start_ns_(start_ns), stop_(std::move(stop)) {
    const auto ahead = start_ns - clock.now_ns();
    if (ahead > kMaxStartHoldNs) {
      throw SourceError("--start-time-ns " + std::to_string(start_ns) + " is " +
                        std::to_string(ahead / clock::kNanosPerSecond) +
                        " s ahead of the node's clock; it is on the monotonic clock (DESIGN.md, "
                        "\"Time\"), not the wall clock");
    }
  }
  // False: told to stop before the start (the read should end the stream).
  bool before_read() {
    if (done_) return true;
    if (!stop_) {
      clock_->sleep_until_ns(start_ns_);
      done_ = true;
      return true;
    }
    for (clock::Nanos now = clock_->now_ns(); now < start_ns_; now = clock_->now_ns()) {
      if (stop_()) return false;
      clock_->sleep_until_ns(std::min(start_ns_, now + kStopPollNs));
    }
    done_ = true;
    return true;
  }

 private:
  clock::Clock* clock_;
  clock::Nanos start_ns_;
  std::function<bool()> stop_;
  bool done_ = false;
};

template <class Held, class Source, class Options, class Record>
std::unique_ptr<Source> wrap(std::unique_ptr<Source> source, const InputUri& uri,
                             const Options& options, clock::Clock& clock,
                             const fs::path& record_dir, const std::string& name, Record record) {
  // The hold sits inside the recorder: the recording starts with the first sample read.
  if (holds_until_start(uri, options.pace, options.start_time_ns)) {
    source = std::make_unique<Held>(
        std::move(source), StartHold(clock, *options.start_time_ns, options.stop_requested));
  }
  if (!record_dir.empty()) {
    RecorderOptions ro;
    ro.dir = record_dir;
    ro.name = name;
    source = record(std::move(source), ro, nullptr);
  }
  return source;
}

}  // namespace sigtrack::sources::details
