// Real-time factor of the camera and stereo renderers on one thread: renders the bundled paper-2
// scene's frames (body turning and standing still, people walking) and prints seconds of video
// per second of CPU. Usage: bench_sim_video [scene.yaml] [seconds of scene to render]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "sigtrack/sim/video.hpp"

namespace sim = sigtrack::sim;

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core: the figure the issue asks for
  const std::string path =
      argc > 1 ? argv[1]
               : std::string(SIGTRACK_SOURCE_DIR) + "/config/scenes/paper2-two-speakers.yaml";
  const sim::Scene scene = sim::load_scene(path);
  const double seconds = argc > 2 ? std::atof(argv[2]) : scene.duration_s;
  const auto faces = sim::FaceImages::load(scene);
  std::vector<double> times;
  for (double t : sim::frame_times_s(scene)) {
    if (t < seconds) times.push_back(t);
  }
  const double video_s = static_cast<double>(times.size()) / scene.robot.camera.fps;
  using Clock = std::chrono::steady_clock;
  // CPU time of this thread: the machine is shared, so wall time would count other people's work.
  const auto cpu_s = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  std::size_t checksum = 0;  // keeps the frames alive for the optimiser

  sim::VideoRenderer camera(scene, faces);
  auto t0 = Clock::now();
  double c0 = cpu_s();
  cv::Mat frame;
  for (double t : times) {
    camera.camera_frame(t, sim::body_yaw_at(scene, t), frame);
    checksum += frame.at<uchar>(0, 0);
  }
  const double camera_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double camera_s = cpu_s() - c0;

  sim::VideoRenderer stereo(scene, faces);
  t0 = Clock::now();
  sim::StereoFrame pair;
  for (double t : times) {
    stereo.stereo_frame(t, sim::body_yaw_at(scene, t), pair);
    checksum += pair.left.at<uchar>(0, 0);
  }
  const double stereo_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double stereo_s = cpu_s() - c0;

  std::printf("scene %s: %zu frames %dx%d at %.0f fps (%.1f s of video), 1 thread\n", path.c_str(),
              times.size(), scene.robot.camera.width_px, scene.robot.camera.height_px,
              scene.robot.camera.fps, video_s);
  const double n = static_cast<double>(times.size());
  std::printf("camera: %.3f s CPU (%.3f s wall), %.2f ms/frame, %.1fx real time\n", camera_s,
              camera_wall_s, 1e3 * camera_s / n, video_s / camera_s);
  std::printf(
      "stereo (left+right+disparity): %.3f s CPU (%.3f s wall), %.2f ms/frame, "
      "%.1fx real time\n",
      stereo_s, stereo_wall_s, 1e3 * stereo_s / n, video_s / stereo_s);
  // The batch-mode writers as sig-scene runs them: rendering plus MJPG encoding plus PNG files.
  if (seconds >= scene.duration_s) {
    const auto dir = std::filesystem::temp_directory_path() / "bench_sim_video";
    std::filesystem::create_directories(dir);
    c0 = cpu_s();
    sim::write_camera_video(scene, faces, dir / "camera.avi");
    const double write_camera_s = cpu_s() - c0;
    c0 = cpu_s();
    sim::write_stereo_videos(scene, faces, dir / "left.avi", dir / "right.avi", dir / "disparity");
    const double write_stereo_s = cpu_s() - c0;
    std::printf("write_camera_video (render + MJPG): %.3f s CPU, %.1fx real time\n", write_camera_s,
                video_s / write_camera_s);
    std::printf(
        "write_stereo_videos (render + 2 MJPG + disparity PNGs): %.3f s CPU, %.1fx real time\n",
        write_stereo_s, video_s / write_stereo_s);
    std::filesystem::remove_all(dir);
  }
  std::printf("(checksum %zu)\n", checksum);
  return 0;
}
