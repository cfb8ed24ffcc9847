#pragma once
// Stream formation (paper 1 §4.3, paper 2 §3.5): world-frame observations, in capture-time order,
// are connected to the streams of their type:
//   sound    to a sound stream with a harmonic relation of F0 (n:1 or 1:n, n <=
//   max_harmonic_number,
//            within harmonic_tolerance) and within ±sound_max_azimuth_diff_deg;
//   face     to a face stream with the same face ID (the stream's voted ID is the event's best,
//            or a runner-up up to face_id_max_rank) within face_max_distance_m;
//   speaker  to the speaker stream if any ("at most a single speaker event ... always connected")
//            that has the same speaker: its name is the event's best, or a runner-up up to
//            face_id_max_rank (ours: a change of speaker starts a new speaker stream);
//   stereo   to a stereo stream within stereo_max_distance_m.
// Where several streams qualify, the most reliable pairing wins (the least normalised mismatch);
// the detections of one sensor frame go to different streams (optimal greedy pairing). An event
// that finds no stream starts one. A stream without events for more than stream_keepalive_ms
// ends — unless it is a member of an association stream: then it stays as a dormant member and
// ends only after deassociation.missing_ms without events (paper 1 §4.3: 3 s).

#include <cstdint>
#include <memory>
#include <vector>

#include "sigtrack/association/stream.hpp"
#include "sigtrack/association/types.hpp"

namespace sigtrack::association {

struct FormationStats {
  std::uint64_t observations = 0;  // connected or started a stream
  std::uint64_t connected = 0;
  std::uint64_t streams_started = 0;
  std::uint64_t absorbed = 0;    // sound groups of a frame beside their stream's event (by place)
  std::uint64_t not_joined = 0;  // heard while the motor ran, no confirmed stream took it
  std::uint64_t streams_ended = 0;
  std::uint64_t started_behind = 0;      // sound streams started behind from memory (a voice back)
  std::uint64_t tentative_absorbed = 0;  // tentative sound streams absorbed at a confirmation
};

class StreamFormation {
 public:
  StreamFormation(const FormationSettings& formation, const DeassociationRules& deassociation);

  // Observations in capture-time order; consecutive ones of one type and time are one frame.
  void connect(const std::vector<Observation>& observations);
  // Ends the streams whose events stopped (see above) as of `now_ns`; their keys go to `ended`.
  void expire(Nanos now_ns, std::vector<std::uint64_t>& ended);
  // Forgets ended streams.
  void purge_ended();

  // Every stream not yet purged, oldest first.
  const std::vector<std::unique_ptr<Stream>>& streams() const { return streams_; }
  Stream* find(std::uint64_t key);
  const Stream* find(std::uint64_t key) const;
  // Published ids come from one counter, shared with association streams.
  std::uint64_t next_id() { return ++last_id_; }
  std::uint64_t next_key() { return ++last_key_; }
  const FormationStats& stats() const { return stats_; }
  const FormationSettings& settings() const { return formation_; }

  // Whether `stream` may take an event at `t_ns` (its events have not stopped for too long).
  bool accepts(const Stream& stream, Nanos t_ns) const;
  // The mismatch of an observation with a stream (lower is better), or a negative number if the
  // rules of its type do not allow the connection.
  double mismatch(const Stream& stream, const Observation& o) const;

 private:
  void connect_frame(const Observation* first, std::size_t n);
  // FormationSettings::absorb_tentative_duplicates, when `s` has just been confirmed.
  void absorb_tentative_beside(Stream& s, Nanos t_ns);
  // Where sound streams found behind ended (FormationSettings::front_back_memory_ms).
  struct EndedBehind {
    Nanos ended_ns;
    double azimuth_deg;  // world, at its last event
    double f0_hz;
  };
  std::vector<EndedBehind> ended_behind_;
  // Whether a new sound stream from `o` should start behind (a voice back where it was).
  bool remembered_behind(const Observation& o) const;

  FormationSettings formation_;
  DeassociationRules deassociation_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::uint64_t last_id_ = 0;
  std::uint64_t last_key_ = 0;
  FormationStats stats_;
  struct Pair {
    double cost;
    std::uint32_t obs;
    std::uint32_t stream;
  };
  std::vector<Pair> pairs_;  // scratch
  std::vector<char> obs_taken_, stream_taken_;
};

// The harmonic mismatch of two F0s: |r/n - 1| + (n - 1) · tolerance for the nearest n of
// r = max/min (n <= max_n), or a negative number if |r/n - 1| is beyond `tolerance`.
double harmonic_mismatch(double f0_a_hz, double f0_b_hz, int max_n, double tolerance);

}  // namespace sigtrack::association
