#pragma once
// Replays an event log through the association engine as batch mode does (records in arrival
// order, the clock at each record's arrival time); score_snapshots (tests/support) scores the
// snapshots against the scene's truth.

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "../../support/snapshot_score.hpp"
#include "sigtrack/association/association_engine.hpp"
#include "sigtrack/eventlog/event_log.hpp"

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

using sigtrack::testing::score_snapshots;  // ../../support/snapshot_score.hpp

}  // namespace sigtrack::association::testing
