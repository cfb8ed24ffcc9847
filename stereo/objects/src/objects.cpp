#include "sigtrack/stereo/objects.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sigtrack::stereo {

void ObjectsConfig::validate() const {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("stereo objects: " + what);
  };
  if (!(min_valid_fraction > 0.0 && min_valid_fraction <= 1.0))
    bad("columns.min_valid_fraction must be in (0, 1]");
  if (!(similar_px > 0.0) || !(similar_fraction >= 0.0))
    bad("segments.similar_px must be > 0 and similar_fraction >= 0");
  if (max_gap_px < 0) bad("segments.max_gap_px must be >= 0");
  if (!(edge_step_px > 0.0) || !(edge_step_fraction >= 0.0))
    bad("segments.edge_step_px must be > 0 and edge_step_fraction >= 0");
  if (edge_probe_px < 1) bad("segments.edge_probe_px must be >= 1");
  if (!(min_width_m >= 0.0 && max_width_m > min_width_m))
    bad("objects.max_width_m must be greater than objects.min_width_m >= 0");
  if (min_width_px < 1) bad("objects.min_width_px must be >= 1");
  if (!(min_distance_m > 0.0 && max_distance_m > min_distance_m))
    bad("objects.max_distance_m must be greater than objects.min_distance_m > 0");
}

double ObjectsConfig::similar_tolerance_px(double d) const {
  return std::max(similar_px, similar_fraction * std::abs(d));
}

double ObjectsConfig::edge_step_tolerance_px(double d) const {
  return std::max(edge_step_px, edge_step_fraction * std::abs(d));
}

ObjectsConfig load_objects_config(const config::Section& stereo) {
  ObjectsConfig c;
  c.column_statistic =
      stereo.get_choice("column_statistic", "median", {"median", "mean"}) == "median"
          ? ColumnStatistic::kMedian
          : ColumnStatistic::kMean;
  c.localise_at = stereo.get_choice("localise_at", "centre_of_gravity",
                                    {"centre_of_gravity", "segment_centre"}) == "centre_of_gravity"
                      ? LocaliseAt::kCentreOfGravity
                      : LocaliseAt::kSegmentCentre;
  if (const auto s = stereo.optional_section("columns")) {
    c.min_valid_fraction =
        s->get_in_range<double>("min_valid_fraction", c.min_valid_fraction, 1e-6, 1.0);
  }
  if (const auto s = stereo.optional_section("segments")) {
    c.similar_px = s->get_in_range<double>("similar_px", c.similar_px, 1e-3, 1000.0);
    c.similar_fraction = s->get_in_range<double>("similar_fraction", c.similar_fraction, 0.0, 1.0);
    c.max_gap_px = s->get_in_range<int>("max_gap_px", c.max_gap_px, 0, 10000);
    c.edge_step_px = s->get_in_range<double>("edge_step_px", c.edge_step_px, 1e-3, 1000.0);
    c.edge_step_fraction =
        s->get_in_range<double>("edge_step_fraction", c.edge_step_fraction, 0.0, 1.0);
    c.edge_probe_px = s->get_in_range<int>("edge_probe_px", c.edge_probe_px, 1, 1000);
  }
  if (const auto s = stereo.optional_section("objects")) {
    c.min_width_m = s->get_in_range<double>("min_width_m", c.min_width_m, 0.0, 100.0);
    c.max_width_m = s->get_in_range<double>("max_width_m", c.max_width_m, 0.0, 100.0);
    if (!(c.max_width_m > c.min_width_m))
      throw s->error("max_width_m", "expected more than min_width_m");
    c.min_width_px = s->get_in_range<int>("min_width_px", c.min_width_px, 1, 100000);
    c.min_distance_m = s->get_in_range<double>("min_distance_m", c.min_distance_m, 1e-3, 1e4);
    c.max_distance_m = s->get_in_range<double>("max_distance_m", c.max_distance_m, 1e-3, 1e4);
    if (!(c.max_distance_m > c.min_distance_m))
      throw s->error("max_distance_m", "expected more than min_distance_m");
  }
  return c;
}

