#include "sigtrack/sim/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string_view>

#include "sigtrack/config/config.hpp"

namespace sigtrack::sim {

namespace fs = std::filesystem;
using config::Section;

bool in_any(const std::vector<Interval>& intervals, double t_s) {
  return std::any_of(intervals.begin(), intervals.end(),
                     [t_s](const Interval& i) { return i.contains(t_s); });
}

geometry::PinholeCamera CameraSpec::model() const {
  return geometry::PinholeCamera::from_hfov(width_px, height_px, hfov_deg);
}

fs::path default_data_dir() {
  if (const char* env = std::getenv("SIG_DATA_DIR"); env != nullptr && *env != '\0') return env;
#ifdef SIGTRACK_DEFAULT_DATA_DIR
  std::error_code ec;
  const fs::path fallback = fs::path(SIGTRACK_DEFAULT_DATA_DIR).lexically_normal();
  if (fs::is_directory(fallback, ec)) return fallback;
#endif
  return {};
}

namespace {

constexpr std::string_view kDataPrefixes[] = {"${SIG_DATA_DIR}", "$SIG_DATA_DIR"};

// The part after a `$SIG_DATA_DIR` prefix ("" if the path has none); `found` says which.
std::string_view strip_data_prefix(std::string_view written, bool& found) {
  for (const auto prefix : kDataPrefixes) {
    if (written.substr(0, prefix.size()) == prefix &&
        (written.size() == prefix.size() || written[prefix.size()] == '/')) {
      found = true;
      written.remove_prefix(std::min(written.size(), prefix.size() + 1));
      return written;
    }
  }
  found = false;
  return written;
}

}  // namespace

fs::path resolve_scene_path(const std::string& written, const fs::path& scene_dir,
                            const fs::path& data_dir) {
  bool under_data = false;
  const std::string_view rest = strip_data_prefix(written, under_data);
  if (under_data) return (data_dir / fs::path(rest)).lexically_normal();
  const fs::path p(written);
  if (p.is_absolute()) return p;
  return (scene_dir / p).lexically_normal();
}

namespace {

struct Reader {
  fs::path scene_dir;
  fs::path data_dir;
  bool check_files;
};

// A list of mappings that may be left out or written empty.
// (section_list reads a null value as empty and marks the key used; has() would leave a written
// `key:` unread and check_all_keys_used() would call it unknown.)
std::vector<Section> optional_list(const Section& s, std::string_view key) {
  const auto keys = s.keys();
  if (std::find(keys.begin(), keys.end(), key) == keys.end()) return {};
  return s.section_list(key);
}

std::vector<double> fixed_list(const Section& s, std::string_view key, std::size_t n) {
  auto v = s.required<std::vector<double>>(key);
  if (v.size() != n) throw s.error(key, fmt::format("expected {} numbers, got {}", n, v.size()));
  return v;
}

std::vector<fs::path> read_paths(const Section& s, std::string_view key, const Reader& r) {
  std::vector<fs::path> out;
  const auto written =
      s.optional<std::vector<std::string>>(key).value_or(std::vector<std::string>{});
  for (std::size_t i = 0; i < written.size(); ++i) {
    bool under_data = false;
    strip_data_prefix(written[i], under_data);
    if (under_data && r.data_dir.empty()) {
      throw s.error_at_element(
          key, i,
          "uses $SIG_DATA_DIR, which is not set (and ../shared beside the repo is missing)");
    }
    fs::path p = resolve_scene_path(written[i], r.scene_dir, r.data_dir);
    std::error_code ec;
    if (r.check_files && !fs::is_regular_file(p, ec)) {
      throw s.error_at_element(key, i, fmt::format("no such file: {}", p.string()));
    }
    out.push_back(std::move(p));
  }
  return out;
}

// Intervals [{start_s, end_s}], inside [0, duration], in order and not overlapping.
std::vector<Interval> read_intervals(const Section& s, std::string_view key, double duration_s) {
  std::vector<Interval> out;
  for (const auto& e : optional_list(s, key)) {
    Interval i{e.required<double>("start_s"), e.required<double>("end_s")};
    if (i.start_s < 0.0) throw e.error("start_s", "an interval cannot start before 0 s");
    if (!(i.end_s > i.start_s)) throw e.error("end_s", "end_s must be after start_s");
    if (i.end_s > duration_s) {
      throw e.error("end_s", fmt::format("ends after the scene's duration_s ({} s)", duration_s));
    }
    if (!out.empty() && i.start_s < out.back().end_s) {
      throw e.error("start_s", "intervals must be in time order and must not overlap");
    }
    out.push_back(i);
  }
  return out;
}

void check_time(const Section& e, double t_s, double previous_t_s, bool first, double duration_s) {
  if (t_s < 0.0 || t_s > duration_s) {
    throw e.error("t_s", fmt::format("must be within the scene, 0..{} s", duration_s));
  }
  if (!first && !(t_s > previous_t_s)) {
    throw e.error("t_s", "key-frame times must increase");
  }
}

void check_inside_room(const Section& s, std::string_view x_key, std::string_view y_key, double x,
                       double y, const Room& room, std::string_view what) {
  if (!(x > 0.0 && x < room.size_m[0])) {
    throw s.error(x_key,
                  fmt::format("{} is outside the room (x in 0..{} m)", what, room.size_m[0]));
  }
  if (!(y > 0.0 && y < room.size_m[1])) {
    throw s.error(y_key,
                  fmt::format("{} is outside the room (y in 0..{} m)", what, room.size_m[1]));
  }
}

Room read_room(const Section& s) {
  Room room;
  const auto size = fixed_list(s, "size_m", 3);
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(size[i] > 0.5 && size[i] <= 100.0)) {
      throw s.error_at_element("size_m", i, "room sides must be in (0.5, 100] m");
    }
    room.size_m[i] = size[i];
  }
  room.rt60_s = s.required_in_range<double>("rt60_s", 0.0, 5.0);
  room.noise_level_db = s.required_in_range<double>("noise_level_db", -20.0, 120.0);
  return room;
}

