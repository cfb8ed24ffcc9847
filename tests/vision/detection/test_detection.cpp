// Face detection: several real faces (ORL images 6-10) pasted at known places and sizes into a
// textured frame, found by YuNet (with its small-face tiles) and by the cascade fallback; the
// box filters and the skin-colour check on hand-made images; which detector is chosen.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <optional>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_detector.hpp"
#include "vision_data.hpp"

namespace sigtrack::vision {
namespace {

using ::testing::HasSubstr;
using testing::orl_image;

struct Placed {
  cv::Rect where;  // the pasted ORL image's rectangle
};

// A 640x480 frame: a random texture (seeded) and faces pasted as given.
cv::Mat frame_with_faces(const std::vector<std::pair<cv::Mat, cv::Rect>>& faces) {
  cv::setRNGSeed(11);
  cv::Mat frame(480, 640, CV_8UC3);
  cv::randu(frame, cv::Scalar::all(60), cv::Scalar::all(200));
  cv::GaussianBlur(frame, frame, cv::Size(0, 0), 4.0);
  for (const auto& [face, r] : faces) {
    cv::Mat scaled, colour;
    cv::resize(face, scaled, r.size(), 0, 0, cv::INTER_AREA);
    cv::cvtColor(scaled, colour, cv::COLOR_GRAY2BGR);
    colour.copyTo(frame(r));
  }
  return frame;
}

// The detection whose centre is inside `r`, if any.
const FaceDetection* find_in(const std::vector<FaceDetection>& d, const cv::Rect& r) {
  for (const auto& f : d) {
    const cv::Point2f c(f.box.x + f.box.width / 2, f.box.y + f.box.height / 2);
    if (cv::Rect2f(r).contains(c)) return &f;
  }
  return nullptr;
}

TEST(YunetDetector, FindsSeveralFacesOfEverySizeAndNothingElse) {
  YunetConfig cfg;
  cfg.model = testing::yunet_model();
  auto det = make_yunet_detector(cfg);
  // ORL images are 92x112: pasted 30 px wide (a face at ~3 m), 60 px, 150 px (~0.6 m).
  const std::vector<std::pair<cv::Mat, cv::Rect>> faces{
      {orl_image(7, 6), cv::Rect(40, 200, 30, 37)},
      {orl_image(8, 7), cv::Rect(250, 150, 60, 73)},
      {orl_image(9, 8), cv::Rect(420, 100, 150, 183)},
  };
  const cv::Mat frame = frame_with_faces(faces);
  const auto found = det->detect(frame);
  for (const auto& [img, r] : faces) {
    const FaceDetection* f = find_in(found, r);
    ASSERT_NE(f, nullptr) << "no face in " << r;
    // YuNet's box spans about 0.9 of an ORL image's width (measured on images 1-5); 25 %: boxes
    // of small faces are coarse.
    EXPECT_NEAR(f->box.width, 0.9 * r.width, 0.25 * r.width) << r;
    EXPECT_TRUE(f->eyes_from_landmarks);
    EXPECT_LT(f->eyes.image_left.x, f->eyes.image_right.x);
    EXPECT_GT(f->score, cfg.score_threshold);
  }
  EXPECT_EQ(found.size(), faces.size()) << "a false face, or one face found twice";

  // Without the tiles the smallest face is lost (15 px in the 320 px view).
  cfg.small_face_tiles = false;
  auto one_pass = make_yunet_detector(cfg);
  EXPECT_EQ(find_in(one_pass->detect(frame), faces[0].second), nullptr);
  EXPECT_NE(find_in(one_pass->detect(frame), faces[2].second), nullptr);
  EXPECT_TRUE(det->detect(cv::Mat()).empty());
}

TEST(YunetDetector, TrackedMosaicKeepsSmallFacesAndScansForNewOnes) {
  YunetConfig cfg;
  cfg.model = testing::yunet_model();
  cfg.small_face_strategy = SmallFaceStrategy::kTrackedMosaic;
  auto det = make_yunet_detector(cfg);
  // Two faces 30 px wide (~3 m) moving 4 px a frame for 20 frames, and a third one appearing at
  // frame 10 far from both.
  int kept = 0;
  std::optional<int> third_found_at;
  for (int k = 0; k < 20; ++k) {
    std::vector<std::pair<cv::Mat, cv::Rect>> faces{
        {orl_image(7, 6), cv::Rect(40 + 4 * k, 200, 30, 37)},
        {orl_image(8, 7), cv::Rect(300, 120 + 4 * k, 30, 37)},
    };
    if (k >= 10) faces.push_back({orl_image(9, 8), cv::Rect(560, 400, 30, 37)});
    const auto found = det->detect(frame_with_faces(faces));
    kept +=
        (find_in(found, faces[0].second) != nullptr) + (find_in(found, faces[1].second) != nullptr);
    if (k >= 10 && !third_found_at && find_in(found, faces[2].second) != nullptr)
      third_found_at = k;
    EXPECT_LE(found.size(), faces.size()) << "frame " << k << ": a false face";
  }
  // The tracked faces are found (the first frame by the full tiles, then in their windows) in at
  // least 95 % of the frames, the issue's detection requirement (39 of 40 measured: a face
  // lost for a frame is found again by the scan).
  EXPECT_GE(kept, 38);
  // 640x480 is covered by 6 x 5 scan windows; with 2 cells busy tracking, 2 a frame: found within
  // 15 frames (here within 10 = what is left of the run).
  ASSERT_TRUE(third_found_at.has_value()) << "the scan never reached the new face";
  // reset(): the next frame is searched whole, so a new face is found at once.
  det->reset();
  const std::vector<std::pair<cv::Mat, cv::Rect>> alone{
      {orl_image(9, 8), cv::Rect(560, 40, 30, 37)}};
  EXPECT_NE(find_in(det->detect(frame_with_faces(alone)), alone[0].second), nullptr);
}

TEST(YunetDetector, TakesGreyFrames) {
  YunetConfig cfg;
  cfg.model = testing::yunet_model();
  auto det = make_yunet_detector(cfg);
  cv::Mat grey;
  cv::cvtColor(frame_with_faces({{orl_image(3, 9), cv::Rect(200, 100, 120, 146)}}), grey,
               cv::COLOR_BGR2GRAY);
  EXPECT_EQ(det->detect(grey).size(), 1u);
}

TEST(CascadeDetector, FindsFacesAndPlacesTheEyesInTheBox) {
  CascadeConfig cfg;
  cfg.file = testing::haar_cascade();
  auto det = make_cascade_detector(cfg);
  const std::vector<std::pair<cv::Mat, cv::Rect>> faces{
      {orl_image(12, 6), cv::Rect(60, 120, 120, 146)},
      {orl_image(13, 6), cv::Rect(380, 140, 110, 134)},
  };
  const auto found = det->detect(frame_with_faces(faces));
  for (const auto& [img, r] : faces) {
    const FaceDetection* f = find_in(found, r);
    ASSERT_NE(f, nullptr) << r;
    EXPECT_FALSE(f->eyes_from_landmarks);
    EXPECT_FLOAT_EQ(f->eyes.image_left.x, f->box.x + 0.30f * f->box.width);
    EXPECT_FLOAT_EQ(f->eyes.image_right.y, f->box.y + 0.38f * f->box.height);
  }
}

TEST(MakeFaceDetector, ChoosesYunetWhenItsModelIsThereElseTheCascade) {
  DetectionConfig cfg;
  cfg.yunet.model = testing::yunet_model();
  cfg.cascade.file = testing::haar_cascade();
  EXPECT_EQ(make_face_detector(cfg)->kind(), DetectorKind::kYunet);
  cfg.yunet.model = "/nonexistent/yunet.onnx";
  EXPECT_EQ(make_face_detector(cfg)->kind(), DetectorKind::kCascade);
  cfg.cascade.file = "/nonexistent/cascade.xml";
  try {
    (void)make_face_detector(cfg);
    FAIL() << "no detector, no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("opencv-data"));
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/yunet.onnx"));
  }
}

TEST(DetectionConfig, ResolvesTheDataFolderAndRefusesAMissingYunet) {
  auto doc = config::ConfigDocument::from_string(R"(
detection:
  detector: auto
  yunet: {model: $SIG_DATA_DIR/models/yunet_320.onnx, score_threshold: 0.7}
  cascade: {file: /usr/share/opencv4/lbpcascades/lbpcascade_frontalface_improved.xml}
  min_face_width_px: 20
  skin_check: {enabled: true, cr: [130, 170], cb: [80, 120]}
)",
                                                 "face.yaml");
  const auto cfg = load_detection_config(doc.root().section("detection"), "/data");
  EXPECT_EQ(cfg.yunet.model, std::filesystem::path("/data/models/yunet_320.onnx"));
  EXPECT_DOUBLE_EQ(cfg.yunet.score_threshold, 0.7);
  EXPECT_DOUBLE_EQ(cfg.skin.cr_min, 130);
  EXPECT_TRUE(cfg.skin.enabled);
  EXPECT_NO_THROW(doc.check_all_keys_used());

