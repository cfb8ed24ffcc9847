// `--key value` / `--key=value` arguments into overrides.

#include <fmt/format.h>

#include "sigtrack/config/config.hpp"

namespace sigtrack::config {

namespace {

[[noreturn]] void fail(std::string key, std::string detail) {
  throw ConfigError(std::string(kCommandLine), 0, 0, std::move(key), std::move(detail));
}

bool is_option(std::string_view arg) { return arg.size() > 2 && arg.substr(0, 2) == "--"; }

}  // namespace

std::vector<Override> parse_overrides(const std::vector<std::string>& args) {
  std::vector<Override> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (!is_option(arg)) {
      fail("", fmt::format("unexpected argument '{}' (settings are given as --key value or "
                           "--key=value)",
                           arg));
    }
    const std::string_view body = arg.substr(2);
    Override o;
    if (const auto eq = body.find('='); eq != std::string_view::npos) {
      o.key = std::string(body.substr(0, eq));
      o.value = std::string(body.substr(eq + 1));
    } else {
      o.key = std::string(body);
      // A value may start with one '-' (a negative number) but not with "--" (the next option).
      if (i + 1 >= args.size() || is_option(args[i + 1])) {
        fail(o.key, fmt::format("missing value (write --{} VALUE or --{}=VALUE)", o.key, o.key));
      }
      o.value = args[++i];
    }
    if (o.key.empty() || o.key.front() == '.' || o.key.back() == '.' ||
        o.key.find("..") != std::string::npos ||
        o.key.find_first_of("[]= \t") != std::string::npos) {
      fail(o.key, "not a dotted key (names separated by '.', like transport.max_queue_frames)");
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace sigtrack::config
