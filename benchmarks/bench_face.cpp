// Frames per second and per-frame latency p50/p99 of the Vision module (vision/, issue 5) at
// 640×480 with two faces, detection + identification + localization (FacePipeline::process), on
// one core (cv::setNumThreads(1)), for each detector configuration: config/face.yaml's default,
// YuNet with the small-face tiles on every frame, YuNet with the tracked mosaic, YuNet single
// pass, and the Haar cascade. "named": faces a frame whose best ID is their person.
//
// Frames: a simulated scene (sim/video, the bundled room): person a (ORL s5 image 6) at 1.5 m
// and -20 deg, person b (ORL s12 image 6) at 3 m and +15 deg, both swaying 0.2 m over the 2 s, 60
// frames rendered once and played in a loop. Database: ORL subjects 1..20 enrolled from their
// images 1..5 (so the scene's faces are held-out images of enrolled people). Prints figures; it
// asserts nothing (benchmarks never assert timing).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/video.hpp"
#include "sigtrack/vision/face_pipeline.hpp"

namespace {

using namespace sigtrack;

const char* const kScene = R"(duration_s: 2
seed: 5
room: {size_m: [6.0, 5.0, 2.7], rt60_s: 0.3, noise_level_db: 30}
robot:
  position_m: [1.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics: {left_ear: [0, 0.09, 0], right_ear: [0, -0.09, 0], inner_left: [-0.04, 0.05, -0.02],
         inner_right: [-0.04, -0.05, -0.02]}
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 30}
  stereo: {baseline_m: 0.12}
people:
  - name: a
    face_images: [$SIG_DATA_DIR/data/orl_faces/s5/6.pgm]
    voice: [/usr/share/sounds/alsa/Front_Center.wav]
    face_width_m: 0.16
    f0_hz: 200
    trajectory: [{t_s: 0, x_m: 2.410, y_m: 1.887}, {t_s: 2, x_m: 2.410, y_m: 2.087}]
    speaking: []
    looking_away: []
    arm_out: []
  - name: b
    face_images: [$SIG_DATA_DIR/data/orl_faces/s12/6.pgm]
    voice: [/usr/share/sounds/alsa/Front_Center.wav]
    face_width_m: 0.15
    f0_hz: 110
    trajectory: [{t_s: 0, x_m: 3.898, y_m: 3.376}, {t_s: 2, x_m: 3.898, y_m: 3.176}]
    speaking: []
    looking_away: []
    arm_out: []
body_yaw: []
occluders: []
)";

constexpr int kEnrolledSubjects = 20;  // ORL s1..s20, images 1..5
constexpr int kWarmupFrames = 5;
constexpr int kMeasuredFrames = 300;  // 10 s of 30 fps video
constexpr int kCascadeFrames = 60;    // the cascade takes ~0.5 s a frame

std::vector<cv::Mat> frames(const std::filesystem::path& data_dir) {
  const auto scene = sim::load_scene_string(kScene, "bench_face", ".");
  sim::VideoRenderer renderer(scene, sim::FaceImages::load(scene));
  std::vector<cv::Mat> out;
  for (double t : sim::frame_times_s(scene)) out.push_back(renderer.camera_frame(t, 0.0));
  (void)data_dir;
  return out;
}

vision::VisionConfig config(const std::string& detector, bool tiles, const std::string& strategy) {
  auto doc = config::load_config_file(std::string(SIGTRACK_CONFIG_DIR) + "/face.yaml");
  doc.apply_override("face.detection.detector", detector);
  doc.apply_override("face.detection.yunet.small_face_tiles", tiles ? "true" : "false");
  if (!strategy.empty()) doc.apply_override("face.detection.yunet.small_face_strategy", strategy);
  return vision::load_vision_config(doc.root().section("face"), sim::default_data_dir());
}

vision::FaceDatabase enrolled(const vision::VisionConfig& cfg, vision::FaceDetector& detector) {
  const auto orl = sim::default_data_dir() / "data" / "orl_faces";
  auto db = vision::empty_database(cfg.identification.crop);
  for (int s = 1; s <= kEnrolledSubjects; ++s) {
    for (int i = 1; i <= 5; ++i) {
      const auto p = orl / ("s" + std::to_string(s)) / (std::to_string(i) + ".pgm");
      const cv::Mat image = cv::imread(p.string(), cv::IMREAD_COLOR);
      if (image.empty()) throw std::runtime_error("cannot read " + p.string());
      if (auto crop = vision::still_face_crop(image, detector, cfg)) {
        db.add("s" + std::to_string(s), *crop);
      }
    }
  }
  return db;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(k, v.size() - 1)];
}

std::string g_only;

void run(const char* name, const std::string& detector, bool tiles, const std::string& strategy,
         const std::vector<cv::Mat>& video) {
  if (std::string(name).find(g_only) == std::string::npos) return;
  const auto cfg = config(detector, tiles, strategy);
  auto enrol_detector = vision::make_face_detector(cfg.detection);
  vision::FacePipeline pipeline(cfg, vision::make_face_detector(cfg.detection));
  pipeline.use_database(enrolled(cfg, *enrol_detector));
  std::vector<double> latency_ms;
  std::size_t faces = 0;
  std::size_t named = 0;  // faces whose best ID is their own person (s5 or s12)
  const int measured = detector == "cascade" ? kCascadeFrames : kMeasuredFrames;
  for (int k = 0; k < kWarmupFrames + measured; ++k) {
    const cv::Mat& f = video[static_cast<std::size_t>(k) % video.size()];
    const auto a = std::chrono::steady_clock::now();
    const auto event = pipeline.process(f, k, static_cast<std::uint64_t>(k));
    const auto b = std::chrono::steady_clock::now();
    if (k < kWarmupFrames) continue;
    latency_ms.push_back(std::chrono::duration<double, std::milli>(b - a).count());
    faces += static_cast<std::size_t>(event.faces_size());
    for (const auto& pf : pipeline.last_faces()) {
      const auto& ids = pf.identification.best;
      if (!ids.empty() && (ids.front().name == "s5" || ids.front().name == "s12")) ++named;
    }
  }
  double total_ms = 0;
  for (double v : latency_ms) total_ms += v;
  std::printf("  %-28s %6.1f fps  p50 %6.1f ms  p99 %6.1f ms  faces/frame %.2f  named %.2f  (%s)\n",
              name, 1000.0 * static_cast<double>(latency_ms.size()) / total_ms,
              percentile(latency_ms, 0.5), percentile(latency_ms, 0.99),
              static_cast<double>(faces) / static_cast<double>(latency_ms.size()),
              static_cast<double>(named) / static_cast<double>(latency_ms.size()),
              pipeline.detector().describe().c_str());
  std::fflush(stdout);
}

}  // namespace

// Optional argument: run only the configurations whose name contains it ("mosaic").
int main(int argc, char** argv) {
  try {
    g_only = argc > 1 ? argv[1] : "";
    cv::setNumThreads(1);
    const auto video = frames(sim::default_data_dir());
    std::printf(
        "sig-face FacePipeline::process, 640x480, two faces (1.5 m and 3 m), %d people enrolled, "
        "one core, %d frames\n",
        kEnrolledSubjects, kMeasuredFrames);
    run("yunet, face.yaml's default", "yunet", true, "", video);
    run("yunet + tiles every frame", "yunet", true, "tiles", video);
    run("yunet + tracked mosaic", "yunet", true, "tracked_mosaic", video);
    run("yunet single pass", "yunet", false, "", video);
    run("cascade", "cascade", false, "", video);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_face: %s\n", e.what());
    return 1;
  }
  return 0;
}
