// pair:LEFT,RIGHT: two camera inputs read in lock-step, frames paired by index. Each side is
// opened by open_video_source() (so any registered camera backend works) unpaced; the pair paces.

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "details/video_backends.hpp"
#include "details/pacer.hpp"

namespace sigtrack::sources::details {
namespace {

class PairSource final : public StereoSource {
 public:
  PairSource(const InputUri& uri, const StereoSourceOptions& options, clock::Clock& clock)
      : text_(uri.text), pacer_(options.pace, clock) {
    if (uri.parts.size() != 2) {
      throw SourceError(text_ + ": expected two sides, pair:LEFT,RIGHT");
    }
    auto side_options = options;
    side_options.pace = Pace::kFast;
    const std::array<const char*, 2> names{"left", "right"};
    for (std::size_t i = 0; i < 2; ++i) {
      InputUri side;
      try {
        side = parse_input_uri(uri.parts[i]);
      } catch (const std::invalid_argument& e) {
        throw SourceError(text_ + ": " + names[i] + " side: " + e.what());
      }
      sides_[i] = open_video_source(side, side_options, clock);
    }
    const auto left_size = sides_[0]->size(), right_size = sides_[1]->size();
    if (left_size != right_size) {
      throw SourceError(text_ + ": the left images are " +
                        size_text(left_size.width, left_size.height) + " but the right are " +
                        size_text(right_size.width, right_size.height));
    }
    // Two cameras of one rig run at one rate; 0.1 % allows for rounding in container headers.
    const double lf = sides_[0]->fps(), rf = sides_[1]->fps();
    if (std::abs(lf - rf) > 1e-3 * std::max(lf, rf)) {
      throw SourceError(text_ + ": the left side runs at " + std::to_string(lf) +
                        " fps but the right at " + std::to_string(rf) + " fps");
    }
  }

  std::optional<StereoFramePair> read() override {
    auto left = sides_[0]->read();
    auto right = sides_[1]->read();
    if (!left && !right) return std::nullopt;
    if (!left || !right) {
      throw SourceError(text_ + ": the " + std::string(left ? "right" : "left") +
                        " side ended after " + std::to_string(next_index_) +
                        " frames but the other has more");
    }
    StereoFramePair pair;
    pair.index = next_index_++;
    pair.capture_time_ns = left->capture_time_ns;
    pair.left = std::move(left->image);
    pair.right = std::move(right->image);
    pacer_.wait_until(pair.capture_time_ns);
    return pair;
  }

  double fps() const override { return sides_[0]->fps(); }
  cv::Size size() const override { return sides_[0]->size(); }

  std::string describe() const override {
    return "pair of " + sides_[0]->describe() + " and " + sides_[1]->describe();
  }

 private:
  std::string text_;
  Pacer pacer_;
  std::array<std::unique_ptr<VideoSource>, 2> sides_;
  std::uint64_t next_index_ = 0;
};

}  // namespace

std::unique_ptr<StereoSource> open_pair_source(const InputUri& uri,
                                               const StereoSourceOptions& options,
                                               clock::Clock& clock) {
  return std::make_unique<PairSource>(uri, options, clock);
}

}  // namespace sigtrack::sources::details
