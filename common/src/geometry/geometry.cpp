#include "sigtrack/geometry/geometry.hpp"

#include <cmath>
#include <stdexcept>

namespace sigtrack::geometry {

double wrap_deg(double deg) {
  double r = std::fmod(deg, 360.0);  // in (-360, 360)
  if (r <= -180.0) r += 360.0;
  if (r > 180.0) r -= 360.0;
  return r;
}

double angle_diff_deg(double a_deg, double b_deg) { return wrap_deg(a_deg - b_deg); }

double azimuth_deg(const Point3& p) { return rad_to_deg(std::atan2(p.y_m, p.x_m)); }
double elevation_deg(const Point3& p) {
  return rad_to_deg(std::atan2(p.z_m, std::hypot(p.x_m, p.y_m)));
}
double horizontal_distance_m(const Point3& p) { return std::hypot(p.x_m, p.y_m); }
double distance_m(const Point3& p) {
  return std::sqrt(p.x_m * p.x_m + p.y_m * p.y_m + p.z_m * p.z_m);
}

Point3 world_to_body(const Point3& world, const BodyPose& body) {
  const double dx = world.x_m - body.origin_m.x_m;
  const double dy = world.y_m - body.origin_m.y_m;
  const double c = std::cos(deg_to_rad(body.yaw_deg));
  const double s = std::sin(deg_to_rad(body.yaw_deg));
  // Rotate by −yaw.
  return {c * dx + s * dy, -s * dx + c * dy, world.z_m - body.origin_m.z_m};
}

Point3 body_to_world(const Point3& body_point, const BodyPose& body) {
  const double c = std::cos(deg_to_rad(body.yaw_deg));
  const double s = std::sin(deg_to_rad(body.yaw_deg));
  return {body.origin_m.x_m + c * body_point.x_m - s * body_point.y_m,
          body.origin_m.y_m + s * body_point.x_m + c * body_point.y_m,
          body.origin_m.z_m + body_point.z_m};
}

double body_to_world_azimuth_deg(double body_azimuth_deg, double body_yaw_deg) {
  return wrap_deg(body_azimuth_deg + body_yaw_deg);
}
double world_to_body_azimuth_deg(double world_azimuth_deg, double body_yaw_deg) {
  return wrap_deg(world_azimuth_deg - body_yaw_deg);
}

HeadModel::HeadModel(double radius_m, double speed_of_sound_m_s)
    : radius_m_(radius_m), speed_of_sound_m_s_(speed_of_sound_m_s) {
  if (!(radius_m > 0.0) || !(speed_of_sound_m_s > 0.0)) {
    throw std::invalid_argument("HeadModel: radius and speed of sound must be positive");
  }
}

double HeadModel::itd_s(double azimuth) const {
  double a = wrap_deg(azimuth);
  if (a > 90.0) a = 180.0 - a;
  if (a < -90.0) a = -180.0 - a;
  const double theta = deg_to_rad(a);
  return radius_m_ * (theta + std::sin(theta)) / speed_of_sound_m_s_;
}

PinholeCamera::PinholeCamera(double fx_px, double fy_px, double cx_px, double cy_px, int width_px,
                             int height_px)
    : fx_(fx_px), fy_(fy_px), cx_(cx_px), cy_(cy_px), width_(width_px), height_(height_px) {
  if (!(fx_px > 0.0) || !(fy_px > 0.0) || width_px <= 0 || height_px <= 0) {
    throw std::invalid_argument("PinholeCamera: focal lengths and image size must be positive");
  }
}

PinholeCamera PinholeCamera::from_hfov(int width_px, int height_px, double hfov_deg) {
  if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) {
    throw std::invalid_argument("PinholeCamera: horizontal field of view must be in (0, 180) deg");
  }
  const double f = (width_px / 2.0) / std::tan(deg_to_rad(hfov_deg) / 2.0);
  return PinholeCamera(f, f, width_px / 2.0, height_px / 2.0, width_px, height_px);
}

double PinholeCamera::hfov_deg() const {
  // Symmetric only when cx is centred; this is the full angle spanned by the image's columns.
  return rad_to_deg(std::atan(cx_ / fx_) + std::atan((width_ - cx_) / fx_));
}
double PinholeCamera::vfov_deg() const {
  return rad_to_deg(std::atan(cy_ / fy_) + std::atan((height_ - cy_) / fy_));
}

std::optional<Pixel> PinholeCamera::project(const Point3& p) const {
  if (!(p.x_m > 0.0)) return std::nullopt;
  return Pixel{cx_ - fx_ * p.y_m / p.x_m, cy_ - fy_ * p.z_m / p.x_m};
}

double PinholeCamera::pixel_azimuth_deg(double u) const {
  return rad_to_deg(std::atan2(cx_ - u, fx_));
}

double PinholeCamera::pixel_elevation_deg(double u, double v) const {
  // The ray (1, (cx-u)/fx, (cy-v)/fy): elevation is against its horizontal length.
  const double dy = (cx_ - u) / fx_;
  const double dz = (cy_ - v) / fy_;
  return rad_to_deg(std::atan2(dz, std::hypot(1.0, dy)));
}

double PinholeCamera::projected_size_px(double width_m, double depth_m) const {
  return depth_m > 0.0 ? fx_ * width_m / depth_m : 0.0;
}

bool PinholeCamera::in_view(const Point3& p) const {
  const auto px = project(p);
  return px && px->u >= 0.0 && px->u < width_ && px->v >= 0.0 && px->v < height_;
}

StereoRig::StereoRig(PinholeCamera camera, double baseline_m)
    : camera_(camera), baseline_m_(baseline_m) {
  if (!(baseline_m > 0.0)) throw std::invalid_argument("StereoRig: baseline must be positive");
}

double StereoRig::disparity_px(double depth_m) const {
  return depth_m > 0.0 ? camera_.fx_px() * baseline_m_ / depth_m : 0.0;
}

std::optional<double> StereoRig::depth_m(double disparity_px) const {
  if (!(disparity_px > 0.0)) return std::nullopt;
  return camera_.fx_px() * baseline_m_ / disparity_px;
}

}  // namespace sigtrack::geometry
