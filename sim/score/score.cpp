#include "sigtrack/sim/score.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

namespace sigtrack::sim {

double azimuth_difference_deg(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

double azimuth_distance_deg(double a_deg, double b_deg) {
  return std::abs(azimuth_difference_deg(a_deg, b_deg));
}

std::vector<int> min_cost_assignment(const std::vector<std::vector<double>>& cost) {
  const std::size_t rows = cost.size();
  std::size_t cols = 0;
  for (const auto& r : cost) cols = std::max(cols, r.size());
  if (rows == 0 || cols == 0) return std::vector<int>(rows, -1);
  // Square, padded with zero-cost dummies; the classic potentials-and-augmenting-paths
  // formulation of the Hungarian method (1-based, column 0 is the virtual start).
  const std::size_t n = std::max(rows, cols);
  auto a = [&](std::size_t i, std::size_t j) {
    return (i < rows && j < cost[i].size()) ? cost[i][j] : 0.0;
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<std::size_t> p(n + 1, 0), way(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<bool> used(n + 1, false);
    do {
      used[j0] = true;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> out(rows, -1);
  for (std::size_t j = 1; j <= n; ++j)
    if (p[j] >= 1 && p[j] - 1 < rows && j - 1 < cols) out[p[j] - 1] = static_cast<int>(j - 1);
  return out;
}

namespace {

struct PersonAcc {
  PersonScore score;
  double abs_error_sum = 0.0;
};

double ratio(double num, double den) { return den > 0 ? num / den : kNotDefined; }

}  // namespace

ScoreResult score(const std::vector<ScoreFrame>& frames, const ScoreOptions& options) {
  const double gate = options.gate_deg;
  // Out-of-gate pairs cost more than any set of in-gate pairs can: the assignment first
  // maximises the number of matches, then minimises their total error.
  const double forbidden = 1e6;

  ScoreResult r;
  r.gate_deg = gate;
  r.frames = frames.size();
  r.duration_s = static_cast<double>(frames.size()) * options.frame_step_s;

  std::vector<PersonAcc> people;
  std::map<std::string, std::size_t> person_index;
  auto person = [&](const std::string& name) -> PersonAcc& {
    auto [it, inserted] = person_index.try_emplace(name, people.size());
    if (inserted) people.push_back(PersonAcc{PersonScore{.name = name}});
    return people[it->second];
  };

  std::map<std::string, std::uint64_t> previous;    // last frame's correspondences
  std::map<std::string, std::uint64_t> last_match;  // each person's last hypothesis ever
  std::set<std::uint64_t> false_last_frame;         // ids that were false positives last frame
  std::vector<double> signed_errors;

  // IDF1 tallies.
  std::map<std::pair<std::string, std::uint64_t>, std::uint64_t> pair_frames;
  std::uint64_t id_truth_total = 0, id_hyp_total = 0;

  for (const auto& f : frames) {
    std::vector<std::size_t> counted;
    for (std::size_t i = 0; i < f.truth.size(); ++i) {
      auto& p = person(f.truth[i].name);
      if (f.truth[i].counts) {
        counted.push_back(i);
        ++p.score.counted_frames;
      }
    }
    const auto& hyps = f.hypotheses;
    auto dist = [&](std::size_t obj, std::size_t hyp) {
      return azimuth_distance_deg(hyps[hyp].world_azimuth_deg, f.truth[obj].world_azimuth_deg);
    };
    // Don't-care hypotheses: near a person who does not count and near no one who does.
    std::vector<bool> ignorable(hyps.size(), false);
    for (std::size_t h = 0; h < hyps.size(); ++h) {
      bool near_counted = false, near_other = false;
      for (std::size_t i = 0; i < f.truth.size(); ++i) {
        if (dist(i, h) > gate) continue;
        (f.truth[i].counts ? near_counted : near_other) = true;
      }
      ignorable[h] = near_other && !near_counted;
    }

    // CLEAR MOT step 1: keep last frame's correspondences that are still valid.
    std::vector<int> match_of_obj(f.truth.size(), -1);
    std::vector<bool> hyp_used(hyps.size(), false);
    for (const auto i : counted) {
      const auto prev = previous.find(f.truth[i].name);
      if (prev == previous.end()) continue;
      int best = -1;
      for (std::size_t h = 0; h < hyps.size(); ++h)
        if (!hyp_used[h] && hyps[h].id == prev->second && dist(i, h) <= gate &&
            (best < 0 || dist(i, h) < dist(i, static_cast<std::size_t>(best))))
          best = static_cast<int>(h);
      if (best >= 0) {
        match_of_obj[i] = best;
        hyp_used[static_cast<std::size_t>(best)] = true;
      }
    }
    // Step 2: optimal assignment of the rest within the gate.
    std::vector<std::size_t> free_obj, free_hyp;
    for (const auto i : counted)
      if (match_of_obj[i] < 0) free_obj.push_back(i);
    for (std::size_t h = 0; h < hyps.size(); ++h)
      if (!hyp_used[h]) free_hyp.push_back(h);
    if (!free_obj.empty() && !free_hyp.empty()) {
      std::vector<std::vector<double>> cost(free_obj.size(), std::vector<double>(free_hyp.size()));
      for (std::size_t a = 0; a < free_obj.size(); ++a)
        for (std::size_t b = 0; b < free_hyp.size(); ++b) {
          const double d = dist(free_obj[a], free_hyp[b]);
          cost[a][b] = d <= gate ? d : forbidden;
        }
      const auto assigned = min_cost_assignment(cost);
      for (std::size_t a = 0; a < free_obj.size(); ++a) {
        if (assigned[a] < 0) continue;
        const auto b = static_cast<std::size_t>(assigned[a]);
        if (cost[a][b] >= forbidden) continue;
        match_of_obj[free_obj[a]] = static_cast<int>(free_hyp[b]);
        hyp_used[free_hyp[b]] = true;
      }
    }

    // Tally this frame.
    std::map<std::string, std::uint64_t> current;
    for (const auto i : counted) {
      auto& p = person(f.truth[i].name);
      ++r.ground_truth;
      if (match_of_obj[i] < 0) {
        ++r.misses;
        continue;
      }
      const auto h = static_cast<std::size_t>(match_of_obj[i]);
      ++r.matches;
      ++p.score.matched_frames;
      const double e =
          azimuth_difference_deg(hyps[h].world_azimuth_deg, f.truth[i].world_azimuth_deg);
      signed_errors.push_back(e);
      p.abs_error_sum += std::abs(e);
      const auto last = last_match.find(f.truth[i].name);
      if (last != last_match.end() && last->second != hyps[h].id) {
        ++r.id_switches;
        ++p.score.id_switches;
        r.switches.push_back(IdSwitch{f.t_s, f.truth[i].name, last->second, hyps[h].id});
      }
      last_match[f.truth[i].name] = hyps[h].id;
      current[f.truth[i].name] = hyps[h].id;
    }
    previous = std::move(current);
    std::set<std::uint64_t> false_now;
    for (std::size_t h = 0; h < hyps.size(); ++h) {
      if (hyp_used[h]) continue;
      if (ignorable[h]) {
        ++r.ignored;
        continue;
      }
      ++r.false_positives;
      if (!false_last_frame.contains(hyps[h].id) && !false_now.contains(hyps[h].id))
        ++r.false_events;
      false_now.insert(hyps[h].id);
    }
    false_last_frame = std::move(false_now);

    // IDF1: which (person, id) pairs are within the gate in this frame (each pair once).
    id_truth_total += counted.size();
    std::set<std::pair<std::string, std::uint64_t>> pairs;
    for (std::size_t h = 0; h < hyps.size(); ++h) {
      if (ignorable[h]) continue;
      ++id_hyp_total;
      for (const auto i : counted)
        if (dist(i, h) <= gate) pairs.emplace(f.truth[i].name, hyps[h].id);
    }
    for (const auto& pr : pairs) ++pair_frames[pr];
  }

  // CLEAR MOT.
  if (r.ground_truth > 0)
    r.mota = 1.0 - static_cast<double>(r.misses + r.false_positives + r.id_switches) /
                       static_cast<double>(r.ground_truth);
  auto& az = r.azimuth_error;
  az.count = signed_errors.size();
  if (!signed_errors.empty()) {
    std::vector<double> abs_errors;
    double sum = 0, sum_abs = 0, sum_sq = 0;
    for (const double e : signed_errors) {
      sum += e;
      sum_abs += std::abs(e);
      sum_sq += e * e;
      abs_errors.push_back(std::abs(e));
    }
    const auto n = static_cast<double>(signed_errors.size());
    std::sort(abs_errors.begin(), abs_errors.end());
    az.mean_signed_deg = sum / n;
    az.mean_abs_deg = sum_abs / n;
    az.rms_deg = std::sqrt(sum_sq / n);
    const auto rank = static_cast<std::size_t>(std::ceil(0.95 * n));
    az.p95_abs_deg = abs_errors[std::max<std::size_t>(rank, 1) - 1];
    az.max_abs_deg = abs_errors.back();
    r.motp_deg = az.mean_abs_deg;
  } else {
    az.mean_signed_deg = az.mean_abs_deg = az.rms_deg = az.p95_abs_deg = az.max_abs_deg =
        kNotDefined;
  }

  // IDF1: the global one-to-one assignment maximising the frames in the gate.
  std::vector<std::uint64_t> ids;
  for (const auto& [pr, n] : pair_frames) ids.push_back(pr.second);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (!people.empty() && !ids.empty()) {
    std::vector<std::vector<double>> cost(people.size(), std::vector<double>(ids.size(), 0.0));
    for (const auto& [pr, n] : pair_frames) {
      const auto col = static_cast<std::size_t>(
          std::lower_bound(ids.begin(), ids.end(), pr.second) - ids.begin());
      cost[person_index.at(pr.first)][col] = -static_cast<double>(n);
    }
    const auto assigned = min_cost_assignment(cost);
    for (std::size_t i = 0; i < people.size(); ++i) {
      if (assigned[i] < 0) continue;
      const auto c = static_cast<std::size_t>(assigned[i]);
      const auto it = pair_frames.find({people[i].score.name, ids[c]});
      if (it == pair_frames.end()) continue;  // a zero-weight pairing is no pairing
      r.idtp += it->second;
      people[i].score.idf1_hypothesis = ids[c];
      people[i].score.idf1_assigned = true;
    }
  }
  r.idfn = id_truth_total - r.idtp;
  r.idfp = id_hyp_total - r.idtp;
  const auto idtp = static_cast<double>(r.idtp);
  r.idf1 = ratio(2 * idtp, 2 * idtp + static_cast<double>(r.idfp + r.idfn));
  r.idp = ratio(idtp, idtp + static_cast<double>(r.idfp));
  r.idr = ratio(idtp, idtp + static_cast<double>(r.idfn));

  if (r.duration_s > 0)
    r.false_events_per_minute = static_cast<double>(r.false_events) / (r.duration_s / 60.0);
  for (auto& p : people) {
    p.score.coverage = ratio(static_cast<double>(p.score.matched_frames),
                             static_cast<double>(p.score.counted_frames));
    p.score.mean_abs_error_deg =
        ratio(p.abs_error_sum, static_cast<double>(p.score.matched_frames));
    r.people.push_back(p.score);
  }
  return r;
}

// ---------------------------------------------------------------- output

namespace {

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

std::string num(double x, int decimals = 3) {
  return std::isfinite(x) ? fmt::format("{:.{}f}", x, decimals) : std::string("n/a");
}

}  // namespace

std::string score_to_json(const ScoreResult& r, int indent) {
  nlohmann::json j;
  j["gate_deg"] = r.gate_deg;
  j["frames"] = r.frames;
  j["duration_s"] = r.duration_s;
  j["clear_mot"] = {{"ground_truth", r.ground_truth},
                    {"matches", r.matches},
                    {"misses", r.misses},
                    {"false_positives", r.false_positives},
                    {"ignored", r.ignored},
                    {"id_switches", r.id_switches},
                    {"mota", number(r.mota)},
                    {"motp_deg", number(r.motp_deg)}};
  j["identity"] = {{"idtp", r.idtp},         {"idfp", r.idfp},       {"idfn", r.idfn},
                   {"idf1", number(r.idf1)}, {"idp", number(r.idp)}, {"idr", number(r.idr)}};
  const auto& az = r.azimuth_error;
  j["azimuth_error_deg"] = {{"count", az.count},
                            {"mean_signed", number(az.mean_signed_deg)},
                            {"mean_abs", number(az.mean_abs_deg)},
                            {"rms", number(az.rms_deg)},
                            {"p95_abs", number(az.p95_abs_deg)},
                            {"max_abs", number(az.max_abs_deg)}};
  j["false_events"] = r.false_events;
  j["false_events_per_minute"] = number(r.false_events_per_minute);
  j["switches"] = nlohmann::json::array();
  for (const auto& w : r.switches)
    j["switches"].push_back(
        {{"t_s", w.t_s}, {"person", w.person}, {"from_id", w.from_id}, {"to_id", w.to_id}});
  j["people"] = nlohmann::json::array();
  for (const auto& p : r.people) {
    nlohmann::json pj = {{"name", p.name},
                         {"counted_frames", p.counted_frames},
                         {"matched_frames", p.matched_frames},
                         {"coverage", number(p.coverage)},
                         {"mean_abs_error_deg", number(p.mean_abs_error_deg)},
                         {"id_switches", p.id_switches}};
    pj["idf1_hypothesis"] = p.idf1_assigned ? nlohmann::json(p.idf1_hypothesis) : nlohmann::json();
    j["people"].push_back(std::move(pj));
  }
  return j.dump(indent);
}

std::string score_to_table(const ScoreResult& r) {
  std::string s;
  auto row = [&](const std::string& k, const std::string& v) {
    s += fmt::format("  {:<26} {}\n", k, v);
  };
  s += fmt::format("tracking score: {} frames, {:.2f} s, gate {:.1f} deg\n", r.frames, r.duration_s,
                   r.gate_deg);
  row("MOTA", num(r.mota));
  row("MOTP (deg)", num(r.motp_deg));
  row("ID switches", std::to_string(r.id_switches));
  row("ground truth", std::to_string(r.ground_truth));
  row("matches", std::to_string(r.matches));
  row("misses", std::to_string(r.misses));
  row("false positives", std::to_string(r.false_positives));
  row("ignored (not counted)", std::to_string(r.ignored));
  row("IDF1", num(r.idf1));
  row("IDP / IDR", num(r.idp) + " / " + num(r.idr));
  row("IDTP / IDFP / IDFN", fmt::format("{} / {} / {}", r.idtp, r.idfp, r.idfn));
  const auto& az = r.azimuth_error;
  row("azimuth bias (deg)", num(az.mean_signed_deg, 2));
  row("azimuth |err| mean (deg)", num(az.mean_abs_deg, 2));
  row("azimuth rms / p95 / max",
      num(az.rms_deg, 2) + " / " + num(az.p95_abs_deg, 2) + " / " + num(az.max_abs_deg, 2));
  row("false events", std::to_string(r.false_events));
  row("false events / min", num(r.false_events_per_minute, 2));
  s += fmt::format("  {:<16} {:>8} {:>8} {:>9} {:>10} {:>6} {:>8}\n", "person", "counted",
                   "matched", "coverage", "|err| deg", "IDsw", "IDF1 id");
  for (const auto& p : r.people)
    s += fmt::format("  {:<16} {:>8} {:>8} {:>9} {:>10} {:>6} {:>8}\n", p.name, p.counted_frames,
                     p.matched_frames, num(p.coverage), num(p.mean_abs_error_deg, 2), p.id_switches,
                     p.idf1_assigned ? std::to_string(p.idf1_hypothesis) : std::string("-"));
  // Where the switches were (the first few: a broken tracker would print thousands).
  constexpr std::size_t kSwitchesListed = 20;
  for (std::size_t k = 0; k < r.switches.size() && k < kSwitchesListed; ++k) {
    const auto& w = r.switches[k];
    s += fmt::format("  ID switch at {:.2f} s: {} from id {} to id {}\n", w.t_s, w.person,
                     w.from_id, w.to_id);
  }
  if (r.switches.size() > kSwitchesListed)
    s += fmt::format("  ... and {} more ID switches\n", r.switches.size() - kSwitchesListed);
  return s;
}

std::string score_summary_line(const ScoreResult& r) {
  return fmt::format(
      "mota={} motp_deg={} id_switches={} idf1={} misses={} false_positives={} matches={} "
      "ground_truth={} false_events_per_minute={}",
      num(r.mota, 6), num(r.motp_deg, 6), r.id_switches, num(r.idf1, 6), r.misses,
      r.false_positives, r.matches, r.ground_truth, num(r.false_events_per_minute, 6));
}

}  // namespace sigtrack::sim
