// images: a folder of still images read with cv::imread, in natural order (2.png before 10.png),
// as a camera at a fixed frame rate.

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "details/video_backends.hpp"
#include "details/natural_order.hpp"
#include "details/pacer.hpp"
#include "sigtrack/sources/recording_time.hpp"

namespace sigtrack::sources::details {
namespace {

// Still-image formats Debian's OpenCV decodes; other files in the folder are not frames.
bool is_image_file(const std::filesystem::path& p) {
  static constexpr std::array<std::string_view, 16> kExtensions{
      ".png", ".jpg", ".jpeg", ".jpe",  ".bmp",  ".dib", ".pgm", ".ppm",
      ".pbm", ".pnm", ".tif",  ".tiff", ".webp", ".jp2", ".exr", ".hdr"};
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end();
}

class ImageFolderSource final : public VideoSource {
 public:
  ImageFolderSource(const InputUri& uri, const VideoSourceOptions& options, clock::Clock& clock)
      : text_(uri.text),
        fps_(options.fps.value_or(kDefaultImageFolderFps)),
        imread_flags_(options.imread_flags),
        pacer_(options.pace, clock) {
    const std::filesystem::path dir(uri.target);
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw SourceError(text_ + ": no such folder");
    if (!valid_fps(fps_)) throw SourceError(text_ + ": fps must be > 0");
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.is_regular_file(ec) && is_image_file(entry.path())) files_.push_back(entry.path());
    }
    if (ec) throw SourceError(text_ + ": cannot list the folder: " + ec.message());
    if (files_.empty()) {
      throw SourceError(text_ +
                        ": no image files (.png, .jpg, .pgm, .bmp, .tif, ...) in the folder");
    }
    std::sort(files_.begin(), files_.end(), [](const auto& a, const auto& b) {
      return natural_less(a.filename().string(), b.filename().string());
    });
    times_ = recording_times(dir, options.start_time_ns);
    if (!times_.frame_times_ns.empty() && times_.frame_times_ns.size() != files_.size()) {
      throw SourceError(text_ + ": its sidecar lists " +
                        std::to_string(times_.frame_times_ns.size()) + " frame times but the " +
                        "folder has " + std::to_string(files_.size()) + " images");
    }
    first_ = load(0);
    size_ = first_.size();
  }

  std::optional<VideoFrame> read() override {
    if (next_index_ >= files_.size()) return std::nullopt;
    VideoFrame frame;
    frame.index = next_index_;
    if (next_index_ == 0) {
      frame.image = std::move(first_);
    } else {
      frame.image = load(next_index_);
      if (frame.image.size() != size_) {
        throw SourceError(text_ + ": image '" + files_[next_index_].string() + "' is " +
                          size_text(frame.image.cols, frame.image.rows) +
                          " but the folder's first image is " +
                          size_text(size_.width, size_.height));
      }
    }
    frame.capture_time_ns =
        times_.start_time_ns + (times_.frame_times_ns.empty()
                                    ? frame_offset_from_fps_ns(next_index_, fps_)
                                    : times_.frame_times_ns[next_index_]);
    ++next_index_;
    pacer_.wait_until(frame.capture_time_ns);
    return frame;
  }

  double fps() const override { return fps_; }
  cv::Size size() const override { return size_; }

  std::string describe() const override {
    return text_ + " (" + std::to_string(files_.size()) + " images, " +
           size_text(size_.width, size_.height) + ", " + std::to_string(fps_) + " fps)";
  }

 private:
  cv::Mat load(std::size_t i) const {
    cv::Mat image = cv::imread(files_[i].string(), imread_flags_);
    if (image.empty()) {
      throw SourceError(text_ + ": cannot read image '" + files_[i].string() + "'");
    }
    return image;
  }

  std::string text_;
  double fps_;
  int imread_flags_;
  Pacer pacer_;
  std::vector<std::filesystem::path> files_;
  RecordingTimes times_;
  cv::Mat first_;
  cv::Size size_;
  std::size_t next_index_ = 0;
};

}  // namespace

std::unique_ptr<VideoSource> open_image_folder_source(const InputUri& uri,
                                                      const VideoSourceOptions& options,
                                                      clock::Clock& clock) {
  return std::make_unique<ImageFolderSource>(uri, options, clock);
}

}  // namespace sigtrack::sources::details