Robot read_robot(const Section& s, const Room& room) {
  Robot robot;
  const auto pos = fixed_list(s, "position_m", 2);
  robot.x_m = pos[0];
  robot.y_m = pos[1];
  if (!(robot.x_m > 0.0 && robot.x_m < room.size_m[0] && robot.y_m > 0.0 &&
        robot.y_m < room.size_m[1])) {
    throw s.error("position_m", "the robot is outside the room");
  }
  robot.head_height_m = s.required<double>("head_height_m");
  if (!(robot.head_height_m > 0.0 && robot.head_height_m < room.size_m[2])) {
    throw s.error("head_height_m", "must be above the floor and below the ceiling");
  }

  const auto head = s.section("head");
  robot.head_model = head.required_choice("model", {"kemar", "sphere"}) == "kemar"
                         ? HeadModelKind::kKemar
                         : HeadModelKind::kSphere;
  robot.sphere_radius_m = head.get_in_range<double>(
      "sphere_radius_m", geometry::HeadModel::kDefaultRadius_m, 0.03, 0.3);

  const auto mics = s.section("mics");
  for (const char* name : {"left_ear", "right_ear", "inner_left", "inner_right"}) {
    const auto p = fixed_list(mics, name, 3);
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::abs(p[i]) > 0.5) {
        throw mics.error_at_element(name, i, "a microphone more than 0.5 m from the head centre");
      }
    }
    robot.mics.push_back({name, {p[0], p[1], p[2]}});
  }
  if (!(robot.mics[0].position_m.y_m > robot.mics[1].position_m.y_m)) {
    throw mics.error("left_ear", "the left ear must be to the left (+y) of the right ear");
  }

  const auto cam = s.section("camera");
  robot.camera.width_px = cam.required_in_range<int>("width_px", 16, 8192);
  robot.camera.height_px = cam.required_in_range<int>("height_px", 16, 8192);
  robot.camera.hfov_deg = cam.required_in_range<double>("hfov_deg", 1.0, 170.0);
  robot.camera.fps = cam.required_in_range<double>("fps", 1.0, 240.0);

  robot.stereo_baseline_m = s.section("stereo").required_in_range<double>("baseline_m", 0.01, 1.0);

  const auto limits = fixed_list(s, "yaw_limits_deg", 2);
  robot.yaw_min_deg = limits[0];
  robot.yaw_max_deg = limits[1];
  if (!(limits[0] < limits[1] && limits[0] >= -180.0 && limits[1] <= 180.0)) {
    throw s.error("yaw_limits_deg", "expected [min, max] with -180 <= min < max <= 180");
  }
  robot.initial_yaw_deg = s.required_in_range<double>("initial_yaw_deg", limits[0], limits[1]);
  return robot;
}

