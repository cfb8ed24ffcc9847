#include "sigtrack/sim/truth.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

namespace sigtrack::sim {

namespace {

// Liang–Barsky: the parameter range [t0, t1] ⊂ [0, 1] of a→b inside an axis-aligned box.
bool clip_to_box(double ax, double ay, double dx, double dy, double x0, double x1, double y0,
                 double y1, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;  // parallel and outside
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
  }
  return t0 <= t1;
}

// The parameter range of a→b inside a circle.
bool clip_to_circle(double ax, double ay, double dx, double dy, double cx, double cy, double r,
                    double& t0, double& t1) {
  const double fx = ax - cx;
  const double fy = ay - cy;
  const double a = dx * dx + dy * dy;
  const double b = 2.0 * (fx * dx + fy * dy);
  const double c = fx * fx + fy * fy - r * r;
  if (a == 0.0) return false;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  t0 = std::max(0.0, (-b - s) / (2.0 * a));
  t1 = std::min(1.0, (-b + s) / (2.0 * a));
  return t0 <= t1;
}

}  // namespace

bool blocks_line_of_sight(const Occluder& o, double ax, double ay, double za, double bx, double by,
                          double zb) {
  const double dx = bx - ax;
  const double dy = by - ay;
  double t0 = 0.0;
  double t1 = 0.0;
  const bool crosses =
      o.kind == OccluderKind::kBox
          ? clip_to_box(ax, ay, dx, dy, o.x_m - o.size_x_m / 2, o.x_m + o.size_x_m / 2,
                        o.y_m - o.size_y_m / 2, o.y_m + o.size_y_m / 2, t0, t1)
          : clip_to_circle(ax, ay, dx, dy, o.x_m, o.y_m, o.radius_m, t0, t1);
  if (!crosses) return false;
  // The sight line is straight, so its lowest point over [t0, t1] is at one end.
  const double lowest = std::min(za + t0 * (zb - za), za + t1 * (zb - za));
  return o.height_m >= lowest;
}

TruthFrame truth_at(const Scene& scene, double t_s, double body_yaw_deg) {
  const Robot& robot = scene.robot;
  const geometry::BodyPose camera_pose{{robot.x_m, robot.y_m, robot.head_height_m}, body_yaw_deg};
  const auto camera = robot.camera.model();
  TruthFrame frame;
  frame.t_s = t_s;
  frame.body_yaw_deg = geometry::wrap_deg(body_yaw_deg);
  for (const Person& person : scene.people) {
    const geometry::Point3 head = person_position_at(person, t_s);
    const geometry::Point3 rel{head.x_m - robot.x_m, head.y_m - robot.y_m,
                               head.z_m - robot.head_height_m};
    PersonTruth p;
    p.name = person.name;
    p.x_m = head.x_m;
    p.y_m = head.y_m;
    p.world_azimuth_deg = geometry::azimuth_deg(rel);
    p.body_azimuth_deg = geometry::world_to_body_azimuth_deg(p.world_azimuth_deg, body_yaw_deg);
    p.distance_m = geometry::horizontal_distance_m(rel);
    p.elevation_deg = geometry::elevation_deg(rel);
    p.speaking = in_any(person.speaking, t_s);
    p.looking_away = in_any(person.looking_away, t_s);
    p.arm_out = in_any(person.arm_out, t_s);
    p.in_view = camera.in_view(geometry::world_to_body(head, camera_pose));
    p.occluded = std::any_of(scene.occluders.begin(), scene.occluders.end(), [&](const auto& o) {
      return blocks_line_of_sight(o, robot.x_m, robot.y_m, robot.head_height_m, head.x_m, head.y_m,
                                  head.z_m);
    });
    p.face_visible = p.in_view && !p.looking_away && !p.occluded;
    frame.people.push_back(std::move(p));
  }
  return frame;
}

namespace {
// Frames at 0, step, 2 step, ... up to the scene's duration, the body yaw from `yaw_at`.
template <class YawAt>
std::vector<TruthFrame> truth_frames(const Scene& scene, double step_s, const char* caller,
                                     YawAt yaw_at) {
  if (!(step_s > 0.0)) throw std::invalid_argument(std::string(caller) + ": step must be positive");
  std::vector<TruthFrame> frames;
  // Times from an integer count, so 2000 steps of 10 ms do not drift.
  const auto n = static_cast<long>(std::floor(scene.duration_s / step_s + 1e-9));
  frames.reserve(static_cast<std::size_t>(n + 1));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * step_s;
    frames.push_back(truth_at(scene, t, yaw_at(t)));
  }
  return frames;
}
}  // namespace

std::vector<TruthFrame> compute_truth(const Scene& scene, double step_s) {
  return truth_frames(scene, step_s, "compute_truth",
                      [&](double t) { return body_yaw_at(scene, t); });
}

