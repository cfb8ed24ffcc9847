#include "sigtrack/vision/face_pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace sigtrack::vision {
namespace {

bool same_crop(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

// True when every person of `old_db` is in `new_db` with their crops as a prefix of the new ones.
bool only_additions(const FaceDatabase& old_db, const FaceDatabase& new_db) {
  for (const auto& p : old_db.people) {
    const EnrolledPerson* q = new_db.find(p.name);
    if (q == nullptr || q->crops.size() < p.crops.size()) return false;
    for (std::size_t i = 0; i < p.crops.size(); ++i) {
      if (!same_crop(p.crops[i], q->crops[i])) return false;
    }
  }
  return true;
}

}  // namespace

VisionConfig load_vision_config(const config::Section& face,
                                const std::filesystem::path& data_dir) {
  VisionConfig cfg;
  cfg.frame_rate_hz = face.get_in_range<double>("frame_rate_hz", cfg.frame_rate_hz, 0.01, 1000.0);
  cfg.still_padding = face.get_in_range<double>("still_padding", cfg.still_padding, 0.0, 2.0);
  cfg.opencv_threads = face.get_in_range<int>("opencv_threads", cfg.opencv_threads, 0, 256);
  const int n_best = face.get_in_range<int>("n_best_ids", 5, 1, 1000);
  if (const auto c = face.optional_section("capture")) {
    // Bounds: what V4L2 can describe (ours), so a typo fails at start-up, not in the driver.
    if (c->has("width_px")) cfg.capture.width_px = c->get_in_range<int>("width_px", 0, 1, 16384);
    if (c->has("height_px")) cfg.capture.height_px = c->get_in_range<int>("height_px", 0, 1, 16384);
    if (c->has("fps")) cfg.capture.fps = c->get_in_range<double>("fps", 0.0, 0.01, 1000.0);
  }
  if (const auto d = face.optional_section("detection")) {
    cfg.detection = load_detection_config(*d, data_dir);
  }
  if (const auto l = face.optional_section("localization")) {
    cfg.localization = load_localization_config(*l);
  }
  if (const auto i = face.optional_section("identification")) {
    cfg.identification = load_identification_config(*i);
  }
  cfg.identification.n_best = n_best;
  if (const auto db = face.optional_section("database")) {
    cfg.database.path = db->optional_path("path");
    cfg.database.poll_interval_ms =
        db->get_in_range<double>("poll_interval_ms", cfg.database.poll_interval_ms, 10.0, 3.6e6);
  }
  return cfg;
}

void apply_capture_config(const CaptureConfig& capture, sources::InputUri::Scheme scheme,
                          sources::VideoSourceOptions& options) {
  if (scheme != sources::InputUri::Scheme::kCamera && scheme != sources::InputUri::Scheme::kV4l2) {
    return;
  }
  options.capture_width_px = capture.width_px;
  options.capture_height_px = capture.height_px;
  options.fps = capture.fps;
}

std::string crop_description(const CropConfig& c) {
  return fmt::format("eyes {:.4f} of {} px apart on row {:.4f} of {} px; {}", c.eye_distance,
                     c.width_px, c.eye_row, c.height_px,
                     c.equalize_histogram ? "equalized" : "raw");
}

std::optional<cv::Mat> still_face_crop(const cv::Mat& image, FaceDetector& detector,
                                       const VisionConfig& cfg) {
  if (image.empty()) return std::nullopt;
  const int pad =
      static_cast<int>(std::lround(cfg.still_padding * std::min(image.cols, image.rows)));
  cv::Mat padded;
  cv::copyMakeBorder(image, padded, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  detector.reset();  // a still: nothing to track from the last image, search it whole
  const auto faces = filter_detections(padded, detector.detect(padded), cfg.detection);
  if (faces.empty()) return std::nullopt;
  const auto largest =
      std::max_element(faces.begin(), faces.end(),
                       [](const auto& a, const auto& b) { return a.box.area() < b.box.area(); });
  return align_face(padded, largest->eyes, cfg.identification.crop);
}

FaceDatabase empty_database(const CropConfig& crop) {
  FaceDatabase db;
  db.crop_width_px = crop.width_px;
  db.crop_height_px = crop.height_px;
  db.crop_description = crop_description(crop);
  return db;
}

void check_database_crops(const FaceDatabase& db, const CropConfig& crop) {
  const std::string want = crop_description(crop);
  if (db.crop_width_px != crop.width_px || db.crop_height_px != crop.height_px ||
      db.crop_description != want) {
    throw FaceDatabaseError(fmt::format(
        "the face database holds {}x{} crops made with '{}'; this configuration makes {}x{} crops "
        "with '{}' (enrol the people again with these settings)",
        db.crop_width_px, db.crop_height_px, db.crop_description, crop.width_px, crop.height_px,
        want));
  }
}

FacePipeline::FacePipeline(VisionConfig cfg, std::unique_ptr<FaceDetector> detector,
                           std::optional<CameraIntrinsics> intrinsics)
    : cfg_(std::move(cfg)),
      detector_(std::move(detector)),
      intrinsics_(std::move(intrinsics)),
      identifier_(cfg_.identification),
      db_(empty_database(cfg_.identification.crop)) {
  if (!detector_) throw std::invalid_argument("FacePipeline: no detector");
}

std::size_t FacePipeline::use_database(const FaceDatabase& db) {
  check_database_crops(db, cfg_.identification.crop);
  std::size_t learnt = 0;
  if (only_additions(db_, db)) {
    for (const auto& p : db.people) {
      const EnrolledPerson* old = db_.find(p.name);
      for (std::size_t i = old != nullptr ? old->crops.size() : 0; i < p.crops.size(); ++i) {
        identifier_.enroll(p.name, p.crops[i]);
        ++learnt;
      }
    }
  } else {
    std::vector<std::pair<std::string, cv::Mat>> all;
    for (const auto& p : db.people) {
      for (const auto& c : p.crops) all.emplace_back(p.name, c);
    }
    identifier_.rebuild(all);
    learnt = all.size();
  }
  db_ = db;
  return learnt;
}

void FacePipeline::enroll(const std::string& name, const cv::Mat& crop) {
  db_.add(name, crop);  // checks the name and the crop
  identifier_.enroll(name, crop);
  ++stats_.enrolled_crops;
}

v1::FaceFrame FacePipeline::process(const cv::Mat& image, clock::Nanos capture_time_ns,
                                    std::uint64_t frame_index) {
  if (image.empty()) throw std::invalid_argument("FacePipeline::process: empty frame");
  if (!localizer_ || localizer_size_ != image.size()) {
    localizer_.emplace(cfg_.localization, image.size(), intrinsics_);
    localizer_size_ = image.size();
  }
  auto raw = detector_->detect(image);
  const std::size_t found = raw.size();
  auto faces = filter_detections(image, std::move(raw), cfg_.detection);
  stats_.discarded_boxes += found - faces.size();

  v1::FaceFrame ev;
  ev.mutable_header()->set_capture_time_ns(capture_time_ns);
  ev.mutable_header()->set_local_capture_time_ns(capture_time_ns);
  ev.set_image_width_px(static_cast<std::uint32_t>(image.cols));
  ev.set_image_height_px(static_cast<std::uint32_t>(image.rows));
  ev.set_frame_index(frame_index);
  ev.set_registered_faces(static_cast<std::uint32_t>(identifier_.registered_faces()));
  last_faces_.clear();
  int dof = 0;
  for (auto& d : faces) {
    ProcessedFace pf;
    pf.detection = d;
    try {
      pf.crop = align_face(image, d.eyes, cfg_.identification.crop);
      pf.identification = identifier_.identify(pf.crop);
    } catch (const std::invalid_argument&) {
      pf.identification = Identification{};  // degenerate eyes: not identifiable, still a face
    }
    pf.location = localizer_->locate(d.box);
    dof = std::max(dof, pf.identification.degrees_of_freedom);

    v1::Face* f = ev.add_faces();
    auto* box = f->mutable_box();
    box->set_x_px(static_cast<std::int32_t>(std::lround(d.box.x)));
    box->set_y_px(static_cast<std::int32_t>(std::lround(d.box.y)));
    box->set_width_px(static_cast<std::int32_t>(std::lround(d.box.width)));
    box->set_height_px(static_cast<std::int32_t>(std::lround(d.box.height)));
    f->set_distance_m(pf.location.distance_m);
    f->set_azimuth_deg(pf.location.azimuth_deg);
    f->set_elevation_deg(pf.location.elevation_deg);
    f->set_detection_score(d.score);
    for (const auto& s : pf.identification.best) {
      auto* id = f->add_ids();
      id->set_name(s.name);
      id->set_probability(s.p_v);
    }
    f->set_unknown(pf.identification.unknown);
    if (!pf.identification.best.empty())
      f->set_id_distance(pf.identification.best.front().distance);
    ++stats_.faces;
    if (pf.identification.unknown) ++stats_.unknown_faces;
    last_faces_.push_back(std::move(pf));
  }
  ev.set_degrees_of_freedom(static_cast<std::uint32_t>(dof));
  ++stats_.frames;
  return ev;
}

}  // namespace sigtrack::vision
