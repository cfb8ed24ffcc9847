#pragma once
// A stream: a temporal sequence of events of one type (paper 1 §4.3, paper 2 §3.5), with the line
// its recent positions follow (used for matching new events and for synchronisation: "linear
// regression is used for interpolation", paper 1 §4.3) and its re-voted name labels.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "sigtrack/association/types.hpp"

namespace sigtrack::association {

struct Position {
  double azimuth_deg = kNaN;  // world frame
  double distance_m = kNaN;
  double elevation_deg = kNaN;
  bool located() const { return !std::isnan(azimuth_deg); }
  bool has_distance() const { return !std::isnan(distance_m); }
};

// Horizontal distance between two positions with distances (NaN if either has none).
double floor_distance_m(const Position& a, const Position& b);
// Whether two positions (one of them a face's) are within `gate_m`: across the line of sight
// (mean distance × azimuth difference) within gate_m, along it (difference of the distances)
// within gate_m + range_tolerance_rel × the mean distance. False without distances.
bool within_face_gate(const Position& a, const Position& b, double gate_m,
                      double range_tolerance_rel);
// Smallest angle between two azimuths, [0, 180].
double azimuth_distance_deg(double a_deg, double b_deg);
double wrap_azimuth_deg(double a_deg);
// The world azimuth of a sound heard at body azimuth θ with the body at `yaw_deg`: θ in front, or
// its mirror ±180° − θ behind the ears' axis (not wrapped).
double candidate_world_deg(double theta_deg, double yaw_deg, bool behind);

class Stream {
 public:
  Stream(std::uint64_t key, std::uint64_t id, const Observation& first,
         const FormationSettings& settings);

  std::uint64_t key() const { return key_; }  // never changes
  std::uint64_t id() const { return id_; }    // published id (see fusion/associator.hpp)
  void set_id(std::uint64_t id) { id_ = id; }
  Modality modality() const { return modality_; }
  Nanos start_ns() const { return start_ns_; }
  Nanos last_event_ns() const { return last_event_ns_; }
  std::uint64_t events() const { return events_; }
  bool confirmed() const { return confirmed_; }
  bool ended() const { return ended_; }
  void end() { ended_ = true; }
  bool yaw_flagged() const { return yaw_flagged_; }
  double f0_hz() const { return f0_hz_; }
  std::uint64_t association() const { return association_; }
  void set_association(std::uint64_t association_key) { association_ = association_key; }

  void add(const Observation& o);
  // Takes another stream's events as its own (a tentative stream of the same source beside this
  // one, see FormationSettings::absorb_tentative_duplicates): its points and, for a sound, its
  // (θ, ψ) pairs are merged in by time, each on the candidate nearer this stream's track, its
  // votes added, and the lines fitted again. `other` is left as it was (the caller ends it).
  void absorb(const Stream& other);

  // The world azimuth the observation has in this stream: for a sound with front-back resolution
  // on, whichever of its two candidates (front θ, or the mirror ±180° − θ behind) is nearer the
  // track the stream follows over the front-back window (before it has one: its line); otherwise
  // the observation's own world azimuth.
  double world_azimuth_for(const Observation& o) const;
  // Where the stream's line would put it on the other side of the ears (every kept event at its
  // other candidate); not located unless a sound stream with front-back resolution on.
  Position other_side_position_at(Nanos t_ns) const;
  // How far a sound event is from the stream, degrees: the nearest of its line here, its line
  // on the other side (while the body turns, the events of a source on the side the stream has
  // not moved to yet drift away from its line at twice the turn's speed; they are still its own)
  // and the track it follows over the front-back window.
  double sound_azimuth_mismatch_deg(const Observation& o) const;
  // Whether the stream's source is behind the body (|body azimuth| > 90°) by its last event.
  bool behind() const { return behind_; }
  // Set at each sync tick: the stream shares an association with a live face or stereo stream,
  // so a camera sees its source: it stays in front (the front-back test moves it back there).
  void set_seen_in_front(bool seen);
  bool seen_in_front() const { return seen_in_front_; }
  // A prior from memory (FormationSettings::front_back_memory_ms): the stream's events so far are
  // put behind, where a stream of the same voice was found; the front-back test may move them.
  void start_behind();
  // Whether the stream's side is known: the front-back test has had its turn
  // (front_back_min_yaw_span_deg) and found one track cheaper than the other by the margin, or a
  // camera saw the source. Only a sound stream with front-back resolution on can lack it.
  bool side_resolved() const { return side_resolved_; }

