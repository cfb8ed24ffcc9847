#pragma once
// Replays an event log through the association engine as batch mode does (records in arrival
// order, the clock at each record's arrival time) and scores the snapshots against the scene's
// truth with the project's scorer (sim/score: the streams adapter, a 10° gate).

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "sigtrack/association/association_engine.hpp"
#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/sim/score.hpp"
#include "sigtrack/sim/score_adapters.hpp"
#include "sigtrack/sim/truth.hpp"

namespace sigtrack::association::testing {

inline std::vector<v1::StreamSnapshot> replay_log(const std::filesystem::path& log,
                                                  const AssociationSettings& settings = {}) {
  AssociationEngine engine(settings);
  auto reader = eventlog::open_log_reader(log.string());
  std::vector<v1::StreamSnapshot> out;
  while (auto rec = reader->next()) {
    const auto msg = eventlog::parse_event(*rec);
    if (!msg) continue;
    engine.add(rec->type, *msg);
    engine.advance(rec->arrival_time_ns, out);
  }
  if (reader->error()) throw std::runtime_error(reader->error()->message());
  engine.finish(out);
  return out;
}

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

}  // namespace sigtrack::association::testing
