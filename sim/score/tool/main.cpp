// sig-score: score a run's stream snapshots (or one sensor's events) against a scene's truth.
//
//   sig-score --truth truth.jsonl --events run.siglog [--kind streams|sound|face|stereo]
//             [--json out.json] [--gate-deg 10] [--max-staleness-s S]
//
// Prints a table and a last line of key=value pairs (mota=.. motp_deg=.. idf1=..) on stdout;
// --json also writes the full result as JSON. Exit 0 when scored, 1 on unreadable input.
#include <fstream>
#include <iostream>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/sim/score.hpp"
#include "sigtrack/sim/score_adapters.hpp"
#include "sigtrack/sim/truth.hpp"

namespace {

using namespace sigtrack;

struct Options {
  std::string truth_path;
  std::string events_path;
  std::string kind = "streams";
  std::string json_path;
  double gate_deg = 10.0;
  double max_staleness_s = 0.0;
};

int run(node::NodeContext& ctx, const Options& o) {
  ctx.check_params();
  const auto kind = sim::parse_hypothesis_kind(o.kind);
  const auto truth = sim::read_truth_jsonl(std::filesystem::path(o.truth_path));
  auto reader = eventlog::open_log_reader(o.events_path);
  std::optional<eventlog::LogError> damage;
  const auto observations = sim::read_observations(*reader, kind, truth, &damage);
  if (damage) {
    ctx.log().error("{} (the {} records before it were read)", damage->message(),
                    reader->records_read());
    return 1;
  }
  ctx.log().info("{} truth frames, {} {} observations", truth.size(), observations.size(),
                 sim::to_string(kind));
  const auto frames = sim::resample(truth, observations, kind, o.max_staleness_s);
  sim::ScoreOptions options;
  options.gate_deg = o.gate_deg;
  if (truth.size() >= 2)
    options.frame_step_s =
        (truth.back().t_s - truth.front().t_s) / static_cast<double>(truth.size() - 1);
  const auto result = sim::score(frames, options);
  std::cout << sim::score_to_table(result) << sim::score_summary_line(result) << std::endl;
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    out << sim::score_to_json(result) << '\n';
    if (!out) {
      ctx.log().error("cannot write {}", o.json_path);
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  node::NodeProgram program;
  program.program = "sig-score";
  program.node = "score";
  program.summary =
      "sig-score: CLEAR MOT, IDF1, azimuth error and coverage of streams or sensor events "
      "against a scene's truth";
  program.config_required = false;
  program.add_options = [&](CLI::App& app) {
    app.add_option("--truth", o.truth_path, "Truth JSON lines (sig-scene render)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--events", o.events_path, "Event log (.siglog or .jsonl)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--kind", o.kind, "streams, sound, face or stereo")
        ->check(CLI::IsMember({"streams", "sound", "face", "stereo"}))
        ->capture_default_str();
    app.add_option("--json", o.json_path, "Also write the result as JSON here");
    app.add_option("--gate-deg", o.gate_deg, "Matching gate, degrees")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--max-staleness-s", o.max_staleness_s,
                   "Oldest observation that still stands for a truth frame (default by kind: "
                   "streams 0.3, sound 0.1, face 0.4, stereo 0.2)");
  };
  program.run = [&](node::NodeContext& ctx) { return run(ctx, o); };
  return node::run_node_main(argc, argv, program);
}
