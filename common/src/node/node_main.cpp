#include "sigtrack/node/node_main.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <iostream>

#ifndef SIGTRACK_SOURCE_CONFIG_DIR
#define SIGTRACK_SOURCE_CONFIG_DIR "config"
#endif

namespace sigtrack::node {

std::filesystem::path default_config_dir() {
  if (const char* env = std::getenv("SIGTRACK_CONFIG_DIR"); env != nullptr && *env != '\0')
    return env;
  return SIGTRACK_SOURCE_CONFIG_DIR;
}

std::shared_ptr<spdlog::logger> make_node_logger(const std::string& name,
                                                 const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  // from_str maps anything unknown to "off": refuse that unless "off" was asked for.
  if (lvl == spdlog::level::off && level != "off")
    throw std::invalid_argument(
        "--log-level: expected trace, debug, info, warn, error, critical or off, got '" + level +
        "'");
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto logger = std::make_shared<spdlog::logger>(name, sink);
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e [%n] %^%l%$ %v");
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::warn);
  return logger;
}

std::pair<std::string, std::uint16_t> parse_host_port(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("expected HOST:PORT, got '" + text + "'");
  const auto port_text = text.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (*end != '\0' || port < 0 || port > 65535)
    throw std::invalid_argument("expected a port 0..65535 in '" + text + "'");
  return {text.substr(0, colon), static_cast<std::uint16_t>(port)};
}

NodeContext::NodeContext(std::string program, CommonOptions common,
                         std::vector<config::Override> overrides, bool config_required)
    : program_(std::move(program)), common_(std::move(common)) {
  for (auto& o : overrides) {
    if (o.key.rfind("deployment.", 0) == 0)
      deployment_overrides_.push_back({o.key.substr(11), o.value});
    else
      param_overrides_.push_back(o);
  }
  logger_ = make_node_logger(common_.name, common_.log_level);
  const std::filesystem::path path = common_.config_path;
  if (!config_required && !std::filesystem::exists(path))
    params_ = config::load_config_string("{}", path.string());
  else
    params_ = config::load_config_file(path);
  params_.apply_overrides(param_overrides_);
  // Every node file starts with a `node` section (config/README.md).
  if (auto node = params_.root().optional_section("node")) {
    const auto file_name = node->get<std::string>("name", common_.name);
    if (!common_.name_given) common_.name = file_name;
    cycle_ms_ = node->get_in_range<double>("cycle_ms", 0.0, 0.0, 60'000.0);
    status_interval_ = std::chrono::milliseconds(
        node->get_in_range<std::int64_t>("status_interval_ms", 1000, 0, 3'600'000));
    if (auto dep = node->optional_path("deployment"); dep && !common_.deployment_given)
      common_.deployment_path = dep->string();
  }
  if (common_.name != logger_->name()) logger_ = make_node_logger(common_.name, common_.log_level);
}

const config::Deployment& NodeContext::deployment() {
  if (!deployment_) {
    deployment_ = config::load_deployment_file(common_.deployment_path, deployment_overrides_);
    logger_->debug("deployment {}: {} nodes, time master '{}'", common_.deployment_path,
                   deployment_->nodes.size(), deployment_->time_master);
  }
  return *deployment_;
}

NodeRuntime& NodeContext::runtime() {
  if (!runtime_) {
    RuntimeSettings s;
    s.node_name = common_.name;
    s.deployment = deployment();
    s.key = config::load_shared_key(s.deployment.auth);
    s.logger = logger_;
    s.status_interval = status_interval_;
    if (!common_.listen.empty()) s.listen_override = parse_host_port(common_.listen);
    runtime_ = std::make_unique<NodeRuntime>(std::move(s));
  }
  return *runtime_;
}

int run_node_main(int argc, char** argv, const NodeProgram& program) {
  CLI::App app(program.summary, program.program);
  app.allow_extras();  // --some.key value overrides
  app.fallthrough();   // common flags may follow a subcommand
  app.set_help_flag("-h,--help", "Print this help and exit");
  app.footer(
      "Any parameter can be overridden: --section.key VALUE (deployment: --deployment.section.key "
      "VALUE).\n"
      "Config directory: $SIGTRACK_CONFIG_DIR, default " +
      default_config_dir().string());
  CommonOptions common;
  common.name = program.node;
  const auto dir = default_config_dir();
  common.config_path = (dir / (program.node + ".yaml")).string();
  common.deployment_path = (dir / "deployment.yaml").string();
  app.add_option("--config", common.config_path, "Parameter file")->capture_default_str();
  auto* deployment_opt = app.add_option("--deployment", common.deployment_path,
                                        "Deployment file (nodes, hosts, ports, key)")
                             ->capture_default_str();
  app.add_option("--log-level", common.log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  auto* name_opt =
      app.add_option("--name", common.name, "This instance's node name")->capture_default_str();
  app.add_option("--listen", common.listen, "HOST:PORT to publish on instead of the deployment's");
  if (program.add_options) program.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    // Extras left by CLI11, in their original order (subcommands keep their own).
    common.deployment_given = deployment_opt->count() > 0;
    common.name_given = name_opt->count() > 0;
    std::vector<std::string> extras = app.remaining(true);
    for (const auto* sub : app.get_subcommands()) {
      auto rest = sub->remaining(true);
      extras.insert(extras.end(), rest.begin(), rest.end());
    }
    const auto overrides = config::parse_overrides(extras);
    NodeContext ctx(program.program, common, overrides, program.config_required);
    return program.run(ctx);
  } catch (const config::ConfigError& e) {
    std::cerr << program.program << ": configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << program.program << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program.program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace sigtrack::node