  // Where the stream's line puts it at `t_ns`: the regression over its events of the last
  // position_fit_ms, followed at most max_extrapolation_ms past the last event (held after).
  Position position_at(Nanos t_ns) const;
  // The best-voted name and its share of the votes ("" if the type has no names).
  const std::string& label() const { return label_; }
  // Every voted name with its share of the votes, best first.
  std::vector<Label> labels() const;

 private:
  struct Point {
    Nanos t_ns;
    double azimuth_deg;  // unwrapped against the previous point
    double distance_m;
    double elevation_deg;
    double body_azimuth_deg;  // as measured (sound: the front candidate, within ±90°)
    double body_yaw_deg;
  };
  struct SidePoint {
    Nanos t_ns;
    double body_azimuth_deg;
    double body_yaw_deg;
  };
  // A world track over the front-back window: a + slope · (t − t0).
  struct Line {
    Nanos t0_ns = 0;
    double a_deg = kNaN;
    double slope_deg_s = 0.0;
    bool valid() const { return !std::isnan(a_deg); }
    double at(Nanos t_ns) const {
      return a_deg + slope_deg_s * static_cast<double>(t_ns - t0_ns) * 1e-9;
    }
  };
  // One hypothesis of the front-back test: each kept (θ, ψ) on one of its two candidates (pick
  // 1: the mirror behind), the walker line through them and its cost.
  struct SideFit {
    Line line;
    double cost = 0.0;
    std::vector<char> pick;
  };
  // Where the stream's source is at `t_ns`: on its front-back track, else on its line.
  double track_at(Nanos t_ns) const;
  SideFit fit_picks(std::vector<char> pick) const;
  SideFit refine(SideFit fit) const;
  void refit();
  // The front-back test over sides_ (see FormationSettings::resolve_front_back).
  void resolve_front_back();
  void adopt(const SideFit& fit);
  void move_to_side(bool behind);
  void vote(const std::vector<Label>& labels, Nanos t_ns);
  // Adds votes for a name and re-elects the label.
  void add_votes(const std::string& name, double votes);

  const FormationSettings* settings_;
  std::uint64_t key_;
  std::uint64_t id_;
  Modality modality_;
  Nanos start_ns_;
  Nanos last_event_ns_;
  std::uint64_t events_ = 0;
  bool confirmed_ = false;
  bool ended_ = false;
  bool yaw_flagged_ = false;
  double f0_hz_ = 0.0;
  std::uint64_t association_ = 0;
  std::deque<Point> points_;
  std::deque<SidePoint> sides_;  // sound: recent (θ, yaw) pairs for the front-back test
  bool behind_ = false;
  Line side_line_;  // the hypothesis the stream follows (invalid: none yet)
  bool seen_in_front_ = false;
  bool side_resolved_ = false;
  // The fitted lines: value = v0 + slope * (t - fit_t0), seconds.
  Nanos fit_t0_ = 0;
  double az0_ = kNaN, az_slope_ = 0.0;
  double dist0_ = kNaN, dist_slope_ = 0.0;
  double elev_ = kNaN;
  double other_az0_ = kNaN, other_az_slope_ = 0.0;
  std::vector<std::pair<std::string, double>> votes_;
  std::string label_;
};

}  // namespace sigtrack::association
