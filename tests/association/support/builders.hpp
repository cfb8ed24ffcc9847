#pragma once
// Hand-built observations: the unit tests put events at exact times and body-frame positions.

#include <cmath>
#include <string>
#include <vector>

#include "sigtrack/association/types.hpp"

namespace sigtrack::association::testing {

inline Nanos s_to_ns(double s) { return static_cast<Nanos>(std::llround(s * 1e9)); }

inline Observation sound(double t_s, double azimuth_deg, double f0_hz = 150.0) {
  Observation o;
  o.modality = Modality::kSound;
  o.time_ns = s_to_ns(t_s);
  o.body_azimuth_deg = azimuth_deg;
  o.f0_hz = f0_hz;
  return o;
}

inline Observation face(double t_s, double azimuth_deg, double distance_m, const std::string& name,
                        std::uint32_t index = 0) {
  Observation o;
  o.modality = Modality::kFace;
  o.time_ns = s_to_ns(t_s);
  o.frame_index = index;
  o.body_azimuth_deg = azimuth_deg;
  o.distance_m = distance_m;
  o.elevation_deg = 0.0;
  o.labels = {{name, 0.9}, {"someone_else", 0.05}};
  o.reliability = 0.9;
  return o;
}

inline Observation stereo(double t_s, double azimuth_deg, double distance_m,
                          std::uint32_t index = 0) {
  Observation o;
  o.modality = Modality::kStereo;
  o.time_ns = s_to_ns(t_s);
  o.frame_index = index;
  o.body_azimuth_deg = azimuth_deg;
  o.distance_m = distance_m;
  return o;
}

inline Observation speaker(double t_s, const std::string& name) {
  Observation o;
  o.modality = Modality::kSpeaker;
  o.time_ns = s_to_ns(t_s);
  o.labels = {{name, 0.8}, {"someone_else", 0.1}};
  o.reliability = 0.8;
  return o;
}

}  // namespace sigtrack::association::testing