  auto bad = config::ConfigDocument::from_string(
      "detection:\n  detector: yunet\n  yunet: {model: /nonexistent.onnx}\n", "face.yaml");
  try {
    (void)load_detection_config(bad.root().section("detection"), "/data");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("detection.detector"));
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent.onnx"));
  }
  auto skin = config::ConfigDocument::from_string("detection:\n  skin_check: {cr: [170, 130]}\n",
                                                  "face.yaml");
  EXPECT_THROW((void)load_detection_config(skin.root().section("detection"), "/data"),
               config::ConfigError);
}

FaceDetection box(float x, float y, float w, float h) {
  FaceDetection d;
  d.box = cv::Rect2f(x, y, w, h);
  return d;
}

TEST(FilterDetections, DropsSmallAndMisshapenBoxesAndKeepsTheLargest) {
  DetectionConfig cfg;
  cfg.min_face_width_px = 20;
  cfg.max_faces = 2;
  const cv::Mat grey(100, 100, CV_8UC1, cv::Scalar(0));
  const auto kept = filter_detections(grey,
                                      {box(0, 0, 19, 22),   // too small
                                       box(0, 0, 30, 60),   // too tall: half a face
                                       box(0, 0, 30, 36),   // kept
                                       box(0, 0, 50, 60),   // kept
                                       box(0, 0, 25, 30)},  // the third largest: over max_faces
                                      cfg);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].box.width, 50);
  EXPECT_FLOAT_EQ(kept[1].box.width, 30);
}

