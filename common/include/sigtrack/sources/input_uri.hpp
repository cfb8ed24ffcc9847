#pragma once
// The one `--input URI` every node takes, and `--pace` (DESIGN.md, "Command lines").
//
//   alsa:DEVICE            ALSA capture device (alsa:default, alsa:hw:1,0)
//   file:PATH              a recording: audio (WAV, FLAC, ... via libsndfile) or video (via OpenCV)
//   v4l2:/dev/videoN       a V4L2 camera by device path
//   camera:N               a camera by index
//   images:DIR             a folder of still images, in natural order (2.png before 10.png)
//   pair:LEFT,RIGHT        a stereo pair; each side is itself an input (a video file, an image
//                          folder, later a camera). Paths in a pair cannot contain ','.
//   sbs:INPUT              a side-by-side stereo camera: one input (camera, video file or image
//                          folder) whose every frame holds the left image beside the right one
//   sim:SCENE.yaml         the scene simulator
//   log:RUN.siglog|.jsonl  a recorded event log
//
// A bare path (no scheme) means images: for a directory, log: for a .siglog/.jsonl file and
// file: for anything else; a bare path must exist. file://, images://, log:// and sim:// URIs
// (RFC 8089 style, file:///abs/path) are accepted too.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sigtrack::sources {

struct InputUri {
  enum class Scheme { kAlsa, kFile, kV4l2, kCamera, kImages, kPair, kSim, kLog, kSideBySide };

  Scheme scheme = Scheme::kFile;
  // Everything after "scheme:": a path, a device name or a camera index.
  std::string target;
  // pair: the two sides, sbs: the one input, each in canonical form ("file:left.avi").
  std::vector<std::string> parts;
  // Canonical form, "scheme:target" (a bare path gets its resolved scheme); for messages.
  std::string text;
};

// Throws std::invalid_argument whose message says what was expected.
InputUri parse_input_uri(std::string_view text);

// "alsa", "file", ... (no colon).
std::string_view scheme_name(InputUri::Scheme scheme);

// How a recording is played: at its own pace (regression replay into a running system) or as
// fast as the CPU allows (offline batch mode). Live inputs ignore it.
enum class Pace { kRealtime, kFast };

// "realtime" or "fast"; anything else throws std::invalid_argument.
Pace parse_pace(std::string_view text);
std::string_view pace_name(Pace pace);

// What a source throws when it cannot open or read its input (missing file, unreadable frame,
// format other than expected, backend not built). Parse errors are std::invalid_argument.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sigtrack::sources
