#pragma once
// Frames and sensor models shared by the simulator and the nodes (DESIGN.md, "Coordinates").
//
// Azimuth is in degrees, 0 = straight ahead, positive = counter-clockwise (to the robot's left),
// wrapped to (-180, 180]; elevation is positive up. Axes follow ROS REP 103: x forward, y left,
// z up. The body frame turns with the body yaw: world_azimuth = body_azimuth + body_yaw.

#include <optional>

namespace sigtrack::geometry {

// Speed of sound in air at about 20 °C.
inline constexpr double kSpeedOfSound_m_s = 343.0;
inline constexpr double kPi = 3.14159265358979323846;

constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

// An angle in degrees wrapped to (-180, 180].
double wrap_deg(double deg);
// The signed difference a - b wrapped to (-180, 180]: how far b must turn to reach a.
double angle_diff_deg(double a_deg, double b_deg);

struct Point3 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  bool operator==(const Point3&) const = default;
};

// Direction of a point seen from the origin of its frame.
double azimuth_deg(const Point3& p);
double elevation_deg(const Point3& p);
// Distance in the x-y plane and in 3-D.
double horizontal_distance_m(const Point3& p);
double distance_m(const Point3& p);

// Where the body frame sits in the world: its origin and its yaw about z.
struct BodyPose {
  Point3 origin_m;
  double yaw_deg = 0.0;
};

// A world point in body coordinates and back.
Point3 world_to_body(const Point3& world, const BodyPose& body);
Point3 body_to_world(const Point3& body_point, const BodyPose& body);
// Azimuths between frames: world = body + yaw, both wrapped.
double body_to_world_azimuth_deg(double body_azimuth_deg, double body_yaw_deg);
double world_to_body_azimuth_deg(double world_azimuth_deg, double body_yaw_deg);

// A rigid sphere with the two ear microphones at its poles (y = ±radius): the head model the
// localizer and the simulator share.
class HeadModel {
 public:
  // 9 cm fits the KEMAR dummy head's measured delays (DATA.md).
  static constexpr double kDefaultRadius_m = 0.09;

  explicit HeadModel(double radius_m = kDefaultRadius_m,
                     double speed_of_sound_m_s = kSpeedOfSound_m_s);

  double radius_m() const { return radius_m_; }
  double speed_of_sound_m_s() const { return speed_of_sound_m_s_; }

  // Interaural time difference, t_right - t_left in seconds, for a far source at this body
  // azimuth on the horizontal plane: positive for a source on the left. Woodworth's
  // r(θ + sin θ)/c for |θ| ≤ 90°; behind the ears the sphere is front-back symmetric, so θ is
  // mirrored (θ → 180° - θ) and a source behind gives the delay of its front image.
  double itd_s(double azimuth_deg) const;

  // Ear positions in the head frame (head centre at the origin).
  Point3 left_ear_m() const { return {0.0, radius_m_, 0.0}; }
  Point3 right_ear_m() const { return {0.0, -radius_m_, 0.0}; }

 private:
  double radius_m_;
  double speed_of_sound_m_s_;
};

struct Pixel {
  double u = 0.0;  // column, to the right
  double v = 0.0;  // row, down
};

// An ideal pinhole camera looking along +x of its frame (body axes, origin at the optical
// centre): image x (u) grows to the right (−y), image y (v) grows down (−z). Pixel coordinates are
// continuous: pixel (i, j) covers [i, i+1) × [j, j+1), so the image centre is (width/2, height/2).
class PinholeCamera {
 public:
  PinholeCamera(double fx_px, double fy_px, double cx_px, double cy_px, int width_px,
                int height_px);
  // Square pixels, principal point at the image centre, focal length from the horizontal field
  // of view: fx = (width / 2) / tan(hfov / 2).
  static PinholeCamera from_hfov(int width_px, int height_px, double hfov_deg);

  double fx_px() const { return fx_; }
  double fy_px() const { return fy_; }
  double cx_px() const { return cx_; }
  double cy_px() const { return cy_; }
  int width_px() const { return width_; }
  int height_px() const { return height_; }
  double hfov_deg() const;
  double vfov_deg() const;

  // The pixel a camera-frame point projects to; nothing for points at or behind the camera.
  std::optional<Pixel> project(const Point3& p) const;
  // Direction of the ray through a pixel.
  double pixel_azimuth_deg(double u) const;
  double pixel_elevation_deg(double u, double v) const;
  // Width in pixels of an object of `width_m` at depth `depth_m` (along +x).
  double projected_size_px(double width_m, double depth_m) const;
  // True when the point is in front of the camera and projects inside the image.
  bool in_view(const Point3& p) const;

 private:
  double fx_, fy_, cx_, cy_;
  int width_, height_;
};

// Two identical rectified cameras, the right one `baseline_m` to the right (−y) of the left one.
class StereoRig {
 public:
  StereoRig(PinholeCamera camera, double baseline_m);
  const PinholeCamera& camera() const { return camera_; }
  double baseline_m() const { return baseline_m_; }
  // disparity = f·B/Z, in pixels; Z is the depth along the optical axis.
  double disparity_px(double depth_m) const;
  // Z = f·B/disparity; nothing for a disparity ≤ 0 (at infinity or invalid).
  std::optional<double> depth_m(double disparity_px) const;

 private:
  PinholeCamera camera_;
  double baseline_m_;
};

}  // namespace sigtrack::geometry
