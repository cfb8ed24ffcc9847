#pragma once
// The real data the Vision tests use (DATA.md): the ORL faces, the YuNet model, the cascades.
// Missing data is a test failure naming what is missing, never a silent pass.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "sigtrack/sim/scene.hpp"

namespace sigtrack::vision::testing {

inline std::filesystem::path data_dir() {
  const auto d = sim::default_data_dir();
  if (d.empty()) {
    throw std::runtime_error("no data folder: set SIG_DATA_DIR or put ../shared beside the repo");
  }
  return d;
}

inline std::filesystem::path orl_dir() {
  const auto d = data_dir() / "data" / "orl_faces";
  std::error_code ec;
  if (!std::filesystem::is_directory(d / "s1", ec)) {
    throw std::runtime_error("the ORL faces are missing: expected " + d.string() +
                             "/s1..s40 (DATA.md)");
  }
  return d;
}

// ORL image `index` (1..10) of subject `subject` (1..40), as read by cv::imread.
inline cv::Mat orl_image(int subject, int index, int flags = cv::IMREAD_GRAYSCALE) {
  const auto p = orl_dir() / ("s" + std::to_string(subject)) / (std::to_string(index) + ".pgm");
  cv::Mat m = cv::imread(p.string(), flags);
  if (m.empty()) throw std::runtime_error("cannot read " + p.string());
  return m;
}

inline std::filesystem::path yunet_model() {
  const auto p = data_dir() / "models" / "yunet_320.onnx";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    throw std::runtime_error("the YuNet model is missing: expected " + p.string() + " (DATA.md)");
  }
  return p;
}

inline std::filesystem::path haar_cascade() {
  const std::filesystem::path p =
      "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) {
    throw std::runtime_error(p.string() + " is missing: install the Debian package opencv-data");
  }
  return p;
}

inline std::filesystem::path source_dir() {
  const char* s = std::getenv("SIGTRACK_SOURCE_DIR");
  if (s == nullptr) throw std::runtime_error("SIGTRACK_SOURCE_DIR is not set (run through ctest)");
  return s;
}

}  // namespace sigtrack::vision::testing
