#pragma once
// What the Speaker parts hand each other: feature frames as the rows of a matrix (one row per
// 10 ms frame, one column per coefficient), float like the audio.
#include <Eigen/Core>

namespace sigtrack::speaker {

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace sigtrack::speaker
