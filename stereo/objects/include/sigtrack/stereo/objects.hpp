#pragma once
// Lengthwise objects from a disparity map (paper 2 §3.4):
//
//   Eq. (9)   D_l(i) = Median_j D(i, j)            each column reduced to its median
//   Eq. (10)  DM_1D = {D_l(i) | i = 1..W}          the 1-D disparity map
//
// then "segmentation of a region with similar disparity in DM_1D" (runs of columns), and
// "epipolar geometry is applied to the center of gravity of the extracted region" (Z = f·B/d at
// the centroid of the run's pixels that carry the run's disparity). The median is what keeps an
// arm held out from moving the body: the arm fills too few rows of its columns to change their
// median, so its columns are not part of the body's run.
//
// What the paper leaves open, ours (config/stereo.yaml says which number is which):
// - a column needs a minimum fraction of valid pixels to have a D_l(i) at all;
// - "similar" is within max(similar_px, similar_fraction · d) of the run's running mean, and a
//   run may bridge a few columns without a value;
// - a run is an object when it stands out: in front of what is beyond one of its ends at least
//   (a step down to a farther surface, also across the occlusion shadow left of it), and at the
//   other end in front too or with nothing known (the image border, a blank stretch, or a nearer
//   surface hiding it) but never continued smoothly (a wall seen at a slant forms runs too, but
//   they join the next run without a step; a piece of wall cut off by the border or by people in
//   front of it is in front of nothing); with a width in metres within [min_width_m,
//   max_width_m] and a distance within [min_distance_m, max_distance_m].

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/stereo/stereo_types.hpp"

namespace sigtrack::stereo {

enum class ColumnStatistic { kMedian, kMean };
enum class LocaliseAt { kCentreOfGravity, kSegmentCentre };

struct ObjectsConfig {
  ColumnStatistic column_statistic = ColumnStatistic::kMedian;  // Eq. (9): the median
  double min_valid_fraction = 0.25;
  double similar_px = 1.0;
  double similar_fraction = 0.06;
  int max_gap_px = 4;
  double edge_step_px = 2.0;
  double edge_step_fraction = 0.12;
  int edge_probe_px = 3;  // columns averaged on each side of a run's end for the step test
  double min_width_m = 0.2;
  double max_width_m = 1.2;
  int min_width_px = 8;
  double min_distance_m = 0.5;
  double max_distance_m = 4.0;
  LocaliseAt localise_at = LocaliseAt::kCentreOfGravity;

  // Throws std::invalid_argument naming the field.
  void validate() const;
  // The similarity tolerance at disparity d.
  double similar_tolerance_px(double d) const;
  double edge_step_tolerance_px(double d) const;
};

// Reads the keys of `stereo` that belong here: column_statistic, localise_at, and the `columns`,
// `segments` and `objects` subsections (all optional).
ObjectsConfig load_objects_config(const config::Section& stereo);

// Eq. (9)–(10): DM_1D of a CV_32F disparity map (NaN = invalid); NaN where a column has fewer
// than min_valid_fraction · height valid pixels.
std::vector<float> column_disparities(const cv::Mat& disparity_px, const ObjectsConfig& config);

// Runs of similar disparity in DM_1D, left to right, with what is beyond each end (RunSide),
// before any filter.
std::vector<Segment> segment_similar_runs(const std::vector<float>& dm1d,
                                          const ObjectsConfig& config);

// The run's region: the pixels of its columns within the similarity tolerance of its disparity;
// their centre of gravity, mean disparity, count and support. `pixels` is 0 for an empty region.
LengthwiseObject region_of(const cv::Mat& disparity_px, const Segment& segment,
                           const ObjectsConfig& config);

// Z = f·B/d at the object's centre (centre of gravity or the run's middle column, by config),
// then position, distance, azimuth, elevation and width in the body frame.
void triangulate(const RectifiedRig& rig, const ObjectsConfig& config, LengthwiseObject& object);

// What find_lengthwise_objects() saw, for tests and logs.
struct ObjectsTrace {
  std::vector<float> dm1d;
  std::vector<Segment> runs;
  std::vector<std::string> rejected;  // one line per run that is not an object, saying why
};

// The whole chain on one disparity map, objects left to right in the image.
std::vector<LengthwiseObject> find_lengthwise_objects(const cv::Mat& disparity_px,
                                                      const RectifiedRig& rig,
                                                      const ObjectsConfig& config,
                                                      ObjectsTrace* trace = nullptr);

}  // namespace sigtrack::stereo
