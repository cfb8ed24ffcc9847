#pragma once
// Face identification (paper 1 §4.2, paper 2 §3.2): an aligned, normalised crop of each face
// projected into the discriminant space of Online LDA (online_lda.hpp); its distance d to each
// registered face turned into the probability P_v of Eq. (4) (paper 1) / Eq. (5) (paper 2),
//
//   P_v = Gamma(L/2, d^2/2) / Gamma(L/2)   (the regularised upper incomplete gamma: the
//                                           chi-square survival of d^2 with L degrees of freedom)
//
// and the n best with their P_v. A face whose best P_v is below a threshold, or that is nearly as
// far from its second-best person as from its best, matches nobody (unknown). People are enrolled
// while the system runs: each enrolled crop is an online update.
//
// Alignment (ours): a similarity transform putting the eye centres at fixed places of the crop
// (eye distance and row as fractions of the crop), then histogram equalisation and a zero-mean,
// unit-norm vector. Each enrolled crop is also learnt rotated and scaled a little ("virtual
// samples"), so that the within-class scatter holds the alignment errors a detector makes.

#include <Eigen/Dense>
#include <deque>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_types.hpp"
#include "sigtrack/vision/online_lda.hpp"

namespace sigtrack::vision {

struct CropConfig {
  int width_px = 46;
  int height_px = 56;
  double eye_distance = 0.36;  // of the crop width
  double eye_row = 0.42;       // of the crop height
  bool equalize_histogram = true;
};

// Virtual samples learnt with each enrolled crop: rotated by +-rotation_deg and scaled by
// 1 +- scale about the eyes' midpoint (0 turns either off).
struct VirtualSampleConfig {
  double rotation_deg = 8.0;
  double scale = 0.08;
};

// Calibration of the distances (ours). The chi-square of Eq. (4) holds for d^2 measured with the
// true within-class spread; estimated from a few photos a person, the spread along the
// discriminant axes (chosen because the training photos vary little there) is too small and a
// new photo of an enrolled person lands several times farther out than chi-square says (about
// 4x with 3 photos a person, 1.4x with 5, on ORL). So each enrolled crop of a known person is
// first identified before it is learnt (an honest out-of-sample distance, "prequential"), and
// d^2 is divided by kappa = the median over the last `window` of d^2 / median(chi-square(L)).
// kappa >= 1: distances are never made smaller than the model says.
struct CalibrationConfig {
  bool enabled = true;
  int window = 200;
};

// Which L Eq. (4)/(5) uses.
enum class DegreesOfFreedom {
  kRegisteredFaces,        // paper: "L, the number of registered faces"
  kDiscriminantDimensions  // ours: the dimensions of the discriminant space (C - 1 with LDA)
};

struct IdentificationConfig {
  CropConfig crop;
  VirtualSampleConfig virtual_samples;
  OnlineLdaConfig lda;
  CalibrationConfig calibration;
  DegreesOfFreedom degrees_of_freedom = DegreesOfFreedom::kRegisteredFaces;
  double unknown_below_p_v = 0.001;  // best P_v below this: unknown
  // ...or the best distance above this share of the second best (ours: Lowe's ratio test; a
  // stranger is about as far from several people, an enrolled face much nearer its own). The
  // ratio separates strangers more steadily than P_v when people have few photos. 1 = off.
  double unknown_above_distance_ratio = 0.85;
  int n_best = 5;  // paper: "a list of 5-best Face ID"
};

IdentificationConfig load_identification_config(const config::Section& section);

// The aligned grey crop (CV_8U, crop size) of a face in `image` (BGR or grey).
cv::Mat align_face(const cv::Mat& image, const EyePair& eyes, const CropConfig& cfg);
// The crop rotated (degrees, counter-clockwise) and scaled about the eyes' midpoint.
cv::Mat transform_crop(const cv::Mat& crop, double rotation_deg, double scale,
                       const CropConfig& cfg);
// The normalised vector of a crop (throws std::invalid_argument for a crop of another size).
Eigen::VectorXd crop_vector(const cv::Mat& crop, const CropConfig& cfg);
// The crop and its virtual samples, as columns.
Eigen::MatrixXd enrolment_vectors(const cv::Mat& crop, const IdentificationConfig& cfg);

// Eq. (4) (paper 1) / Eq. (5) (paper 2): P_v for a squared distance with L degrees of freedom.
double p_v(double squared_distance, int degrees_of_freedom);

struct IdScore {
  std::string name;
  double distance = 0.0;  // d in the discriminant space
  double p_v = 0.0;
};

struct Identification {
  std::vector<IdScore> best;  // n-best, nearest first
  bool unknown = true;  // nobody enrolled, the best P_v too small or the best not clearly best
  double distance_ratio = 0.0;  // best / second-best distance (0 with one person enrolled)
  int degrees_of_freedom = 0;
};

class FaceIdentifier {
 public:
  explicit FaceIdentifier(IdentificationConfig cfg);

  // The model of these crops at once (loading a database): the same model as enrolling them one
  // by one, built with one eigen update per crop and one solve.
  void rebuild(const std::vector<std::pair<std::string, cv::Mat>>& crops);
  // Online: learns one aligned crop (and its virtual samples) of `name` and re-solves.
  void enroll(const std::string& name, const cv::Mat& crop);

  Identification identify(const cv::Mat& crop) const;
  std::size_t registered_faces() const { return lda_.classes().size(); }
  // The calibration factor kappa dividing d^2 (1 until known people have been enrolled again).
  double distance_calibration() const { return kappa_; }
  const OnlineLda& model() const { return lda_; }
  const IdentificationConfig& config() const { return cfg_; }

 private:
  // The out-of-sample distance of a crop of a known person, before it is learnt.
  void observe(const std::string& name, const Eigen::VectorXd& v);

  IdentificationConfig cfg_;
  OnlineLda lda_;
  std::deque<double> ratios_;
  double kappa_ = 1.0;
};

}  // namespace sigtrack::vision
