// Identification accuracy on the ORL faces (issue 5, "Accuracy"): images 1-5 of each of the 40
// people enrol, images 6-10 test (the simulator's scenes use 6-10 too; nothing is ever tested on
// an image it was built from). The whole chain runs: YuNet finds each face, the crop is aligned
// on its eyes, Online LDA learns and identifies. OpenCV's own Fisherfaces and LBPH (contrib
// `face`) run on the same split for comparison.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <opencv2/face.hpp>
#include <optional>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_pipeline.hpp"
#include "vision_data.hpp"

namespace sigtrack::vision {
namespace {

using testing::orl_image;

constexpr int kPeople = 40;
constexpr int kEnrol = 5;  // images 1..5 enrol, 6..10 test

// Every ORL image's aligned crop, found through the detector (once for all tests).
class OrlAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The shipped configuration (config/face.yaml), as sig-face reads it.
    const auto doc = config::ConfigDocument::from_file(testing::source_dir() / "config/face.yaml");
    (void)testing::yunet_model();  // fails naming the model when it is missing
    cfg_ = new VisionConfig(load_vision_config(doc.root().section("face"), testing::data_dir()));
    auto detector = make_face_detector(cfg_->detection);
    ASSERT_EQ(detector->kind(), DetectorKind::kYunet);
    crops_ = new std::vector<std::vector<std::optional<cv::Mat>>>(kPeople + 1);
    for (int s = 1; s <= kPeople; ++s) {
      (*crops_)[s].resize(11);
      for (int i = 1; i <= 10; ++i) {
        const cv::Mat image = orl_image(s, i, cv::IMREAD_COLOR);
        (*crops_)[s][i] = still_face_crop(image, *detector, *cfg_);
        if (!(*crops_)[s][i]) ++missed_;
      }
    }
  }
  static void TearDownTestSuite() {
    delete crops_;
    delete cfg_;
  }

  static std::string name(int s) { return "s" + std::to_string(s); }
  static const std::optional<cv::Mat>& crop(int s, int i) { return (*crops_)[s][i]; }

  // Rank-1 rate (%) on images 6..10 of people 1..kPeople; a test image without a face counts
  // as an error.
  static double rank1(const FaceIdentifier& id) {
    int right = 0, total = 0;
    for (int s = 1; s <= kPeople; ++s) {
      for (int i = kEnrol + 1; i <= 10; ++i) {
        ++total;
        if (!crop(s, i)) continue;
        const auto r = id.identify(*crop(s, i));
        right += !r.best.empty() && r.best[0].name == name(s);
      }
    }
    return 100.0 * right / total;
  }

  static VisionConfig* cfg_;
  static std::vector<std::vector<std::optional<cv::Mat>>>* crops_;
  static int missed_;
};

VisionConfig* OrlAccuracy::cfg_ = nullptr;
std::vector<std::vector<std::optional<cv::Mat>>>* OrlAccuracy::crops_ = nullptr;
int OrlAccuracy::missed_ = 0;

TEST_F(OrlAccuracy, YunetFindsEveryFace) {
  // 400 frontal portraits; YuNet finds all of them (a miss is a defect, not bad luck).
  EXPECT_EQ(missed_, 0);
}

