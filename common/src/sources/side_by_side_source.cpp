// sbs:INPUT: one side-by-side stereo camera (many USB stereo cameras deliver both sensors in one
// frame, left image beside the right one), or a recording of one. The input is opened by
// open_video_source(), so any registered camera backend works, and paces itself; each frame is
// split down the middle. Both halves share one capture time: one sensor readout.

#include <string>

#include "details/video_backends.hpp"

namespace sigtrack::sources::details {
namespace {

class SideBySideSource final : public StereoSource {
 public:
  SideBySideSource(const InputUri& uri, const StereoSourceOptions& options, clock::Clock& clock)
      : text_(uri.text) {
    if (uri.parts.size() != 1) throw SourceError(text_ + ": expected one input, sbs:INPUT");
    InputUri inner;
    try {
      inner = parse_input_uri(uri.parts[0]);
    } catch (const std::invalid_argument& e) {
      throw SourceError(text_ + ": " + e.what());
    }
    frames_ = open_video_source(inner, options, clock);
    const auto full = frames_->size();
    if (full.width < 2 || full.width % 2 != 0) {
      throw SourceError(text_ + ": frames are " + size_text(full.width, full.height) +
                        "; a side-by-side frame has an even width (left half, then right half)");
    }
    half_ = cv::Size(full.width / 2, full.height);
  }

  std::optional<StereoFramePair> read() override {
    auto frame = frames_->read();
    if (!frame) return std::nullopt;
    StereoFramePair pair;
    pair.index = frame->index;
    pair.capture_time_ns = frame->capture_time_ns;
    // Copies, not views: a camera backend may reuse its buffer for the next frame.
    pair.left = frame->image(cv::Rect(0, 0, half_.width, half_.height)).clone();
    pair.right = frame->image(cv::Rect(half_.width, 0, half_.width, half_.height)).clone();
    return pair;
  }

  double fps() const override { return frames_->fps(); }
  cv::Size size() const override { return half_; }
  std::string describe() const override { return "side-by-side halves of " + frames_->describe(); }

 private:
  std::string text_;
  std::unique_ptr<VideoSource> frames_;
  cv::Size half_;
};

}  // namespace

std::unique_ptr<StereoSource> open_side_by_side_source(const InputUri& uri,
                                                       const StereoSourceOptions& options,
                                                       clock::Clock& clock) {
  return std::make_unique<SideBySideSource>(uri, options, clock);
}

}  // namespace sigtrack::sources::details
