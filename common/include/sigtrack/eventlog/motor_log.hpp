#pragma once
// The motor states of an event log (.siglog or .jsonl): what every --motor-log reader needs (the
// offline nodes, sig-motor's replay backend, sig-scene truth).

#include <string>
#include <vector>

#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::eventlog {

// Every MOTOR_STATE record of the log at `path`, in capture-time order (stable for equal times).
// Throws std::runtime_error "<error_prefix><the reader's message>" when the log is damaged.
std::vector<v1::MotorState> read_motor_states(const std::string& path,
                                              const std::string& error_prefix = "");

}  // namespace sigtrack::eventlog
