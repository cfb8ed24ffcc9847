#include "sigtrack/viewer/outputs.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace sigtrack::viewer {

namespace fs = std::filesystem;

bool display_available() {
  const char* d = std::getenv("DISPLAY");
  return d != nullptr && *d != '\0';
}

PngWriter::PngWriter(fs::path dir, std::string stem)
    : dir_(std::move(dir)), stem_(std::move(stem)) {}

fs::path PngWriter::write(const cv::Mat& frame) {
  return write_as(frame, fmt::format("{}-{:06d}.png", stem_, next_++));
}

fs::path PngWriter::write_as(const cv::Mat& frame, const std::string& name) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create " + dir_.string() + ": " + ec.message());
  const fs::path path = dir_ / name;
  if (!cv::imwrite(path.string(), frame)) throw std::runtime_error("cannot write " + path.string());
  ++written_;
  return path;
}

struct VideoOutput::Impl {
  cv::VideoWriter writer;
};

namespace {

int fourcc_code(const std::string& f) { return cv::VideoWriter::fourcc(f[0], f[1], f[2], f[3]); }

}  // namespace

VideoOutput::VideoOutput(const fs::path& path, double fps, cv::Size frame_size,
                         const std::string& fourcc, const std::string& fallback_fourcc)
    : impl_(std::make_unique<Impl>()), path_(path), fourcc_(fourcc), size_(frame_size) {
  if (fourcc.size() != 4 || fallback_fourcc.size() != 4)
    throw std::invalid_argument("a FOURCC has four characters");
  if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
  // An .avi asked for takes the fallback codec at once: MJPG is what AVI players expect.
  const bool avi = path.extension() == ".avi" || path.extension() == ".AVI";
  if (avi) fourcc_ = fallback_fourcc;
  if (impl_->writer.open(path.string(), cv::CAP_FFMPEG, fourcc_code(fourcc_), fps, frame_size))
    return;
  if (!avi) {
    path_ = fs::path(path).replace_extension(".avi");
    fourcc_ = fallback_fourcc;
    note_ = fmt::format(
        "cannot write {} with FOURCC {} (this OpenCV/FFmpeg build has no such encoder); writing "
        "{} with {} instead",
        path.string(), fourcc, path_.string(), fallback_fourcc);
    if (impl_->writer.open(path_.string(), cv::CAP_FFMPEG, fourcc_code(fourcc_), fps, frame_size))
      return;
    // OpenCV's own MJPG writer needs no FFmpeg at all.
    if (impl_->writer.open(path_.string(), cv::CAP_OPENCV_MJPEG, fourcc_code("MJPG"), fps,
                           frame_size)) {
      fourcc_ = "MJPG";
      return;
    }
  }
  throw std::runtime_error(fmt::format("cannot open a video writer for {} ({} nor {} works)",
                                       path.string(), fourcc, fallback_fourcc));
}

VideoOutput::~VideoOutput() { close(); }

void VideoOutput::write(const cv::Mat& frame) {
  if (!impl_->writer.isOpened()) throw std::runtime_error("video " + path_.string() + " is closed");
  if (frame.size() == size_) {
    impl_->writer.write(frame);
  } else {
    cv::Mat resized;
    cv::resize(frame, resized, size_, 0, 0, cv::INTER_AREA);
    impl_->writer.write(resized);
  }
  ++frames_;
}

void VideoOutput::close() {
  if (impl_ && impl_->writer.isOpened()) impl_->writer.release();
}

ViewerWindow::ViewerWindow(std::string title) : title_(std::move(title)) {
  if (!display_available()) throw std::runtime_error("no X display: DISPLAY is not set");
  // GUI_NORMAL: the picture only, without highgui's Qt tool bar and status bar.
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
}

ViewerWindow::~ViewerWindow() {
  try {
    cv::destroyWindow(title_);
    cv::waitKey(1);
  } catch (const cv::Exception&) {
    // The window may already be gone (closed by the user).
  }
}

bool ViewerWindow::show(const cv::Mat& frame, int wait_ms) {
  if (shown_ && cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1) return false;
  cv::imshow(title_, frame);
  shown_ = true;
  const int key = cv::waitKey(std::max(1, wait_ms));
  return key != 'q' && key != 27;
}

}  // namespace sigtrack::viewer