std::vector<float> column_disparities(const cv::Mat& disparity, const ObjectsConfig& config) {
  CV_Assert(disparity.type() == CV_32FC1);
  const int w = disparity.cols, h = disparity.rows;
  const auto min_valid =
      static_cast<std::size_t>(std::ceil(config.min_valid_fraction * static_cast<double>(h)));
  std::vector<float> dm1d(static_cast<std::size_t>(w), kInvalidDisparity);
  std::vector<std::vector<float>> columns(static_cast<std::size_t>(w));
  for (auto& c : columns) c.reserve(static_cast<std::size_t>(h));
  // Row by row (the map's memory order), gathering each column's valid values.
  for (int v = 0; v < h; ++v) {
    const float* row = disparity.ptr<float>(v);
    for (int u = 0; u < w; ++u)
      if (!std::isnan(row[u])) columns[static_cast<std::size_t>(u)].push_back(row[u]);
  }
  for (std::size_t u = 0; u < columns.size(); ++u) {
    auto& c = columns[u];
    if (c.empty() || c.size() < min_valid) continue;
    if (config.column_statistic == ColumnStatistic::kMedian) {
      // Eq. (9): the median (for an even count, the mean of the two middle values).
      const auto mid = c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2);
      std::nth_element(c.begin(), mid, c.end());
      double m = *mid;
      if (c.size() % 2 == 0) m = 0.5 * (m + *std::max_element(c.begin(), mid));
      dm1d[u] = static_cast<float>(m);
    } else {
      double sum = 0.0;
      for (float x : c) sum += x;
      dm1d[u] = static_cast<float>(sum / static_cast<double>(c.size()));
    }
  }
  return dm1d;
}

namespace {

// Mean of up to `probe` consecutive valid values of dm1d from `from` on, stepping by `step` (±1),
// after `gap` columns without a value. `reached_border`: the scan ran off the image through
// invalid columns only (the image's edge, or the band left of the search range where no
// disparity exists).
struct Probe {
  bool reached_border = false;
  int gap = 0;
  double mean = 0.0;
};

Probe probe_side(const std::vector<float>& dm1d, int from, int step, int probe) {
  Probe p;
  const int w = static_cast<int>(dm1d.size());
  int n = 0;
  double sum = 0.0;
  int i = from;
  for (; i >= 0 && i < w && n < probe; i += step) {
    const float x = dm1d[static_cast<std::size_t>(i)];
    if (std::isnan(x)) {
      if (n > 0) break;
      ++p.gap;
      continue;
    }
    sum += x;
    ++n;
  }
  if (n > 0) p.mean = sum / n;
  // Fewer than `probe` values before the image ends: the matchers' outermost columns are
  // unreliable, so that is the border too.
  p.reached_border = n == 0 || (n < probe && (i < 0 || i >= w));
  return p;
}

// What lies beyond one end of a run. The left image is the disparity map's reference, so a
// nearer surface hides from the right camera a band just left of its left edge, as wide as the
// two disparities differ (d_near − d_far px): those columns have no value (left-right check). A
// gap left of the nearer of the two is that shadow and does not hide the step; any other stretch
// longer than max_gap leaves what is beyond the run unknown.
RunSide classify_side(const Probe& inner, const Probe& outer, bool outer_is_left, double step_px,
                      int max_gap_px) {
  if (outer.reached_border) return RunSide::kBorder;
  const double diff = outer.mean - inner.mean;  // > 0: beyond is nearer
  const bool nearer_beyond = diff > 0.0;
  // The shadow sits left of the nearer side: beyond the left end when the run is nearer, beyond
  // the right end when what is beyond is nearer.
  const bool shadow_side = outer_is_left != nearer_beyond;
  const double allowed_gap = max_gap_px + (shadow_side ? std::abs(diff) : 0.0);
  if (std::abs(diff) >= step_px && outer.gap <= allowed_gap)
    return nearer_beyond ? RunSide::kOccluded : RunSide::kInFront;
  if (outer.gap > max_gap_px) return RunSide::kBlank;
  return RunSide::kSmooth;
}

}  // namespace

