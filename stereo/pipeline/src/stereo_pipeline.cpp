#include "sigtrack/stereo/stereo_pipeline.hpp"

#include <fmt/format.h>

namespace sigtrack::stereo {

StereoConfig load_stereo_config(const config::Section& stereo) {
  StereoConfig c;
  c.rig = load_rig_config(stereo.section("rig"));
  c.disparity = load_disparity_config(stereo.section("disparity"));
  c.objects = load_objects_config(stereo);
  c.objects.validate();
  c.chessboard = load_chessboard_options(stereo.section("calibration"));
  if (const auto a = stereo.section("calibration").optional_section("affine")) {
    c.affine.max_features = a->get_in_range<int>("max_features", c.affine.max_features, 10, 100000);
    c.affine.min_matches = a->get_in_range<int>("min_matches", c.affine.min_matches, 3, 100000);
    c.affine.ransac_threshold_px =
        a->get_in_range<double>("ransac_threshold_px", c.affine.ransac_threshold_px, 0.01, 100.0);
  }
  return c;
}

StereoCalibration resolve_calibration(const RigConfig& rig, cv::Size image_size) {
  if (!rig.calibration_file.empty()) return read_calibration_file(rig.calibration_file);
  return fallback_calibration(rig, image_size);
}

StereoPipeline::StereoPipeline(const StereoConfig& config, StereoCalibration calibration)
    : config_(config), rectifier_(std::move(calibration)), matcher_(config.disparity) {
  config_.objects.validate();
}

std::string StereoPipeline::describe() const {
  const auto& r = rig();
  const auto& cal = rectifier_.calibration();
  return fmt::format(
      "rig {} {}x{}, f {:.1f} px, baseline {:.3f} m{}; {}; column {} of DM_2D, runs within "
      "max({} px, {:.0f} %), {}..{} m wide, {}..{} m away",
      model_name(cal.model), cal.image_size.width, cal.image_size.height, r.camera().fx_px(),
      r.rig.baseline_m(),
      cal.rms_reprojection_px >= 0 ? fmt::format(" (RMS {:.3f} px)", cal.rms_reprojection_px) : "",
      stereo::describe(config_.disparity),
      config_.objects.column_statistic == ColumnStatistic::kMedian ? "median" : "mean",
      config_.objects.similar_px, 100.0 * config_.objects.similar_fraction,
      config_.objects.min_width_m, config_.objects.max_width_m, config_.objects.min_distance_m,
      config_.objects.max_distance_m);
}

v1::StereoObject to_message(const LengthwiseObject& o) {
  v1::StereoObject m;
  m.set_distance_m(o.distance_m);
  m.set_azimuth_deg(o.azimuth_deg);
  m.set_width_m(o.width_m);
  m.set_disparity_px(o.disparity_px);
  m.set_elevation_deg(o.elevation_deg);
  m.set_depth_m(o.depth_m);
  m.set_x_m(o.position_m.x_m);
  m.set_y_m(o.position_m.y_m);
  m.set_z_m(o.position_m.z_m);
  m.set_centre_u_px(o.centre_u_px);
  m.set_centre_v_px(o.centre_v_px);
  m.set_first_column_px(static_cast<std::uint32_t>(o.segment.first_column));
  m.set_last_column_px(static_cast<std::uint32_t>(o.segment.last_column));
  m.set_support(o.support);
  return m;
}

v1::StereoFrame StereoPipeline::process(const cv::Mat& left, const cv::Mat& right,
                                        clock::Nanos capture_time_ns, std::uint64_t frame_index) {
  if (left.empty() || right.empty())
    throw std::invalid_argument(fmt::format("frame pair {}: an empty image", frame_index));
  try {
    rectifier_.rectify(left, right, left_rect_, right_rect_);
    matcher_.compute(left_rect_, right_rect_, disparity_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("frame pair {}: {}", frame_index, e.what()));
  }
  trace_ = {};
  objects_ = find_lengthwise_objects(disparity_, rig(), config_.objects, &trace_);
  v1::StereoFrame frame;
  frame.mutable_header()->set_capture_time_ns(capture_time_ns);
  frame.mutable_header()->set_local_capture_time_ns(capture_time_ns);
  frame.set_frame_index(frame_index);
  frame.set_image_width_px(static_cast<std::uint32_t>(disparity_.cols));
  frame.set_image_height_px(static_cast<std::uint32_t>(disparity_.rows));
  frame.set_valid_fraction(matcher_.valid_fraction());
  for (const auto& o : objects_) *frame.add_objects() = to_message(o);
  ++stats_.pairs;
  stats_.objects += objects_.size();
  if (!objects_.empty()) ++stats_.pairs_with_objects;
  return frame;
}

}  // namespace sigtrack::stereo
