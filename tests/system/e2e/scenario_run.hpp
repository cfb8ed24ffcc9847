#pragma once
// One closed-loop run of a bundled scene with all eight processes over real TCP on loopback
// (scripts/demo.sh with SIGTRACK_DEMO_SCENE), read back for the end-to-end tests: the stream
// snapshots and motor commands in scene time, the truth for the body yaw the run really had
// (sig-scene truth) and sig-score's tracking scores. Header-only; needs Boost (child_process.hpp)
// and nlohmann_json.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "system_scripts.hpp"

namespace sigtrack::testing {

struct StreamView {
  std::uint64_t id = 0;
  std::string kind;
  double azimuth_deg = 0.0;
  std::set<std::string> member_kinds;  // association streams: the kinds of their members
};
struct SnapshotView {
  double t_s = 0.0;  // scene time
  std::vector<StreamView> streams;
};
struct CommandView {
  double t_s = 0.0;
  double target_yaw_deg = 0.0;
  std::uint64_t focus_stream_id = 0;
};
struct TruthPerson {
  double world_azimuth_deg = 0.0;
  bool speaking = false;
};

struct ScenarioRun {
  bool ok = false;
  std::string why;
  std::vector<SnapshotView> snapshots;
  std::vector<CommandView> commands;
  std::vector<std::map<std::string, TruthPerson>> truth;  // every 10 ms
  std::vector<double> body_yaw_deg;                       // the truth's, every 10 ms
  nlohmann::json score;  // sig-score --json: clear_mot.{mota,id_switches}, identity.idf1, ...
  double mota() const { return score.at("clear_mot").at("mota").get<double>(); }
  double idf1() const { return score.at("identity").at("idf1").get<double>(); }
  int id_switches() const { return score.at("clear_mot").at("id_switches").get<int>(); }
  const std::map<std::string, TruthPerson>& truth_at(double t_s) const {
    const auto i = static_cast<std::size_t>(
        std::clamp(std::lround(t_s * 100.0), 0L, static_cast<long>(truth.size()) - 1));
    return truth[i];
  }
  double truth_azimuth(const std::string& who, double t_s) const {
    return truth_at(t_s).at(who).world_azimuth_deg;
  }
  // Whether the skip reasons (no data, no build) apply rather than a failure.
  bool skipped() const {
    return !ok && (why.find("needs") == 0 || why.find("not built") != std::string::npos);
  }
};

inline double angle_diff_deg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

inline std::int64_t json_i64(const nlohmann::json& j) {
  return j.is_string() ? std::stoll(j.get<std::string>()) : j.get<std::int64_t>();
}

// Runs scripts/demo.sh on config/scenes/<scene>.yaml in $SIGTRACK_SCENE_CACHE/<scene>-scenario
// (the outputs stay there: report.md, run.jsonl) and reads the run back.
inline ScenarioRun run_scenario(const std::string& scene) {
  using json = nlohmann::json;
  ScenarioRun r;
  if (!demo_data_present()) {
    r.why = "needs SIG_DATA_DIR/data/orl_faces and the Asterisk voices (DATA.md)";
    return r;
  }
  if (const auto m = missing_executable(); !m.empty()) {
    r.why = m + " is not built";
    return r;
  }
  const char* cache = std::getenv("SIGTRACK_SCENE_CACHE");
  const fs::path base = fs::path(cache != nullptr ? cache : "/tmp") / (scene + "-scenario");
  fs::create_directories(base);
  const auto out = base / "out";
  setenv("SIGTRACK_DEMO_BIN", system_bin().c_str(), 1);
  setenv("SIGTRACK_DEMO_SKIP_SETUP", "1", 1);
  setenv("SIGTRACK_DEMO_SCENE", (source_dir() / "config/scenes" / (scene + ".yaml")).c_str(), 1);
  setenv("SIGTRACK_DEMO_OUT", out.c_str(), 1);
  setenv("SIGTRACK_CACHE_DIR", (base / "cache").c_str(), 1);
  setenv("SIGTRACK_DEMO_DEPLOYMENT", private_deployment(base).c_str(), 1);
  if (run_script("demo.sh", {}, base, "demo-" + scene, std::chrono::seconds(360)) != 0) {
    r.why = "scripts/demo.sh failed on " + scene;
    return r;
  }
  const auto start_ns = std::stoll(read_file(out / "start_time_ns"));
  const auto scene_s = [start_ns](const json& header) {
    return static_cast<double>(json_i64(header["capture_time_ns"]) - start_ns) * 1e-9;
  };
  std::ifstream log(out / "run.jsonl");
  for (std::string line; std::getline(log, line);) {
    const auto j = json::parse(line);
    if (j.contains("stream_snapshot")) {
      const auto& s = j["stream_snapshot"];
      SnapshotView snap;
      snap.t_s = scene_s(s["header"]);
      std::map<std::uint64_t, std::string> kinds;
      for (const auto& st : s.value("streams", json::array()))
        kinds[static_cast<std::uint64_t>(json_i64(st["id"]))] = st.value("kind", "");
      for (const auto& st : s.value("streams", json::array())) {
        if (st.value("state", "") == "STREAM_ENDED") continue;
        StreamView v;
        v.id = static_cast<std::uint64_t>(json_i64(st["id"]));
        v.kind = st.value("kind", "");
        v.azimuth_deg = st.value("azimuth_deg", 0.0);
        for (const auto& m : st.value("member_ids", json::array()))
          if (auto k = kinds.find(static_cast<std::uint64_t>(json_i64(m))); k != kinds.end())
            v.member_kinds.insert(k->second);
        snap.streams.push_back(std::move(v));
      }
      r.snapshots.push_back(std::move(snap));
    } else if (j.contains("motor_command")) {
      const auto& c = j["motor_command"];
      r.commands.push_back({scene_s(c["header"]), c.value("target_yaw_deg", 0.0),
                            c.contains("focus_stream_id")
                                ? static_cast<std::uint64_t>(json_i64(c["focus_stream_id"]))
                                : 0U});
    }
  }
  std::ifstream truth(out / "truth-closed-loop.jsonl");
  for (std::string line; std::getline(truth, line);) {
    std::map<std::string, TruthPerson> frame;
    const auto tj = json::parse(line);  // kept: a range over a temporary's member dangles
    r.body_yaw_deg.push_back(tj.at("body_yaw_deg").get<double>());
    for (const auto& p : tj.at("people"))
      frame[p["name"].get<std::string>()] = {p["world_azimuth_deg"].get<double>(),
                                             p.value("speaking", false)};
    r.truth.push_back(std::move(frame));
  }
  r.score = json::parse(read_file(out / "score-streams.json"));
  std::cout << read_file(out / "report.md") << std::flush;
  r.ok = !r.snapshots.empty() && !r.truth.empty();
  if (!r.ok) r.why = "the run recorded no snapshots or no truth";
  return r;
}

// The whole loop ran: snapshots every sync tick (100 ms) from the scene's start to its end with
// no gap over 0.5 s (five ticks: a stall), and attention answering them with motor commands
// (at least one per two snapshots). Returns "" or what failed.
inline std::string loop_ran(const ScenarioRun& run, double duration_s) {
  double first = 1e9, last = -1e9, max_gap = 0.0, prev = 0.0;
  bool have_prev = false;
  std::size_t in_scene = 0;
  for (const auto& s : run.snapshots) {
    if (s.t_s < 0.0 || s.t_s > duration_s) continue;
    ++in_scene;
    first = std::min(first, s.t_s);
    last = std::max(last, s.t_s);
    if (have_prev) max_gap = std::max(max_gap, s.t_s - prev);
    prev = s.t_s;
    have_prev = true;
  }
  std::string why;
  if (first > 0.5) why += "first snapshot at " + std::to_string(first) + " s; ";
  if (last < duration_s - 0.5) why += "last snapshot at " + std::to_string(last) + " s; ";
  if (max_gap > 0.5) why += "a gap of " + std::to_string(max_gap) + " s between snapshots; ";
  if (run.commands.size() * 2 < in_scene)
    why += std::to_string(run.commands.size()) + " motor commands for " + std::to_string(in_scene) +
           " snapshots; ";
  return why;
}

// The first time in [from_s, to_s] an association stream near `who` (10°: the papers' sound gate)
// has members of all the kinds asked for.
inline std::optional<double> association_formed(const ScenarioRun& run, const std::string& who,
                                                double from_s, double to_s,
                                                const std::set<std::string>& kinds) {
  for (const auto& s : run.snapshots) {
    if (s.t_s < from_s || s.t_s > to_s) continue;
    for (const auto& st : s.streams) {
      if (st.kind != "STREAM_ASSOCIATION") continue;
      if (angle_diff_deg(st.azimuth_deg, run.truth_azimuth(who, s.t_s)) > 10.0) continue;
      bool all = true;
      for (const auto& k : kinds) all = all && st.member_kinds.count(k) > 0;
      if (all) return s.t_s;
    }
  }
  return std::nullopt;
}

inline void print_scores(const ScenarioRun& run) {
  std::cout << "[ run      ] MOTA " << run.mota() << ", IDF1 " << run.idf1() << ", ID switches "
            << run.id_switches() << "\n";
}

}  // namespace sigtrack::testing

#define SIGTRACK_REQUIRE_RUN(expr)                    \
  const ::sigtrack::testing::ScenarioRun& run = expr; \
  if (run.skipped()) GTEST_SKIP() << run.why;         \
  ASSERT_TRUE(run.ok) << run.why