Person read_person(const Section& s, const Room& room, double duration_s, const Reader& r) {
  Person p;
  p.name = s.required<std::string>("name");
  if (p.name.empty()) throw s.error("name", "a person needs a name");
  p.face_images = read_paths(s, "face_images", r);
  if (p.face_images.empty()) throw s.error("face_images", "a person needs at least one face image");
  p.voice = read_paths(s, "voice", r);
  p.face_width_m = s.required_in_range<double>("face_width_m", 0.05, 0.5);
  p.f0_hz = s.required_in_range<double>("f0_hz", 50.0, 500.0);
  p.head_height_m = s.get_in_range<double>("head_height_m", 1.6, 0.3, 2.5);
  if (p.head_height_m >= room.size_m[2]) throw s.error("head_height_m", "above the ceiling");

  const auto frames = s.section_list("trajectory");
  if (frames.empty()) throw s.error("trajectory", "needs at least one key-frame");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& e = frames[i];
    PositionKeyframe k{e.required<double>("t_s"), e.required<double>("x_m"),
                       e.required<double>("y_m")};
    check_time(e, k.t_s, i > 0 ? p.trajectory.back().t_s : 0.0, i == 0, duration_s);
    check_inside_room(e, "x_m", "y_m", k.x_m, k.y_m, room, "the person");
    p.trajectory.push_back(k);
  }
  p.speaking = read_intervals(s, "speaking", duration_s);
  p.looking_away = read_intervals(s, "looking_away", duration_s);
  p.arm_out = read_intervals(s, "arm_out", duration_s);
  if (!p.speaking.empty() && p.voice.empty()) {
    throw s.error("voice", "a person who speaks needs voice recordings");
  }
  return p;
}

Occluder read_occluder(const Section& s, const Room& room) {
  Occluder o;
  o.kind = s.required_choice("kind", {"box", "pole"}) == "box" ? OccluderKind::kBox
                                                               : OccluderKind::kPole;
  const auto c = fixed_list(s, "center_m", 2);
  o.x_m = c[0];
  o.y_m = c[1];
  if (!(o.x_m > 0.0 && o.x_m < room.size_m[0] && o.y_m > 0.0 && o.y_m < room.size_m[1])) {
    throw s.error("center_m", "the occluder is outside the room");
  }
  if (o.kind == OccluderKind::kBox) {
    const auto size = fixed_list(s, "size_m", 2);
    if (!(size[0] > 0.0 && size[1] > 0.0)) throw s.error("size_m", "sizes must be positive");
    o.size_x_m = size[0];
    o.size_y_m = size[1];
  } else {
    o.radius_m = s.required_in_range<double>("radius_m", 0.005, 5.0);
  }
  o.height_m = s.required_in_range<double>("height_m", 0.01, room.size_m[2]);
  return o;
}

