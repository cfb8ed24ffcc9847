#pragma once
// Two channels (ears only): the motor's own spectrum while it runs, one template per band of
// motor speed (issue 4, step 6: "with two channels only, suppress the bins/frames it dominates").
//
// A motor's noise changes with its speed: a gear whine whose pitch follows it and broadband noise
// whose level grows with it. One running spectrum for every speed is always learning the last
// speed: a body that accelerates to 150 deg/s and back within a second never gives it time, and
// the unlearned noise then passes as peaks, whose chance combs become "voices" at the motor's own
// apparent direction (in closed-loop runs of the bundled scenes 75 % of the events while the body
// turned were such). So the spectrum is kept per speed band, as robots' ego-noise templates are
// indexed by the joints' state (Ince et al., "Ego noise suppression of a robot using template
// subtraction", IROS 2009): a band's template is learned whenever the motor runs at that speed,
// and kept for the next turn at it.
//
// Per band b and bin k, with p the ears' mean power of the frame:
//   first frame of the band:  T <- p           (the whole frame is taken for motor noise)
//   p < T * margin:           T <- T + beta (p - T)    the running mean of what the motor explains
//   otherwise:                T <- T * (1 + beta)      a louder motor is still learned, slowly
// A peak is the motor's when its power is below margin * T of the band of the frame's speed; a
// peak above it has T as its floor while the motor runs (the room's floor is far below the
// motor's noise, and a chance comb of the motor's own peaks would pass the voicing gate's SNR).
// beta = 1 - exp(-hop / time_constant).
#include <cstddef>
#include <span>
#include <vector>

namespace sigtrack::audition {

struct MotorNoiseTemplatesConfig {
  double margin_db = 6.0;           // a peak must beat the template by this to count
  double time_constant_ms = 300.0;  // of the running mean
  // Width of a speed band (deg/s); 0: one template for every speed. Speeds above
  // max_speed_deg_s share the last band.
  double band_deg_s = 20.0;
  double max_speed_deg_s = 400.0;
};

class MotorNoiseTemplates {
 public:
  // Throws std::invalid_argument for a bad config or frame period.
  MotorNoiseTemplates(const MotorNoiseTemplatesConfig& config, double frame_period_s);

  // The band of |speed_deg_s|.
  std::size_t band_of(double speed_deg_s) const;
  // Learns one frame's power per bin (the ears' mean |X|^2) into the band of `speed_deg_s`.
  void learn(std::span<const double> power, double speed_deg_s);
  // Whether a peak of `power` at `bin` is the motor's at `speed_deg_s` (false for a band never
  // learned, or a bin it does not have).
  bool explains(int bin, double power, double speed_deg_s) const;
  // The template's power at `bin` for `speed_deg_s` (0 for a band never learned).
  double power(int bin, double speed_deg_s) const;
  // How many bands have a template.
  std::size_t learned_bands() const;

 private:
  MotorNoiseTemplatesConfig config_;
  double beta_;
  double margin_;
  std::vector<std::vector<double>> templates_;  // per band; empty until learned
};

}  // namespace sigtrack::audition
