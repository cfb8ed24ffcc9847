#pragma once
// The simulated body as a backend: the DC gear motor model advanced to each read's time with the
// last PWM written, read through the simulated potentiometer and ADC (counts * scale, as IIO).

#include "sigtrack/motor/backend.hpp"
#include "sigtrack/motor/dc_motor.hpp"

namespace sigtrack::motor {

class SimBackend final : public MotorBackend {
 public:
  SimBackend(const SimPlantConfig& config, const PotentiometerCalibration& calibration,
             clock::Nanos start_ns);

  std::string describe() const override;
  MotorReading read(clock::Nanos now_ns) override;
  void write(const PwmCommand& pwm) override;
  void shutdown() noexcept override;

  DcMotorPlant& plant() { return plant_; }
  SimulatedPotentiometer& potentiometer() { return pot_; }

 private:
  DcMotorPlant plant_;
  SimulatedPotentiometer pot_;
  clock::Nanos now_ns_;
};

}  // namespace sigtrack::motor
