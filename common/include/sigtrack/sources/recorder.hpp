#pragma once
// Recording a live session and replaying it (issue 11): decorators around a node's source.
// The audio ones are here (sigtrack::sources); the video and stereo ones in video_recorder.hpp
// (sigtrack::video_sources, with OpenCV).
//
// Recording (`--record-dir DIR` on the sensor nodes) writes what the node actually read, so that a
// regression replay feeds the nodes the same samples and frames with the same capture times:
//
//   audio   DIR/<name>.wav         every channel the source gave, 32-bit float WAV (4 GB: 2.9 h
//                                  of 4 channels at 48 kHz); a gap in the frame index (an ALSA
//                                  overrun) is filled with silence: index / rate stays the
//                                  capture time
//           DIR/<name>.wav.time.yaml        start_time_ns: the first block's capture time
//   video   DIR/<name>.mkv         FFV1 (lossless) in Matroska, or the codec asked
//           DIR/<name>.mkv.time.yaml        start_time_ns + frame_times_ns, one per frame
//   stereo  DIR/<name>-left.mkv, DIR/<name>-right.mkv, each with its sidecar (the pair's times)
//
// The sidecars are the format of recording_time.hpp, which file: and pair: read back, so
// `--input file:DIR/sound.wav` or `pair:DIR/stereo-left.mkv,DIR/stereo-right.mkv` replays them.
// The frame times are appended and flushed frame by frame: a recording cut short by a crash
// keeps every time written. A second source of the same name in one folder (a camera the node
// reopened) gets "<name>-1", "<name>-2", ...
//
// Replaying (`--pace realtime --start-time-ns T` on a recording): the first read waits until T
// on the node's clock, so that sensors started at different moments all begin together at T (as
// the simulator does) and their capture times are the present, as they were live.

#include <filesystem>
#include <memory>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/audio_source.hpp"
#include "sigtrack/sources/input_uri.hpp"

namespace sigtrack::sources {

struct RecorderOptions {
  std::filesystem::path dir;  // created if missing
  std::string name;           // file stem: the node's name ("sound", "face", "stereo")
  // cv::VideoWriter codec and container (FFmpeg). FFV1 is lossless and in Debian's FFmpeg;
  // "MJPG" + ".avi" is the fallback for an OpenCV built without FFmpeg.
  std::string video_fourcc = "FFV1";
  std::string video_extension = ".mkv";
};

// What a recorder wrote, for the node's log and for tests.
struct RecorderFiles {
  std::filesystem::path media;    // the WAV or the video (left video for stereo)
  std::filesystem::path sidecar;  // its .time.yaml
  std::filesystem::path right;    // stereo: the right video (empty otherwise)
};

// The decorators: read() passes the inner source's data on unchanged and writes it. Throws
// SourceError when a file cannot be created or written.
std::unique_ptr<AudioSource> record_audio_source(std::unique_ptr<AudioSource> inner,
                                                 const RecorderOptions& options,
                                                 RecorderFiles* files = nullptr);

// True when `uri` is a recording (file:, images:, pair:, sbs:) played at Pace::kRealtime with a
// start time given: then its first read is held until that start (see the header comment).
bool holds_until_start(const InputUri& uri, Pace pace, const std::optional<clock::Nanos>& start);

// The largest hold accepted: a start further ahead is a mistake (a wall-clock time given for the
// monotonic clock, DESIGN.md "Time") and throws SourceError rather than hanging the node.
inline constexpr clock::Nanos kMaxStartHoldNs = 3600 * clock::kNanosPerSecond;

// What a node main calls on the source it opened: holds a paced recording until its start time
// (holds_until_start) and, when record_dir is not empty, records it as `name`. Returns the source
// unchanged when neither applies.
std::unique_ptr<AudioSource> wrap_node_source(
    std::unique_ptr<AudioSource> source, const InputUri& uri, const AudioSourceOptions& options,
    clock::Clock& clock, const std::filesystem::path& record_dir, const std::string& name);

}  // namespace sigtrack::sources
