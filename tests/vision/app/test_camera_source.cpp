// The live-camera backend (common/src/sources/opencv_camera_source.cpp). This machine has no
// camera: the tests cover the registration and every way opening fails, with its message.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/sources/video_source.hpp"

namespace sigtrack::sources {
namespace {

using ::testing::HasSubstr;

std::string open_error(const std::string& uri) {
  clock::SteadyClock clock;
  try {
    (void)open_video_source(parse_input_uri(uri), {}, clock);
  } catch (const SourceError& e) {
    return e.what();
  }
  return "opened";
}

TEST(CameraSource, IsRegisteredForCameraAndV4l2) {
  EXPECT_TRUE(has_video_backend(InputUri::Scheme::kCamera));
  EXPECT_TRUE(has_video_backend(InputUri::Scheme::kV4l2));
}

TEST(CameraSource, AMissingCameraSaysWhichDevice) {
  const auto e = open_error("camera:57");
  EXPECT_THAT(e, HasSubstr("camera:57"));
  EXPECT_THAT(e, HasSubstr("no camera at /dev/video57"));
  EXPECT_THAT(open_error("v4l2:/dev/video57"), HasSubstr("no camera at /dev/video57"));
}

TEST(CameraSource, ADeviceThatIsNotACameraIsRefused) {
  EXPECT_THAT(open_error("v4l2:/tmp"), HasSubstr("is not a video device"));
  // A character device that is not a V4L2 capture device.
  EXPECT_THAT(open_error("v4l2:/dev/null"), HasSubstr("does not open as a V4L2 camera"));
}

}  // namespace
}  // namespace sigtrack::sources
