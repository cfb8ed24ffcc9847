#include "sigtrack/eventlog/motor_log.hpp"

#include <algorithm>
#include <stdexcept>

#include "sigtrack/eventlog/event_log.hpp"

namespace sigtrack::eventlog {

std::vector<v1::MotorState> read_motor_states(const std::string& path,
                                              const std::string& error_prefix) {
  auto reader = open_log_reader(path);
  std::vector<v1::MotorState> states;
  while (auto rec = reader->next()) {
    if (rec->type != v1::MOTOR_STATE) continue;
    const auto msg = parse_event(*rec);
    states.push_back(static_cast<const v1::MotorState&>(*msg));
  }
  if (reader->error()) throw std::runtime_error(error_prefix + reader->error()->message());
  std::stable_sort(states.begin(), states.end(), [](const auto& a, const auto& b) {
    return a.header().capture_time_ns() < b.header().capture_time_ns();
  });
  return states;
}

}  // namespace sigtrack::eventlog
