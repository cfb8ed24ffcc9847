// The pipeline: the shipped config/face.yaml read completely, frames with real faces (ORL images
// 6-10 of people enrolled from images 1-5) to face events, and database changes applied online.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sigtrack/config/config.hpp"
#include "sigtrack/vision/face_pipeline.hpp"
#include "vision_data.hpp"

namespace sigtrack::vision {
namespace {

using ::testing::HasSubstr;
using testing::orl_image;

VisionConfig shipped_config() {
  const auto doc = config::ConfigDocument::from_file(testing::source_dir() / "config/face.yaml");
  return load_vision_config(doc.root().section("face"), testing::data_dir());
}

TEST(VisionConfig, TheShippedFileIsReadCompletely) {
  const auto doc = config::ConfigDocument::from_file(testing::source_dir() / "config/face.yaml");
  const auto node = doc.root().section("node");
  EXPECT_EQ(node.required<std::string>("name"), "face");
  EXPECT_EQ(node.required<double>("cycle_ms"), 150.0) << "paper 2, Table 2";
  (void)node.required<int>("status_interval_ms");
  (void)node.required_path("deployment");
  const auto cfg = load_vision_config(doc.root().section("face"), testing::data_dir());
  EXPECT_NO_THROW(doc.check_all_keys_used()) << "a key in face.yaml that sig-face does not read";
  EXPECT_EQ(cfg.identification.n_best, 5) << "paper: 5-best";
  EXPECT_DOUBLE_EQ(cfg.frame_rate_hz, 30.0) << "paper 1, 2.2";
  EXPECT_EQ(cfg.detection.yunet.model, testing::yunet_model());
  EXPECT_EQ(cfg.identification.degrees_of_freedom, DegreesOfFreedom::kRegisteredFaces);
}

// People 21..30 enrolled from their images 1..5.
FaceDatabase enrolled(const VisionConfig& cfg, FaceDetector& det, int first = 21, int last = 30) {
  FaceDatabase db = empty_database(cfg.identification.crop);
  for (int s = first; s <= last; ++s) {
    for (int i = 1; i <= 5; ++i) {
      const auto c = still_face_crop(orl_image(s, i, cv::IMREAD_COLOR), det, cfg);
      if (!c) throw std::runtime_error("no face in ORL s" + std::to_string(s));
      db.add("s" + std::to_string(s), *c);
    }
  }
  return db;
}

TEST(FacePipeline, FramesBecomeFaceEventsWithNamesAndPlaces) {
  const auto cfg = shipped_config();
  auto enrol_detector = make_face_detector(cfg.detection);
  FacePipeline pipeline(cfg, make_face_detector(cfg.detection));
  EXPECT_EQ(pipeline.use_database(enrolled(cfg, *enrol_detector)), 50u);

  // s21 left of centre, s22 right of it (their held-out image 6), s35 (a stranger) small.
  cv::setRNGSeed(3);
  cv::Mat frame(480, 640, CV_8UC3);
  cv::randu(frame, cv::Scalar::all(70), cv::Scalar::all(190));
  cv::GaussianBlur(frame, frame, cv::Size(0, 0), 5.0);
  const auto paste = [&](const cv::Mat& face, cv::Rect r) {
    cv::Mat s, c;
    cv::resize(face, s, r.size(), 0, 0, cv::INTER_AREA);
    cv::cvtColor(s, c, cv::COLOR_GRAY2BGR);
    c.copyTo(frame(r));
  };
  paste(orl_image(21, 6), cv::Rect(60, 150, 120, 146));
  paste(orl_image(22, 6), cv::Rect(420, 160, 110, 134));
  paste(orl_image(35, 6), cv::Rect(290, 60, 60, 73));
  const auto ev = pipeline.process(frame, 123'000'000, 7);
  EXPECT_EQ(ev.header().capture_time_ns(), 123'000'000);
  EXPECT_EQ(ev.frame_index(), 7u);
  EXPECT_EQ(ev.image_width_px(), 640u);
  EXPECT_EQ(ev.registered_faces(), 10u);
  EXPECT_EQ(ev.degrees_of_freedom(), 10u) << "paper: L = the number of registered faces";
  ASSERT_EQ(ev.faces_size(), 3);
  int named = 0;
  for (const auto& f : ev.faces()) {
    ASSERT_EQ(f.ids_size(), 5) << "5-best";
    for (int k = 1; k < f.ids_size(); ++k) {
      EXPECT_LE(f.ids(k).probability(), f.ids(k - 1).probability()) << "best first";
    }
    const double centre_u = f.box().x_px() + f.box().width_px() / 2.0;
    if (centre_u < 200) {
      // The nearest person is right; whether the face also passes the unknown test is a rate
      // (about 95 % of enrolled faces, measured in test_vision_orl_accuracy), not a given.
      EXPECT_EQ(f.ids(0).name(), "s21");
      EXPECT_GT(f.azimuth_deg(), 0) << "left of the image centre is positive (REP 103)";
      ++named;
    } else if (centre_u > 400) {
      EXPECT_EQ(f.ids(0).name(), "s22");
      EXPECT_LT(f.azimuth_deg(), 0);
      ++named;
    }
    EXPECT_GT(f.distance_m(), 0.0);
    EXPECT_GT(f.id_distance(), 0.0);
  }
  EXPECT_EQ(named, 2);
  EXPECT_EQ(pipeline.last_faces().size(), 3u);
  EXPECT_FALSE(pipeline.last_faces()[0].crop.empty());
  EXPECT_EQ(pipeline.stats().frames, 1u);

  // An empty frame is an event without faces; an empty image is an error.
  const cv::Mat blank(480, 640, CV_8UC3, cv::Scalar::all(128));
  EXPECT_EQ(pipeline.process(blank, 0, 8).faces_size(), 0);
  EXPECT_THROW((void)pipeline.process(cv::Mat(), 0, 9), std::invalid_argument);
}

TEST(FacePipeline, DatabaseAdditionsAreLearntOnlineAndRemovalsRebuild) {
  const auto cfg = shipped_config();
  auto det = make_face_detector(cfg.detection);
  FacePipeline pipeline(cfg, make_face_detector(cfg.detection));
  auto db = enrolled(cfg, *det, 1, 3);
  EXPECT_EQ(pipeline.use_database(db), 15u);
  const auto vectors_per_crop =
      static_cast<std::size_t>(enrolment_vectors(db.people[0].crops[0], cfg.identification).cols());
  EXPECT_EQ(pipeline.identifier().model().samples(), 15 * vectors_per_crop);
  // Two more crops of s1 and a new person: only those three are learnt.
  auto more = db;
  more.add("s1", *still_face_crop(orl_image(1, 6, cv::IMREAD_COLOR), *det, cfg));
  more.add("s1", *still_face_crop(orl_image(1, 7, cv::IMREAD_COLOR), *det, cfg));
  more.add("s4", *still_face_crop(orl_image(4, 1, cv::IMREAD_COLOR), *det, cfg));
  EXPECT_EQ(pipeline.use_database(more), 3u);
  EXPECT_EQ(pipeline.identifier().model().samples(), 18 * vectors_per_crop);
  EXPECT_EQ(pipeline.identifier().registered_faces(), 4u);
  // Someone removed: the model is rebuilt from what is left.
  auto fewer = more;
  ASSERT_TRUE(fewer.remove("s2"));
  EXPECT_EQ(pipeline.use_database(fewer), 13u);
  EXPECT_EQ(pipeline.identifier().registered_faces(), 3u);
  EXPECT_EQ(pipeline.identifier().model().find_class("s2"), -1);
  // Enrolling while running keeps the database in step, for saving.
  pipeline.enroll("s9", *still_face_crop(orl_image(9, 1, cv::IMREAD_COLOR), *det, cfg));
  EXPECT_NE(pipeline.database().find("s9"), nullptr);
  EXPECT_EQ(pipeline.identifier().registered_faces(), 4u);
  EXPECT_EQ(pipeline.stats().enrolled_crops, 1u);

  auto other = empty_database(CropConfig{40, 48, 0.4, 0.4, true});
  try {
    (void)pipeline.use_database(other);
    FAIL() << "crops made with other settings accepted";
  } catch (const FaceDatabaseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("40x48"));
    EXPECT_THAT(e.what(), HasSubstr("enrol the people again"));
  }
}

TEST(StillFaceCrop, FindsTheFaceOfAPortraitAndNothingInABlankImage) {
  const auto cfg = shipped_config();
  auto det = make_face_detector(cfg.detection);
  const auto c = still_face_crop(orl_image(5, 3, cv::IMREAD_COLOR), *det, cfg);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->cols, cfg.identification.crop.width_px);
  EXPECT_FALSE(still_face_crop(cv::Mat(100, 100, CV_8UC3, cv::Scalar::all(90)), *det, cfg));
  EXPECT_FALSE(still_face_crop(cv::Mat(), *det, cfg));
}

}  // namespace
}  // namespace sigtrack::vision