std::vector<Segment> segment_similar_runs(const std::vector<float>& dm1d,
                                          const ObjectsConfig& config) {
  std::vector<Segment> runs;
  const int w = static_cast<int>(dm1d.size());
  const auto at = [&](int i) { return dm1d[static_cast<std::size_t>(i)]; };
  int i = 0;
  while (i < w) {
    if (std::isnan(at(i))) {
      ++i;
      continue;
    }
    Segment s;
    s.first_column = i;
    double sum = at(i);
    int n = 1, last = i;
    for (int j = i + 1; j < w; ++j) {
      if (std::isnan(at(j))) {
        if (j - last > config.max_gap_px) break;
        continue;
      }
      const double mean = sum / n;
      if (std::abs(at(j) - mean) > config.similar_tolerance_px(mean)) break;
      sum += at(j);
      ++n;
      last = j;
    }
    s.last_column = last;
    s.disparity_px = sum / n;
    runs.push_back(s);
    i = last + 1;
  }
  // Ends: the run's outermost values against the first ones beyond. Inside a run every value is
  // close to the mean, so the ends are compared, not the mean: a slanted wall changes smoothly
  // across the cut between two of its runs, a body in front of the room does not.
  for (auto& s : runs) {
    const double step = config.edge_step_tolerance_px(s.disparity_px);
    const Probe inner_left = probe_side(dm1d, s.first_column, +1, config.edge_probe_px);
    const Probe inner_right = probe_side(dm1d, s.last_column, -1, config.edge_probe_px);
    const Probe outer_left = probe_side(dm1d, s.first_column - 1, -1, config.edge_probe_px);
    const Probe outer_right = probe_side(dm1d, s.last_column + 1, +1, config.edge_probe_px);
    s.left = classify_side(inner_left, outer_left, true, step, config.max_gap_px);
    s.right = classify_side(inner_right, outer_right, false, step, config.max_gap_px);
  }
  return runs;
}

LengthwiseObject region_of(const cv::Mat& disparity, const Segment& segment,
                           const ObjectsConfig& config) {
  CV_Assert(disparity.type() == CV_32FC1);
  LengthwiseObject o;
  o.segment = segment;
  const double tol = config.similar_tolerance_px(segment.disparity_px);
  const auto lo = static_cast<float>(segment.disparity_px - tol);
  const auto hi = static_cast<float>(segment.disparity_px + tol);
  double su = 0.0, sv = 0.0, sd = 0.0;
  std::size_t n = 0;
  for (int v = 0; v < disparity.rows; ++v) {
    const float* row = disparity.ptr<float>(v);
    for (int u = segment.first_column; u <= segment.last_column; ++u) {
      const float d = row[u];
      if (!(d >= lo && d <= hi)) continue;  // NaN fails both
      // Pixel (u, v) covers [u, u+1) × [v, v+1): its centre is at +0.5 (PinholeCamera).
      su += u + 0.5;
      sv += v + 0.5;
      sd += d;
      ++n;
    }
  }
  o.pixels = n;
  o.support = static_cast<double>(n) /
              (static_cast<double>(segment.width_px()) * static_cast<double>(disparity.rows));
  if (n > 0) {
    o.centre_u_px = su / static_cast<double>(n);
    o.centre_v_px = sv / static_cast<double>(n);
    o.disparity_px = sd / static_cast<double>(n);
  } else {
    o.centre_u_px = 0.5 * (segment.first_column + segment.last_column + 1);
    o.centre_v_px = 0.0;
    o.disparity_px = segment.disparity_px;
  }
  return o;
}

