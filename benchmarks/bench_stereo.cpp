// Frame pairs per second of the Stereo Vision module (stereo/, issue 7) at 640×480 with 64
// disparities, on one core (cv::setNumThreads(1): OpenCV's matchers otherwise split the image
// over every core): the disparity map alone (StereoBM, StereoSGBM) and the whole pipeline (ideal
// rectification, disparity with masking, column median, segments, centre of gravity,
// triangulation), plus the pipeline at config/stereo.yaml's 96 disparities. The pair is a
// simulated scene (sim/video: a person at 2 m in the bundled room). Parameters are
// config/stereo.yaml's with the search range set. "items_per_second" = frame pairs per second;
// paper 2's stereo cycle is 50 ms (20 pairs/s).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <string>

#include "sigtrack/config/config.hpp"
#include "sigtrack/sim/scene.hpp"
#include "sigtrack/sim/video.hpp"
#include "sigtrack/stereo/stereo_pipeline.hpp"

namespace {

using namespace sigtrack;

const char* const kScene = R"(duration_s: 1
seed: 3
room: {size_m: [6.0, 5.0, 2.7], rt60_s: 0.3, noise_level_db: 30}
robot:
  position_m: [1.0, 2.5]
  head_height_m: 1.2
  yaw_limits_deg: [-90, 90]
  initial_yaw_deg: 0
  head: {model: sphere, sphere_radius_m: 0.09}
  mics: {left_ear: [0, 0.09, 0], right_ear: [0, -0.09, 0], inner_left: [-0.04, 0.05, -0.02],
         inner_right: [-0.04, -0.05, -0.02]}
  camera: {width_px: 640, height_px: 480, hfov_deg: 60, fps: 10}
  stereo: {baseline_m: 0.12}
people:
  - name: a
    face_images: [$SIG_DATA_DIR/data/orl_faces/s1/6.pgm]
    voice: [/usr/share/sounds/alsa/Front_Center.wav]
    face_width_m: 0.16
    f0_hz: 120
    head_height_m: 1.6
    trajectory: [{t_s: 0, x_m: 3.0, y_m: 2.7}]
    speaking: []
    looking_away: []
    arm_out: []
body_yaw: []
occluders: []
)";

struct Pair {
  sim::Scene scene;
  sim::StereoFrame frame;
};

const Pair& pair() {
  static const Pair p = [] {
    Pair q{sim::load_scene_string(kScene, "bench", "."), {}};
    q.frame = sim::render_stereo_pair(q.scene, 0.0, 0.0, sim::FaceImages::load(q.scene));
    return q;
  }();
  return p;
}

stereo::StereoConfig config(const std::string& algorithm, int num_disparities) {
  auto doc = config::load_config_file(std::string(SIGTRACK_CONFIG_DIR) + "/stereo.yaml");
  doc.apply_override("stereo.disparity.algorithm", algorithm);
  doc.apply_override("stereo.disparity.num_disparities", std::to_string(num_disparities));
  return stereo::load_stereo_config(doc.root().section("stereo"));
}

void disparity(benchmark::State& state, const std::string& algorithm) {
  cv::setNumThreads(1);
  stereo::DisparityMatcher m(config(algorithm, static_cast<int>(state.range(0))).disparity);
  const auto& p = pair();
  cv::Mat d;
  for (auto _ : state) {
    m.compute(p.frame.left, p.frame.right, d);
    benchmark::DoNotOptimize(d.data);
  }
  state.SetItemsProcessed(state.iterations());
}

void pipeline(benchmark::State& state, const std::string& algorithm) {
  cv::setNumThreads(1);
  const auto& p = pair();
  stereo::StereoPipeline pl(config(algorithm, static_cast<int>(state.range(0))),
                            stereo::ideal_calibration({640, 480}, 60.0, 0.12));
  std::size_t objects = 0;
  for (auto _ : state) {
    const auto e = pl.process(p.frame.left, p.frame.right, 0, 0);
    objects += static_cast<std::size_t>(e.objects_size());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["objects_per_pair"] =
      static_cast<double>(objects) / static_cast<double>(state.iterations());
}

void BM_Disparity_StereoBM(benchmark::State& s) { disparity(s, "bm"); }
void BM_Disparity_StereoSGBM(benchmark::State& s) { disparity(s, "sgbm"); }
void BM_Pipeline_StereoBM(benchmark::State& s) { pipeline(s, "bm"); }
void BM_Pipeline_StereoSGBM(benchmark::State& s) { pipeline(s, "sgbm"); }

BENCHMARK(BM_Disparity_StereoBM)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Disparity_StereoSGBM)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pipeline_StereoBM)->Arg(64)->Arg(96)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pipeline_StereoSGBM)->Arg(64)->Arg(96)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
