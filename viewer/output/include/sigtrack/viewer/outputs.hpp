#pragma once
// Where the viewer's frames go (the I/O part): PNG files, a video file (cv::VideoWriter) and an
// X window (OpenCV highgui). The charts themselves are drawn by the render part.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace sigtrack::viewer {

// True when an X display is named ($DISPLAY set and not empty).
bool display_available();

// PNG files in one folder (created on first use), named <stem>-<6-digit number>.png.
class PngWriter {
 public:
  explicit PngWriter(std::filesystem::path dir, std::string stem = "viewer");
  // Writes the next numbered PNG and returns its path; throws std::runtime_error naming the path.
  std::filesystem::path write(const cv::Mat& frame);
  // Writes `name` (e.g. "final.png") in the folder.
  std::filesystem::path write_as(const cv::Mat& frame, const std::string& name);
  std::uint64_t written() const { return written_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::string stem_;
  std::uint64_t next_ = 0;
  std::uint64_t written_ = 0;
};

// A video of the run. Debian 12's OpenCV 4.6 writes through FFmpeg: "mp4v" into .mp4 and "MJPG"
// into .avi both work there (checked by tests/viewer/output); if the first choice cannot be
// opened (no encoder for it in this build), the writer falls back to the fallback FOURCC in a
// file of the same stem with the .avi extension and says so in note().
class VideoOutput {
 public:
  // Throws std::runtime_error when neither the first choice nor the fallback opens.
  VideoOutput(const std::filesystem::path& path, double fps, cv::Size frame_size,
              const std::string& fourcc, const std::string& fallback_fourcc);
  ~VideoOutput();
  VideoOutput(const VideoOutput&) = delete;
  VideoOutput& operator=(const VideoOutput&) = delete;

  // Frames of another size are resized to the video's size.
  void write(const cv::Mat& frame);
  void close();
  // The file actually written (differs from the one asked for after a fallback).
  const std::filesystem::path& path() const { return path_; }
  const std::string& fourcc() const { return fourcc_; }
  // Empty, or why the fallback was taken.
  const std::string& note() const { return note_; }
  std::uint64_t frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  std::string fourcc_;
  std::string note_;
  cv::Size size_;
  std::uint64_t frames_ = 0;
};

// An X window through OpenCV highgui. Call show() from one thread (the one that created it).
class ViewerWindow {
 public:
  // Throws std::runtime_error when no display is available.
  explicit ViewerWindow(std::string title);
  ~ViewerWindow();
  ViewerWindow(const ViewerWindow&) = delete;
  ViewerWindow& operator=(const ViewerWindow&) = delete;
  // Shows the frame and handles window events for `wait_ms` (at least 1). Returns false once the
  // user closed the window or pressed q / Esc.
  bool show(const cv::Mat& frame, int wait_ms = 1);

 private:
  std::string title_;
  bool shown_ = false;
};

}  // namespace sigtrack::viewer
