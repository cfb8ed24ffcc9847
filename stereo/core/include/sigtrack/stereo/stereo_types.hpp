#pragma once
// The types the Stereo Vision parts hand each other (paper 2 §3.4).
//
// Images are the left camera's after rectification: the left camera is the rig's reference, a
// disparity map is aligned with the left image (u_left − u_right, in pixels) and NaN marks a pixel
// without a valid disparity (unmatched, occluded, ambiguous or too little texture).
//
// The body frame (DESIGN.md, "Coordinates"): x forward along the rectified optical axis, y to the
// left, z up, its origin `left_camera_in_body_m` away from the left camera's optical centre (the
// middle of the baseline by default, where the simulator puts the head centre).

#include <cstddef>
#include <limits>
#include <opencv2/core.hpp>

#include "sigtrack/geometry/geometry.hpp"

namespace sigtrack::stereo {

inline constexpr float kInvalidDisparity = std::numeric_limits<float>::quiet_NaN();

// The rectified rig: one pinhole model for both rectified images, the baseline, and where the
// left camera sits in the body frame.
struct RectifiedRig {
  geometry::StereoRig rig;
  geometry::Point3 left_camera_in_body_m;

  const geometry::PinholeCamera& camera() const { return rig.camera(); }
  cv::Size image_size() const { return {rig.camera().width_px(), rig.camera().height_px()}; }
};

// What DM_1D holds next to one end of a run (the first values beyond it, past any columns without
// a value), seen from the run. Disparity grows towards the camera, so a lower value beyond the
// end is farther away.
enum class RunSide {
  kSmooth,    // within the step tolerance: the same surface goes on (a wall seen at a slant)
  kInFront,   // farther by a step: the run stands out in front of what is beside it (a body)
  kOccluded,  // nearer by a step: something in front hides the run there; the edge is the other's
  kBorder,    // nothing beyond: the image's edge or the band left of the search range
  kBlank,     // more than max_gap columns without a value, then about the run's disparity
};

// A run of similar disparity in the 1-D disparity map DM_1D (Eq. 10), columns inclusive.
struct Segment {
  int first_column = 0;
  int last_column = 0;
  double disparity_px = 0.0;  // mean of D_l(i) over the run
  // What is beyond each end. A body stands out from the room: in front of what is next to it on
  // one side at least, and nowhere continued smoothly by it.
  RunSide left = RunSide::kSmooth;
  RunSide right = RunSide::kSmooth;
  int width_px() const { return last_column - first_column + 1; }
};

// "in front", "occluded", ... (logs and test messages).
inline const char* to_string(RunSide side) {
  switch (side) {
    case RunSide::kSmooth:
      return "smooth";
    case RunSide::kInFront:
      return "in front";
    case RunSide::kOccluded:
      return "occluded";
    case RunSide::kBorder:
      return "border";
    case RunSide::kBlank:
      return "blank";
  }
  return "?";
}

// One lengthwise object (a person's torso, a pole): a segment of DM_1D with the pixels of its
// columns whose disparity is the segment's, localised at their centre of gravity.
struct LengthwiseObject {
  Segment segment;
  // Centre of gravity of the region (the object's pixels), left rectified image.
  double centre_u_px = 0.0;
  double centre_v_px = 0.0;
  double disparity_px = 0.0;  // mean disparity of the region's pixels
  std::size_t pixels = 0;
  double support = 0.0;  // region pixels / (segment width · image height)
  // Triangulated at the centre of gravity (Z = f·B/d).
  double depth_m = 0.0;         // along the optical axis
  geometry::Point3 position_m;  // body frame
  double distance_m = 0.0;      // horizontal (floor-plane) distance from the body origin
  double azimuth_deg = 0.0;     // body frame, positive to the left
  double elevation_deg = 0.0;   // positive up
  double width_m = 0.0;         // of the segment at the object's depth
};

}  // namespace sigtrack::stereo
