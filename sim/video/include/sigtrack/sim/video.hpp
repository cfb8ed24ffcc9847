#pragma once
// Camera and stereo video of a scene (issue 3): a textured box room seen from the robot's camera,
// each person as a body and a head at their depth (the ORL face image when they face the robot,
// the back of the head when they look away), occluders, optional lighting changes; the stereo
// pair rendered from two cameras ±baseline/2 along the body's y axis, so disparity = f·B/Z holds
// by construction, and its ground-truth disparity.
//
// Every surface is shaded by depth test (nearer wins), textured in its own coordinates (metres on
// the wall, on the occluder, on the person), so the left and right views see the same texture
// shifted by the disparity, as block matching expects. People are fronto-parallel cut-outs at the
// depth of their head point (a person is thin against their distance); walls, floor, ceiling and
// occluders are ray-cast per column (the camera does not pitch, so a vertical surface has one depth
// per column). The tops of occluders are not drawn.
//
// Deterministic: textures, colours and sensor noise come from the scene's seed only.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "sigtrack/sim/scene.hpp"

namespace sigtrack::sim {

struct VideoOptions {
  // Slow global lighting change: gain 1 + lighting_depth · sin(2π t / lighting_period_s).
  bool lighting_changes = false;
  double lighting_depth = 0.25;
  double lighting_period_s = 8.0;
  // Additive sensor noise, standard deviation in grey levels (0 = none).
  double sensor_noise_sigma = 2.0;
  // A person's face image changes every this many seconds (cycling through face_images).
  double face_image_period_s = 2.0;
};

// The people's face images (ORL 92×112 grey), loaded once; per_person[i] for scene.people[i].
struct FaceImages {
  std::vector<std::vector<cv::Mat>> per_person;
  // Throws std::runtime_error naming a file that does not load.
  static FaceImages load(const Scene& scene);
};

// Shapes of a person, metres (shared by the renderer and tests).
inline constexpr double kBodyWidth_m = 0.45;
inline constexpr double kArmLength_m = 0.65;
// The ORL images are 92×112: the pasted face is face_width_m wide and this much taller.
inline constexpr double kFaceAspect = 112.0 / 92.0;

struct StereoFrame {
  cv::Mat left, right;  // CV_8UC3 BGR
  cv::Mat disparity;    // CV_32F, pixels, aligned with the left image (u_left − u_right)
};

// Holds the textures, colours and noise made from the scene's seed; renders frames at any time
// and body yaw (closed loop: the yaw comes from the motor).
class VideoRenderer {
 public:
  VideoRenderer(const Scene& scene, FaceImages faces, VideoOptions options = {});
  ~VideoRenderer();
  VideoRenderer(const VideoRenderer&) = delete;
  VideoRenderer& operator=(const VideoRenderer&) = delete;

  // The single camera (at the head centre), CV_8UC3 BGR of the scene's camera size.
  cv::Mat camera_frame(double t_s, double body_yaw_deg);
  // The left and right cameras and the left camera's ground-truth disparity.
  StereoFrame stereo_frame(double t_s, double body_yaw_deg);
  // The same into existing images, reusing their buffers when they have the size already (so a
  // caller that still holds an earlier frame's header sees it overwritten).
  void camera_frame(double t_s, double body_yaw_deg, cv::Mat& out);
  void stereo_frame(double t_s, double body_yaw_deg, StereoFrame& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot forms of the above (they build a renderer each call: use VideoRenderer for many frames).
cv::Mat render_camera_frame(const Scene& scene, double t_s, double body_yaw_deg,
                            const FaceImages& faces, const VideoOptions& options = {});
StereoFrame render_stereo_pair(const Scene& scene, double t_s, double body_yaw_deg,
                               const FaceImages& faces, const VideoOptions& options = {});

// Frame k is at k / fps for every k with k / fps < duration_s.
std::vector<double> frame_times_s(const Scene& scene);

// "<video>.time.yaml" beside a video or image folder: start_time_ns 0 and one time per frame, in
// the format sources::read_sidecar() reads.
void write_frame_times_sidecar(const std::filesystem::path& recording,
                               const std::vector<double>& times_s);

// The open-loop camera video (body yaw from the scene's key-frames, as in the truth file): MJPG in
// an .avi (OpenCV's FFmpeg backend) and its sidecar. Returns the number of frames written. Throws
// std::runtime_error when the file cannot be written.
std::size_t write_camera_video(const Scene& scene, const FaceImages& faces,
                               const std::filesystem::path& path, const VideoOptions& options = {});

// Both stereo videos with their sidecars and, when disparity_dir is not empty, the ground-truth
// disparity of each frame as 16-bit PNG <disparity_dir>/<frame index, 6 digits>.png holding
// round(16 · disparity) (OpenCV's fixed-point convention; 0 = none) with disparity_dir's sidecar.
std::size_t write_stereo_videos(const Scene& scene, const FaceImages& faces,
                                const std::filesystem::path& left_path,
                                const std::filesystem::path& right_path,
                                const std::filesystem::path& disparity_dir,
                                const VideoOptions& options = {});

}  // namespace sigtrack::sim