TEST(SkinCheck, MeasuresTheShareOfSkinColouredPixels) {
  SkinCheckConfig cfg;
  cfg.enabled = true;
  cv::Mat image(100, 200, CV_8UC3, cv::Scalar(255, 0, 0));  // blue
  // A skin tone: BGR (120, 150, 210) is YCrCb (164, 160, 103): inside Cr 133-173, Cb 77-127;
  // blue is Cr 107, outside.
  image(cv::Rect(0, 0, 100, 100)).setTo(cv::Scalar(120, 150, 210));
  EXPECT_NEAR(skin_fraction(image, cv::Rect(0, 0, 100, 100), cfg), 1.0, 1e-9);
  EXPECT_NEAR(skin_fraction(image, cv::Rect(100, 0, 100, 100), cfg), 0.0, 1e-9);
  EXPECT_NEAR(skin_fraction(image, cv::Rect(50, 0, 100, 100), cfg), 0.5, 1e-9);
  const cv::Mat grey(10, 10, CV_8UC1);
  EXPECT_DOUBLE_EQ(skin_fraction(grey, cv::Rect(0, 0, 10, 10), cfg), 1.0) << "grey: no check";
  DetectionConfig dc;
  dc.skin = cfg;
  const auto kept = filter_detections(image, {box(0, 0, 60, 70), box(120, 0, 60, 70)}, dc);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_FLOAT_EQ(kept[0].box.x, 0);
}

}  // namespace
}  // namespace sigtrack::vision