double interpolate_yaw_deg(const std::vector<YawSample>& yaw, double t_s) {
  if (yaw.empty()) throw std::invalid_argument("interpolate_yaw_deg: no yaw samples");
  if (t_s <= yaw.front().t_s) return yaw.front().yaw_deg;
  if (t_s >= yaw.back().t_s) return yaw.back().yaw_deg;
  const auto hi = std::upper_bound(yaw.begin(), yaw.end(), t_s,
                                   [](double t, const YawSample& s) { return t < s.t_s; });
  const auto lo = hi - 1;
  const double span = hi->t_s - lo->t_s;
  const double step = std::remainder(hi->yaw_deg - lo->yaw_deg, 360.0);
  const double a = span > 0.0 ? (t_s - lo->t_s) / span : 1.0;
  return std::remainder(lo->yaw_deg + a * step, 360.0);
}

std::vector<TruthFrame> compute_truth_for_yaw(const Scene& scene, const std::vector<YawSample>& yaw,
                                              double step_s) {
  if (yaw.empty()) throw std::invalid_argument("compute_truth_for_yaw: no yaw samples");
  for (std::size_t i = 1; i < yaw.size(); ++i)
    if (yaw[i].t_s < yaw[i - 1].t_s)
      throw std::invalid_argument("compute_truth_for_yaw: yaw samples out of time order at " +
                                  std::to_string(yaw[i].t_s) + " s");
  return truth_frames(scene, step_s, "compute_truth_for_yaw",
                      [&](double t) { return interpolate_yaw_deg(yaw, t); });
}

namespace {

nlohmann::json to_json(const TruthFrame& f) {
  nlohmann::json people = nlohmann::json::array();
  for (const auto& p : f.people) {
    people.push_back({{"name", p.name},
                      {"x_m", p.x_m},
                      {"y_m", p.y_m},
                      {"world_azimuth_deg", p.world_azimuth_deg},
                      {"body_azimuth_deg", p.body_azimuth_deg},
                      {"distance_m", p.distance_m},
                      {"elevation_deg", p.elevation_deg},
                      {"speaking", p.speaking},
                      {"looking_away", p.looking_away},
                      {"arm_out", p.arm_out},
                      {"in_view", p.in_view},
                      {"occluded", p.occluded},
                      {"face_visible", p.face_visible}});
  }
  return {{"t_s", f.t_s}, {"body_yaw_deg", f.body_yaw_deg}, {"people", std::move(people)}};
}

TruthFrame from_json(const nlohmann::json& j) {
  TruthFrame f;
  f.t_s = j.at("t_s").get<double>();
  f.body_yaw_deg = j.at("body_yaw_deg").get<double>();
  for (const auto& pj : j.at("people")) {
    PersonTruth p;
    p.name = pj.at("name").get<std::string>();
    p.x_m = pj.at("x_m").get<double>();
    p.y_m = pj.at("y_m").get<double>();
    p.world_azimuth_deg = pj.at("world_azimuth_deg").get<double>();
    p.body_azimuth_deg = pj.at("body_azimuth_deg").get<double>();
    p.distance_m = pj.at("distance_m").get<double>();
    p.elevation_deg = pj.at("elevation_deg").get<double>();
    p.speaking = pj.at("speaking").get<bool>();
    p.looking_away = pj.at("looking_away").get<bool>();
    p.arm_out = pj.at("arm_out").get<bool>();
    p.in_view = pj.at("in_view").get<bool>();
    p.occluded = pj.at("occluded").get<bool>();
    p.face_visible = pj.at("face_visible").get<bool>();
    f.people.push_back(std::move(p));
  }
  return f;
}

}  // namespace

void write_truth_jsonl(std::ostream& out, const std::vector<TruthFrame>& frames) {
  for (const auto& f : frames) out << to_json(f).dump() << '\n';
}

void write_truth_jsonl(const std::filesystem::path& path, const std::vector<TruthFrame>& frames) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write truth file " + path.string());
  write_truth_jsonl(out, frames);
  out.flush();
  if (!out) throw std::runtime_error("failed writing truth file " + path.string());
}

std::vector<TruthFrame> read_truth_jsonl(std::istream& in, const std::string& source_name) {
  std::vector<TruthFrame> frames;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      frames.push_back(from_json(nlohmann::json::parse(line)));
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(source_name + ":" + std::to_string(line_no) +
                               ": not a truth frame: " + e.what());
    }
  }
  return frames;
}

std::vector<TruthFrame> read_truth_jsonl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read truth file " + path.string());
  return read_truth_jsonl(in, path.string());
}

}  // namespace sigtrack::sim