void triangulate(const RectifiedRig& rig, const ObjectsConfig& config, LengthwiseObject& o) {
  const auto& cam = rig.camera();
  double u = o.centre_u_px, v = o.centre_v_px, d = o.disparity_px;
  if (config.localise_at == LocaliseAt::kSegmentCentre) {
    u = 0.5 * (o.segment.first_column + o.segment.last_column + 1);
    d = o.segment.disparity_px;
  }
  const auto z = rig.rig.depth_m(d);  // Z = f·B/d
  if (!z) {
    o.depth_m = 0.0;
    return;
  }
  o.depth_m = *z;
  // Left camera frame in body axes: x along the optical axis, y = −(image right), z = −(image
  // down).
  const double x_right = (u - cam.cx_px()) * o.depth_m / cam.fx_px();
  const double y_down = (v - cam.cy_px()) * o.depth_m / cam.fy_px();
  o.position_m = {o.depth_m + rig.left_camera_in_body_m.x_m,
                  -x_right + rig.left_camera_in_body_m.y_m,
                  -y_down + rig.left_camera_in_body_m.z_m};
  o.distance_m = geometry::horizontal_distance_m(o.position_m);
  o.azimuth_deg = geometry::azimuth_deg(o.position_m);
  o.elevation_deg = geometry::elevation_deg(o.position_m);
  o.width_m = o.segment.width_px() * o.depth_m / cam.fx_px();
}

std::vector<LengthwiseObject> find_lengthwise_objects(const cv::Mat& disparity,
                                                      const RectifiedRig& rig,
                                                      const ObjectsConfig& config,
                                                      ObjectsTrace* trace) {
  auto dm1d = column_disparities(disparity, config);
  auto runs = segment_similar_runs(dm1d, config);
  std::vector<LengthwiseObject> objects;
  const auto reject = [&](const Segment& s, const std::string& why) {
    if (trace != nullptr)
      trace->rejected.push_back(fmt::format("columns {}..{} at {:.2f} px: {}", s.first_column,
                                            s.last_column, s.disparity_px, why));
  };
  const double fb = rig.camera().fx_px() * rig.rig.baseline_m();
  for (const auto& s : runs) {
    if (s.width_px() < config.min_width_px) {
      reject(s, fmt::format("{} px wide, fewer than {}", s.width_px(), config.min_width_px));
      continue;
    }
    if (!(s.disparity_px > 0.0)) {
      reject(s, "at infinity");
      continue;
    }
    // Width and distance of the run itself (w·B/d, f·B/d) before the region is measured.
    const double width_m = s.width_px() * rig.rig.baseline_m() / s.disparity_px;
    const double depth_m = fb / s.disparity_px;
    if (depth_m < config.min_distance_m || depth_m > config.max_distance_m) {
      reject(s, fmt::format("{:.2f} m away, outside {}..{} m", depth_m, config.min_distance_m,
                            config.max_distance_m));
      continue;
    }
    if (width_m < config.min_width_m || width_m > config.max_width_m) {
      reject(s, fmt::format("{:.2f} m wide, outside {}..{} m", width_m, config.min_width_m,
                            config.max_width_m));
      continue;
    }
    // A body stands out from the room: in front of what is beside it on one side at least, and
    // on the other in front too, or unknown (the border, a blank stretch, or hidden by something
    // nearer). A surface that goes on smoothly at an end is a wall or the floor. So is a piece of
    // wall cut off only by the border and by people in front of it (between two people, or
    // between the border and one): it is behind everything next to it, in front of nothing.
    const bool smooth = s.left == RunSide::kSmooth || s.right == RunSide::kSmooth;
    const bool in_front = s.left == RunSide::kInFront || s.right == RunSide::kInFront;
    if (smooth || !in_front) {
      reject(s, fmt::format("does not stand out (left {}, right {})", to_string(s.left),
                            to_string(s.right)));
      continue;
    }
    auto o = region_of(disparity, s, config);
    if (o.pixels == 0) {
      reject(s, "no pixel of its columns has its disparity");
      continue;
    }
    triangulate(rig, config, o);
    objects.push_back(o);
  }
  if (trace != nullptr) {
    trace->dm1d = std::move(dm1d);
    trace->runs = std::move(runs);
  }
  return objects;
}

}  // namespace sigtrack::stereo
