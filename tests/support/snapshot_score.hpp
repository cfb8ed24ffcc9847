#pragma once
// Scores stream snapshots against a scene's truth with the project's scorer (sim/score: the
// streams adapter, a 10° gate by default), as sig-score does on a snapshot file. Header only; a
// test using it links sigtrack::sim_score.

#include <vector>

#include "sigtrack/proto/sigtrack.pb.h"
#include "sigtrack/sim/score.hpp"
#include "sigtrack/sim/score_adapters.hpp"
#include "sigtrack/sim/truth.hpp"

namespace sigtrack::testing {

inline sim::ScoreResult score_snapshots(const std::vector<v1::StreamSnapshot>& snapshots,
                                        const std::vector<sim::TruthFrame>& truth,
                                        double gate_deg = 10.0) {
  std::vector<sim::TimedHypotheses> obs;
  obs.reserve(snapshots.size());
  for (const auto& s : snapshots)
    obs.push_back({static_cast<double>(s.header().capture_time_ns()) * 1e-9,
                   sim::hypotheses_from_snapshot(s)});
  sim::ScoreOptions options;
  options.gate_deg = gate_deg;
  return sim::score(sim::resample(truth, obs, sim::HypothesisKind::kStreams), options);
}

}  // namespace sigtrack::testing
