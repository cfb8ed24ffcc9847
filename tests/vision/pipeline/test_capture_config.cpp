// The camera capture request (face.capture: width_px, height_px, fps) from the config to the
// VideoSourceOptions the camera backend reads: shipped values, overrides, absent keys, bad
// values, and inputs it must not touch.
#include <gtest/gtest.h>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_pipeline.hpp"
#include "vision_data.hpp"

namespace sigtrack::vision {
namespace {

using sources::InputUri;

config::ConfigDocument shipped() {
  return config::ConfigDocument::from_file(testing::source_dir() / "config/face.yaml");
}

CaptureConfig capture_of(const config::ConfigDocument& doc) {
  return load_vision_config(doc.root().section("face"), testing::data_dir()).capture;
}

TEST(CaptureConfig, TheShippedFileAsksForVgaAtThePapersRate) {
  const auto c = capture_of(shipped());
  EXPECT_EQ(c.width_px, 640);
  EXPECT_EQ(c.height_px, 480);
  EXPECT_EQ(c.fps, 30.0) << "paper 1, 2.2: 30 Hz";
}

TEST(CaptureConfig, ReachesTheCameraOptionsOfCameraAndV4l2Inputs) {
  auto doc = shipped();
  doc.apply_override("face.capture.width_px", "1280");
  doc.apply_override("face.capture.height_px", "720");
  doc.apply_override("face.capture.fps", "15");
  const auto c = capture_of(doc);
  for (const auto scheme : {InputUri::Scheme::kCamera, InputUri::Scheme::kV4l2}) {
    sources::VideoSourceOptions o;
    apply_capture_config(c, scheme, o);
    EXPECT_EQ(o.capture_width_px, 1280);
    EXPECT_EQ(o.capture_height_px, 720);
    EXPECT_EQ(o.fps, 15.0);
  }
}

TEST(CaptureConfig, LeavesOtherInputsAlone) {
  const auto c = capture_of(shipped());
  for (const auto scheme :
       {InputUri::Scheme::kFile, InputUri::Scheme::kImages, InputUri::Scheme::kSim}) {
    sources::VideoSourceOptions o;
    o.fps = 10.0;  // what the app set for an image folder must survive
    apply_capture_config(c, scheme, o);
    EXPECT_FALSE(o.capture_width_px.has_value());
    EXPECT_FALSE(o.capture_height_px.has_value());
    EXPECT_EQ(o.fps, 10.0);
  }
}

TEST(CaptureConfig, NullMeansTheDevicesCurrentMode) {
  const auto doc = config::ConfigDocument::from_string(
      "face:\n  capture: {width_px: ~, height_px: ~, fps: ~}\n", "capture.yaml");
  const auto c = capture_of(doc);
  EXPECT_FALSE(c.width_px.has_value());
  EXPECT_FALSE(c.height_px.has_value());
  EXPECT_FALSE(c.fps.has_value());
  sources::VideoSourceOptions o;
  apply_capture_config(c, InputUri::Scheme::kCamera, o);
  EXPECT_FALSE(o.capture_width_px.has_value());
  EXPECT_FALSE(o.fps.has_value());
}

TEST(CaptureConfig, BadValuesNameTheKey) {
  for (const char* yaml : {"face:\n  capture: {width_px: 0}\n", "face:\n  capture: {fps: -3}\n",
                           "face:\n  capture: {height_px: 48.5}\n"}) {
    const auto doc = config::ConfigDocument::from_string(yaml, "capture.yaml");
    try {
      (void)capture_of(doc);
      ADD_FAILURE() << "accepted " << yaml;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("face.capture."), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sigtrack::vision
