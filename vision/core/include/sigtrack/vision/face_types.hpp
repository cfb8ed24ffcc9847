#pragma once
// The types the parts of the Vision module hand each other (paper 1 §4.2, paper 2 §3.2).
// Image coordinates are OpenCV's: x (column) to the right, y (row) down, pixel (i, j) covering
// [i, i+1) x [j, j+1).

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace sigtrack::vision {

// The two eye centres as they appear in the image: `image_left` has the smaller x (it is the
// person's right eye when they face the camera).
struct EyePair {
  cv::Point2f image_left;
  cv::Point2f image_right;
};

// One face found in a frame.
struct FaceDetection {
  cv::Rect2f box;      // pixels of the frame
  float score = 0.0f;  // the detector's own score (YuNet's exceeds 1; a cascade's is its
                       // neighbour count)
  EyePair eyes;        // from landmarks when the detector gives them, else from the box
  bool eyes_from_landmarks = false;
  // YuNet's five landmarks: eyes (image left, image right), nose tip, mouth corners (image left,
  // image right). Absent for cascades.
  std::optional<std::array<cv::Point2f, 5>> landmarks;
};

}  // namespace sigtrack::vision