Scene read_scene(const config::ConfigDocument& doc, const SceneOptions& options) {
  const Section root = doc.root();
  Reader r{doc.base_dir(), options.data_dir.empty() ? default_data_dir() : options.data_dir,
           options.check_files};
  Scene scene;
  scene.source = doc.source_name();
  scene.duration_s = root.required_in_range<double>("duration_s", 0.01, 24.0 * 3600.0);
  scene.seed = root.required<std::uint64_t>("seed");
  scene.room = read_room(root.section("room"));
  scene.robot = read_robot(root.section("robot"), scene.room);

  std::set<std::string> names;
  for (const auto& s : optional_list(root, "people")) {
    scene.people.push_back(read_person(s, scene.room, scene.duration_s, r));
    if (!names.insert(scene.people.back().name).second) {
      throw s.error("name", "two people with the same name");
    }
  }
  const auto yaw_frames = optional_list(root, "body_yaw");
  for (std::size_t i = 0; i < yaw_frames.size(); ++i) {
    const auto& e = yaw_frames[i];
    YawKeyframe k{e.required<double>("t_s"), e.required<double>("yaw_deg")};
    check_time(e, k.t_s, i > 0 ? scene.body_yaw.back().t_s : 0.0, i == 0, scene.duration_s);
    if (k.yaw_deg < scene.robot.yaw_min_deg || k.yaw_deg > scene.robot.yaw_max_deg) {
      throw e.error("yaw_deg", fmt::format("outside the robot's yaw_limits_deg [{}, {}]",
                                           scene.robot.yaw_min_deg, scene.robot.yaw_max_deg));
    }
    scene.body_yaw.push_back(k);
  }
  for (const auto& s : optional_list(root, "occluders")) {
    scene.occluders.push_back(read_occluder(s, scene.room));
  }
  scene.events = options.event_defaults;
  if (const auto events = root.optional_section("events")) read_event_noise(*events, scene.events);
  doc.check_all_keys_used();
  return scene;
}

}  // namespace

Scene load_scene(const fs::path& path, const SceneOptions& options) {
  const auto doc = config::ConfigDocument::from_file(path);
  Scene scene = read_scene(doc, options);
  scene.source = path;
  return scene;
}

Scene load_scene_string(std::string_view yaml_text, const std::string& source_name,
                        const fs::path& base_dir, const SceneOptions& options) {
  const auto doc = config::ConfigDocument::from_string(yaml_text, source_name, base_dir);
  return read_scene(doc, options);
}

namespace {

// Index of the last key-frame at or before t, and the interpolation weight towards the next.
template <class K>
std::pair<std::size_t, double> bracket(const std::vector<K>& frames, double t_s) {
  if (t_s <= frames.front().t_s) return {0, 0.0};
  if (t_s >= frames.back().t_s) return {frames.size() - 1, 0.0};
  const auto it = std::upper_bound(frames.begin(), frames.end(), t_s,
                                   [](double t, const K& k) { return t < k.t_s; });
  const auto i = static_cast<std::size_t>(it - frames.begin()) - 1;
  return {i, (t_s - frames[i].t_s) / (frames[i + 1].t_s - frames[i].t_s)};
}

}  // namespace

geometry::Point3 person_position_at(const Person& person, double t_s) {
  const auto [i, w] = bracket(person.trajectory, t_s);
  const auto& a = person.trajectory[i];
  if (w == 0.0) return {a.x_m, a.y_m, person.head_height_m};
  const auto& b = person.trajectory[i + 1];
  return {a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m), person.head_height_m};
}

double body_yaw_rate_at(const Scene& scene, double t_s) {
  return (body_yaw_at(scene, t_s + 0.005) - body_yaw_at(scene, t_s - 0.005)) / 0.01;
}

double body_yaw_at(const Scene& scene, double t_s) {
  if (scene.body_yaw.empty()) return scene.robot.initial_yaw_deg;
  const auto [i, w] = bracket(scene.body_yaw, t_s);
  const auto& a = scene.body_yaw[i];
  if (w == 0.0) return a.yaw_deg;
  // Key-frames are within the yaw limits (no wrap-around), so plain interpolation is the turn.
  return a.yaw_deg + w * (scene.body_yaw[i + 1].yaw_deg - a.yaw_deg);
}

}  // namespace sigtrack::sim