TEST_F(OrlAccuracy, RankOneIdentificationBeatsOpenCVsRecognizers) {
  std::vector<std::pair<std::string, cv::Mat>> enrol;
  for (int s = 1; s <= kPeople; ++s) {
    for (int i = 1; i <= kEnrol; ++i) {
      if (crop(s, i)) enrol.emplace_back(name(s), *crop(s, i));
    }
  }
  FaceIdentifier ours(cfg_->identification);
  ours.rebuild(enrol);
  const double ours_rank1 = rank1(ours);

  // OpenCV's recognizers, as their tutorial uses them: the whole 92x112 images.
  std::vector<cv::Mat> train, test;
  std::vector<int> train_label, test_label;
  for (int s = 1; s <= kPeople; ++s) {
    for (int i = 1; i <= 10; ++i) {
      (i <= kEnrol ? train : test).push_back(orl_image(s, i));
      (i <= kEnrol ? train_label : test_label).push_back(s);
    }
  }
  const auto rate = [&](cv::Ptr<cv::face::FaceRecognizer> r, const std::vector<cv::Mat>& tr,
                        const std::vector<int>& trl, const std::vector<cv::Mat>& te,
                        const std::vector<int>& tel) {
    r->train(tr, trl);
    int right = 0;
    for (std::size_t k = 0; k < te.size(); ++k) right += r->predict(te[k]) == tel[k];
    return 100.0 * right / static_cast<double>(te.size());
  };
  const double fisher =
      rate(cv::face::FisherFaceRecognizer::create(), train, train_label, test, test_label);
  const double lbph =
      rate(cv::face::LBPHFaceRecognizer::create(), train, train_label, test, test_label);
  // ...and on our aligned crops.
  std::vector<cv::Mat> ctrain, ctest;
  std::vector<int> ctrain_label, ctest_label;
  for (int s = 1; s <= kPeople; ++s) {
    for (int i = 1; i <= 10; ++i) {
      if (!crop(s, i)) continue;
      (i <= kEnrol ? ctrain : ctest).push_back(*crop(s, i));
      (i <= kEnrol ? ctrain_label : ctest_label).push_back(s);
    }
  }
  const double fisher_crops =
      rate(cv::face::FisherFaceRecognizer::create(), ctrain, ctrain_label, ctest, ctest_label);
  const double lbph_crops =
      rate(cv::face::LBPHFaceRecognizer::create(), ctrain, ctrain_label, ctest, ctest_label);
  std::printf(
      "ORL rank-1 (images 1-5 enrol, 6-10 test, 200 tests):\n"
      "  sig-face Online LDA (aligned crops + virtual samples): %.1f %%\n"
      "  OpenCV FisherFaceRecognizer: %.1f %% on the images, %.1f %% on our crops\n"
      "  OpenCV LBPHFaceRecognizer:   %.1f %% on the images, %.1f %% on our crops\n",
      ours_rank1, fisher, fisher_crops, lbph, lbph_crops);
  // Issue 5: rank-1 >= 95 %. The configuration was chosen by cross-validation inside images
  // 1-5 (3 train, 2 test), so images 6-10 are a true hold-out; 95 % is 10 errors in 200.
  EXPECT_GE(ours_rank1, 95.0);
}

