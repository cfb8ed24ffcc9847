// sig-bag: record, play, dump and convert event logs (the project's rosbag).
//
//   sig-bag record --out run.siglog [--from sound,face | --endpoint HOST:PORT] [--topics sound,...]
//   sig-bag play run.siglog [--pace realtime|fast] [--on-bag-port] [--wait-subscribers N]
//   sig-bag dump run.siglog            JSON lines on stdout
//   sig-bag convert in.siglog out.jsonl (either direction, by extension)
//   sig-bag info run.siglog
#include <algorithm>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "sigtrack/eventlog/event_log.hpp"
#include "sigtrack/node/node_main.hpp"
#include "sigtrack/sources/input_uri.hpp"
#include "sigtrack/wire/frame.hpp"
#include "sigtrack/wire/messages.hpp"

namespace {

using namespace sigtrack;
using std::chrono::milliseconds;

struct Options {
  std::string out;
  std::vector<std::string> from;
  std::string endpoint;
  std::vector<std::string> topics;
  double flush_interval_s = 0.2;
  std::string log_path;
  std::string pace = "realtime";
  bool on_bag_port = false;
  std::size_t wait_subscribers = 0;
  double wait_timeout_s = 30;
  std::string convert_out;
};

std::vector<v1::MessageType> parse_topics(const std::vector<std::string>& names) {
  return names.empty() ? wire::all_event_types() : wire::topics_from_names(names);
}

int run_record(node::NodeContext& ctx, const Options& o) {
  ctx.check_params();
  const auto topics = parse_topics(o.topics);
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  auto writer = eventlog::open_log_writer(o.out);
  std::mutex mu;
  std::uint64_t written = 0;
  std::string write_error;
  auto record = [&](const std::string& source) {
    return [&, source](v1::MessageType type, const std::string& payload,
                       const google::protobuf::Message&) {
      std::lock_guard lock(mu);
      if (!write_error.empty()) return;
      try {
        writer->write(eventlog::EventRecord{rt.clock().now_ns(), type, payload, source});
        ++written;
      } catch (const std::exception& e) {
        write_error = e.what();
        rt.request_stop();
      }
    };
  };
  rt.start();
  if (!o.endpoint.empty()) {
    const auto [host, port] = node::parse_host_port(o.endpoint);
    rt.subscribe(transport::Endpoint{"", host, port}, topics, record(o.endpoint));
    ctx.log().info("recording {} topics from {} into {}", topics.size(), o.endpoint, o.out);
  } else {
    std::vector<std::string> from = o.from;
    if (from.empty())
      for (const auto& n : rt.deployment().nodes)
        if (n.name != ctx.name()) from.push_back(n.name);
    for (const auto& n : from) {
      const auto* ep = rt.deployment().find(n);
      if (ep == nullptr)
        throw std::invalid_argument("--from: node '" + n + "' is not in the deployment");
      rt.subscribe(n, topics, record(n));
    }
    ctx.log().info("recording {} topics from {} nodes into {}", topics.size(), from.size(), o.out);
  }
  std::uint64_t last_logged = 0;
  auto last_log_ns = rt.clock().now_ns();
  while (!rt.wait_for_stop(milliseconds(static_cast<std::int64_t>(o.flush_interval_s * 1000)))) {
    std::lock_guard lock(mu);
    writer->flush();  // a killed recorder loses at most one flush interval
    if (rt.clock().now_ns() - last_log_ns > 5 * clock::kNanosPerSecond) {
      ctx.log().info("recorded {} events (+{})", written, written - last_logged);
      last_logged = written;
      last_log_ns = rt.clock().now_ns();
    }
  }
  rt.shutdown(milliseconds(100));
  std::lock_guard lock(mu);
  writer->close();
  if (!write_error.empty()) {
    ctx.log().error("writing {} failed: {}", o.out, write_error);
    return 1;
  }
  ctx.log().info("recorded {} events into {}", written, o.out);
  std::cout << "recorded=" << written << std::endl;
  return 0;
}

// Reports damage after delivering every good record.
int finish_reading(node::NodeContext& ctx, const eventlog::EventLogReader& reader) {
  if (reader.error()) {
    ctx.log().error("{} (the {} records before it were read)", reader.error()->message(),
                    reader.records_read());
    return 1;
  }
  return 0;
}

int run_play(node::NodeContext& ctx, const Options& o) {
  ctx.check_params();
  const auto pace = sources::parse_pace(o.pace);
  auto reader = eventlog::open_log_reader(o.log_path);
  auto& rt = ctx.runtime();
  rt.install_signal_handlers();
  rt.start();
  // As recorded: each event goes out on the port of the node that sent it, under that node's
  // name, so the running system receives it where it always does. Otherwise all on our port.
  std::map<std::string, std::unique_ptr<transport::Publisher>> publishers;
  auto publisher_for = [&](const std::string& node) -> transport::Publisher& {
    if (o.on_bag_port || node.empty()) return rt.publisher();
    auto it = publishers.find(node);
    if (it != publishers.end()) return it->second ? *it->second : rt.publisher();
    const auto* ep = rt.deployment().find(node);
    if (ep == nullptr || node == ctx.name()) {
      ctx.log().warn(
          "node '{}' of the log is not in the deployment: its events go out on the bag's port",
          node);
      publishers[node] = nullptr;
      return rt.publisher();
    }
    auto opts = node::transport_options(rt.deployment(), node, rt.options().key);
    auto pub = std::make_unique<transport::Publisher>(rt.executor().context(), opts, "0.0.0.0",
                                                      ep->port, rt.clock(), rt.logger());
    pub->start();
    ctx.log().info("replaying '{}' events on port {}", node, ep->port);
    return *(publishers[node] = std::move(pub));
  };
  // Read everything first: publishers must be listening before subscribers are awaited.
  std::vector<std::pair<eventlog::EventRecord, std::string>> records;
  while (auto r = reader->next()) {
    auto m = eventlog::parse_event(*r);
    const auto* h = m ? wire::header_of(*m) : nullptr;
    std::string node = h ? h->node() : std::string();
    publisher_for(node);
    records.emplace_back(std::move(*r), std::move(node));
  }
  const int status = finish_reading(ctx, *reader);
  const auto deadline = rt.clock().now_ns() + static_cast<clock::Nanos>(o.wait_timeout_s * 1e9);
  auto subscribers = [&] {
    std::size_t n = o.on_bag_port || publishers.empty() ? rt.publisher().subscriber_count() : 0;
    for (const auto& [name, p] : publishers)
      if (p) n += p->subscriber_count();
    return n;
  };
  while (subscribers() < o.wait_subscribers) {
    if (rt.wait_for_stop(milliseconds(5))) return 0;
    if (rt.clock().now_ns() > deadline) {
      ctx.log().error("only {} of {} subscribers connected within {} s", subscribers(),
                      o.wait_subscribers, o.wait_timeout_s);
      return 4;
    }
  }
  ctx.log().info("playing {} events from {} at {} pace", records.size(), o.log_path,
                 sources::pace_name(pace));
  const auto start_ns = rt.clock().now_ns();
  const auto first_ns = records.empty() ? 0 : records.front().first.arrival_time_ns;
  std::uint64_t played = 0;
  // As fast as possible, but never faster than the subscribers take it: a replay must not lose
  // what a live run would have delivered. Keep every queue below half its bound.
  const std::size_t high_water = std::max<std::size_t>(1, rt.options().max_queue_frames / 2);
  for (const auto& [r, node] : records) {
    if (rt.stop_requested()) break;
    if (pace == sources::Pace::kRealtime)
      rt.clock().sleep_until_ns(start_ns + (r.arrival_time_ns - first_ns));
    auto& pub = publisher_for(node);
    while (pub.deepest_queue_frames() >= high_water && !rt.stop_requested())
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    pub.publish_frame(r.type,
                      std::make_shared<const std::string>(wire::encode_frame(r.type, r.payload)));
    ++played;
  }
  for (auto& [name, p] : publishers)
    if (p) p->wait_until_idle(milliseconds(2000));
  rt.publisher().wait_until_idle(milliseconds(2000));
  std::cout << "played=" << played << std::endl;
  for (auto& [name, p] : publishers)
    if (p) p->stop();
  rt.shutdown();
  return status;
}

int run_dump(node::NodeContext& ctx, const Options& o) {
  ctx.check_params();
  auto reader = eventlog::open_log_reader(o.log_path);
  while (auto r = reader->next()) std::cout << eventlog::to_json_line(*r) << '\n';
  std::cout.flush();
  return finish_reading(ctx, *reader);
}

int run_convert(node::NodeContext& ctx, const Options& o) {
  ctx.check_params();
  const auto result = eventlog::convert_log(o.log_path, o.convert_out);
  ctx.log().info("converted {} records from {} to {}", result.records, o.log_path, o.convert_out);
  if (result.error) {
    ctx.log().error("{} (the {} records before it were converted)", result.error->message(),
                    result.records);
    return 1;
  }
  return 0;
}

int run_info(node::NodeContext& ctx, const Options& o) {
  ctx.check_params();
  auto reader = eventlog::open_log_reader(o.log_path);
  std::map<std::string, std::uint64_t> by_topic, by_node;
  clock::Nanos first = 0, last = 0;
  std::uint64_t n = 0;
  while (auto r = reader->next()) {
    if (n++ == 0) first = r->arrival_time_ns;
    last = r->arrival_time_ns;
    ++by_topic[std::string(wire::topic_name(r->type))];
    auto m = eventlog::parse_event(*r);
    const auto* h = m ? wire::header_of(*m) : nullptr;
    ++by_node[h ? h->node() : std::string("?")];
  }
  std::cout << fmt::format("file: {}\nformat: {}\nevents: {}\nspan_s: {:.3f}\n", o.log_path,
                           eventlog::to_string(reader->format()), n,
                           static_cast<double>(last - first) / 1e9);
  for (const auto& [t, c] : by_topic) std::cout << fmt::format("topic.{}: {}\n", t, c);
  for (const auto& [t, c] : by_node) std::cout << fmt::format("node.{}: {}\n", t, c);
  return finish_reading(ctx, *reader);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App *record = nullptr, *play = nullptr, *dump = nullptr, *convert = nullptr, *info = nullptr;
  node::NodeProgram program;
  program.program = "sig-bag";
  program.node = "bag";
  program.summary = "sig-bag: record, play, dump and convert sigtrack event logs (.siglog, .jsonl)";
  program.config_required = false;
  program.add_options = [&](CLI::App& app) {
    app.require_subcommand(1);
    record = app.add_subcommand("record", "Record events from running nodes into a log");
    record->add_option("--out,-o", o.out, "Log to write (.siglog or .jsonl)")->required();
    record->add_option("--from", o.from, "Deployment nodes to record (default: all others)")
        ->delimiter(',');
    record->add_option("--endpoint", o.endpoint, "Record one publisher at HOST:PORT instead");
    record->add_option("--topics", o.topics, "Topics (default: all)")->delimiter(',');
    record->add_option("--flush-interval", o.flush_interval_s, "Seconds between flushes to disk")
        ->capture_default_str();
    play = app.add_subcommand("play", "Publish a log's events again");
    play->add_option("log", o.log_path, "Log to play")->required()->check(CLI::ExistingFile);
    play->add_option("--pace", o.pace, "realtime (recorded pace) or fast")->capture_default_str();
    play->add_flag("--on-bag-port", o.on_bag_port, "Publish everything on the bag's own port");
    play->add_option("--wait-subscribers", o.wait_subscribers,
                     "Start once this many subscribers are in");
    play->add_option("--wait-timeout", o.wait_timeout_s, "Seconds to wait for them")
        ->capture_default_str();
    dump = app.add_subcommand("dump", "Print a log as JSON lines");
    dump->add_option("log", o.log_path, "Log to print")->required()->check(CLI::ExistingFile);
    convert = app.add_subcommand("convert", "Convert between .siglog and .jsonl");
    convert->add_option("in", o.log_path, "Input log")->required()->check(CLI::ExistingFile);
    convert->add_option("out", o.convert_out, "Output log")->required();
    info = app.add_subcommand("info", "Summarise a log: events per topic and node, time span");
    info->add_option("log", o.log_path, "Log")->required()->check(CLI::ExistingFile);
  };
  program.run = [&](node::NodeContext& ctx) {
    if (record->parsed()) return run_record(ctx, o);
    if (play->parsed()) return run_play(ctx, o);
    if (dump->parsed()) return run_dump(ctx, o);
    if (convert->parsed()) return run_convert(ctx, o);
    return run_info(ctx, o);
  };
  return node::run_node_main(argc, argv, program);
}
