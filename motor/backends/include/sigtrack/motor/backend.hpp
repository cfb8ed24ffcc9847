#pragma once
// Where the PWM goes and the potentiometer comes from (issue 9, "Backends"), one interface with one
// implementation per file, chosen by name in config/motor.yaml (`motor.backend`):
//   sim     the DC gear motor model and its potentiometer (default; demo and closed-loop tests)
//   sysfs   Linux PWM /sys/class/pwm/pwmchipN/pwmM, a direction GPIO, an IIO ADC
//   replay  the body yaw of a motor log (.siglog/.jsonl of MotorState), nothing driven
// A backend is used from one thread (the control loop).

#include <memory>
#include <optional>
#include <string>

#include "sigtrack/clock/clock.hpp"
#include "sigtrack/motor/backend_config.hpp"
#include "sigtrack/motor/types.hpp"

namespace sigtrack::motor {

// A recorded body state, for the replay backend.
struct ReplaySample {
  clock::Nanos recorded_time_ns = 0;  // capture time in the recording
  double yaw_deg = 0.0;
  double velocity_deg_s = 0.0;
  double pwm_duty = 0.0;
  double target_yaw_deg = 0.0;
  bool ended = false;  // past the recording's last state (the sample is the last one)
};

class MotorBackend {
 public:
  virtual ~MotorBackend() = default;
  virtual std::string describe() const = 0;
  // False for replay: nothing is driven, replay() gives the body yaw instead of read().
  virtual bool drives() const { return true; }
  // The potentiometer now (the simulated body first advances to now_ns).
  virtual MotorReading read(clock::Nanos now_ns) = 0;
  // Applies the PWM (disabled = output off).
  virtual void write(const PwmCommand& pwm) = 0;
  // The safe state: duty 0, output disabled. Idempotent; throws nothing.
  virtual void shutdown() noexcept = 0;
  // Replay backends: the recording's state at now_ns.
  virtual std::optional<ReplaySample> replay(clock::Nanos /*now_ns*/) { return std::nullopt; }
};

// The backend named in `config.backend`; `start_ns` is now on the clock the control loop passes
// to read() (the replay starts there, the simulated body's time starts there). Throws
// std::runtime_error naming the path for I/O failures, std::invalid_argument for an unknown name.
std::unique_ptr<MotorBackend> open_motor_backend(const BackendConfig& config,
                                                 const PotentiometerCalibration& calibration,
                                                 clock::Nanos start_ns);

}  // namespace sigtrack::motor