TEST_F(OrlAccuracy, EnrollingOnePersonAtATimeMatchesTrainingOnAll) {
  // Training on all: the batch model (the eigenspace of all samples computed directly).
  std::vector<std::string> labels;
  std::vector<Eigen::VectorXd> cols;
  for (int s = 1; s <= kPeople; ++s) {
    for (int i = 1; i <= kEnrol; ++i) {
      if (!crop(s, i)) continue;
      const Eigen::MatrixXd v = enrolment_vectors(*crop(s, i), cfg_->identification);
      for (int k = 0; k < v.cols(); ++k) {
        labels.push_back(name(s));
        cols.push_back(v.col(k));
      }
    }
  }
  Eigen::MatrixXd all(cols.front().size(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) all.col(static_cast<Eigen::Index>(k)) = cols[k];
  const auto& crop_cfg = cfg_->identification.crop;
  const auto batch =
      OnlineLda::fit(crop_cfg.width_px * crop_cfg.height_px, cfg_->identification.lda, labels, all);
  int batch_right = 0;
  for (int s = 1; s <= kPeople; ++s) {
    for (int i = kEnrol + 1; i <= 10; ++i) {
      if (!crop(s, i)) continue;
      const auto d2 = batch.squared_distances(crop_vector(*crop(s, i), crop_cfg));
      const auto best = std::min_element(d2.begin(), d2.end()) - d2.begin();
      batch_right += batch.classes()[static_cast<std::size_t>(best)].label == name(s);
    }
  }
  const double batch_rank1 = 100.0 * batch_right / (kPeople * (10 - kEnrol));

  // Online: one person after the other, every crop an update (learn + re-solve).
  FaceIdentifier online(cfg_->identification);
  std::vector<double> last_person_ms;
  for (int s = 1; s <= kPeople; ++s) {
    for (int i = 1; i <= kEnrol; ++i) {
      if (!crop(s, i)) continue;
      const auto t0 = std::chrono::steady_clock::now();
      online.enroll(name(s), *crop(s, i));
      const auto t1 = std::chrono::steady_clock::now();
      if (s == kPeople) {
        last_person_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      }
    }
  }
  const double online_rank1 = rank1(online);
  std::sort(last_person_ms.begin(), last_person_ms.end());
  const auto& m = online.model();
  std::printf(
      "ORL rank-1: batch (all at once) %.1f %%, online (one person at a time) %.1f %%\n"
      "online update with %zu people enrolled (%zu vectors): median %.2f ms, max %.2f ms per crop "
      "(the crop and its %d virtual samples, then the re-solve); %d PCA components, %d basis "
      "vectors, %d discriminant dimensions\n",
      batch_rank1, online_rank1, m.classes().size(), m.samples(),
      last_person_ms[last_person_ms.size() / 2], last_person_ms.back(),
      static_cast<int>(enrolment_vectors(*crop(1, 1), cfg_->identification).cols()) - 1,
      m.pca_components(), m.basis_vectors(), m.dimensions());
  // Issue 5: the same accuracy within 1 % (2 of the 200 tests).
  EXPECT_NEAR(online_rank1, batch_rank1, 1.0);
  // A bounded update, whatever was learnt before: the model's size is capped by its settings,
  // not by the number of samples (1000 here).
  EXPECT_LE(m.pca_components(), cfg_->identification.lda.max_pca_components);
  EXPECT_LE(m.basis_vectors(), cfg_->identification.lda.max_basis_vectors + 6);
}

TEST_F(OrlAccuracy, StrangersAreUnknown) {
  // People 1..30 enrolled; images 6..10 of people 31..40 are strangers.
  constexpr int kEnrolled = 30;
  std::vector<std::pair<std::string, cv::Mat>> enrol;
  for (int s = 1; s <= kEnrolled; ++s) {
    for (int i = 1; i <= kEnrol; ++i) {
      if (crop(s, i)) enrol.emplace_back(name(s), *crop(s, i));
    }
  }
  FaceIdentifier id(cfg_->identification);
  id.rebuild(enrol);
  int genuine = 0, genuine_accepted = 0, genuine_right = 0, strangers = 0, strangers_accepted = 0;
  std::vector<double> genuine_pv, stranger_pv;
  for (int s = 1; s <= kPeople; ++s) {
    for (int i = kEnrol + 1; i <= 10; ++i) {
      if (!crop(s, i)) continue;
      const auto r = id.identify(*crop(s, i));
      if (s <= kEnrolled) {
        ++genuine;
        genuine_accepted += !r.unknown;
        genuine_right += !r.unknown && r.best[0].name == name(s);
        genuine_pv.push_back(r.best[0].p_v);
      } else {
        ++strangers;
        strangers_accepted += !r.unknown;
        stranger_pv.push_back(r.best[0].p_v);
      }
    }
  }
  std::sort(genuine_pv.begin(), genuine_pv.end());
  std::sort(stranger_pv.begin(), stranger_pv.end());
  std::printf(
      "unknown faces (30 enrolled; unknown when P_v < %.3g or d1/d2 > %.2f): enrolled people "
      "accepted %d/%d (%d with the right name), strangers accepted %d/%d; best P_v median: "
      "enrolled %.3g, strangers %.3g\n",
      cfg_->identification.unknown_below_p_v, cfg_->identification.unknown_above_distance_ratio,
      genuine_accepted, genuine, genuine_right, strangers_accepted, strangers,
      genuine_pv[genuine_pv.size() / 2], stranger_pv[stranger_pv.size() / 2]);
  // Most enrolled faces are accepted, most strangers are not. Loose bounds (ours): open-set
  // identification from 5 photos a person is hard (strangers are faces too, some look like an
  // enrolled person); cross-validation inside images 1-5 (3 photos a person) gave about 80 %
  // of enrolled faces accepted and 10 % of strangers, these images about 95 % and 20 %.
  EXPECT_GE(genuine_accepted, genuine * 85 / 100);
  EXPECT_LE(strangers_accepted, strangers * 30 / 100);
}

}  // namespace
}  // namespace sigtrack::vision
