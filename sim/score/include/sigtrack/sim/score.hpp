#pragma once
// The tracking scorer (issue 3, "Scoring"): hypotheses (streams or sensor detections) against the
// scene's truth, frame by frame at the truth's 10 ms times, in world azimuth only.
//
//  - CLEAR MOT (Bernardin & Stiefelhagen 2008): per frame, last frame's correspondences are kept
//    while still within the gate; the rest are assigned optimally (most matches, then the least
//    total azimuth error: Hungarian method). MOTA = 1 - (misses + false positives + ID switches)
//    / ground-truth count; MOTP = mean |azimuth error| of the matches, degrees. An ID switch is a
//    person matched to a different hypothesis than at their last match (also across a gap).
//  - IDF1 (Ristani et al. 2016): one global one-to-one assignment of person names to hypothesis
//    ids maximising the frames where the pair is within the gate (IDTP);
//    IDF1 = 2 IDTP / (2 IDTP + IDFP + IDFN).
//  - Coverage per person: fraction of the person's counted frames in which they were matched.
//  - False events per minute: a false event is a hypothesis becoming unmatched (a run of frames in
//    which one hypothesis id is a false positive); false positive frames are reported too. Per
//    10 ms frame counts would report one spurious stream of 1 s as "100 false events".
//
// A person counts in a frame when they speak or can be seen (streams; per sensor, see
// counts_for()). A person who does not count is "don't care": a hypothesis within the gate of
// such a person and of no counted person is neither a match nor a false positive (a stream may
// rightly remember a person who just fell silent), and it is left out of IDF1 too.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace sigtrack::sim {

struct Hypothesis {
  std::uint64_t id = 0;  // stream id (ID metrics follow it)
  double world_azimuth_deg = 0.0;
};

struct GroundTruthObject {
  std::string name;
  double world_azimuth_deg = 0.0;
  bool counts = true;  // speaking or visible at this moment
};

struct ScoreFrame {
  double t_s = 0.0;
  std::vector<GroundTruthObject> truth;
  std::vector<Hypothesis> hypotheses;
};

struct ScoreOptions {
  double gate_deg = 10.0;       // a match is within this azimuth distance (inclusive)
  double frame_step_s = 0.010;  // duration one frame stands for (the truth's 10 ms)
};

struct AzimuthErrorStats {
  std::uint64_t count = 0;       // matches
  double mean_signed_deg = 0.0;  // bias: hypothesis minus truth, wrapped to (-180, 180]
  double mean_abs_deg = 0.0;     // = MOTP
  double rms_deg = 0.0;
  double p95_abs_deg = 0.0;  // nearest-rank 95th percentile
  double max_abs_deg = 0.0;
};

struct PersonScore {
  std::string name;
  std::uint64_t counted_frames = 0;
  std::uint64_t matched_frames = 0;
  double coverage = 0.0;            // matched / counted; NaN if never counted
  double mean_abs_error_deg = 0.0;  // over this person's matches; NaN if none
  std::uint64_t id_switches = 0;
  std::uint64_t idf1_hypothesis = 0;  // the id IDF1 assigned to this person (0 = none)
  bool idf1_assigned = false;
};

// One ID switch: where it happened and between which hypotheses (a user reading a score wants to
// know when and where their tracker lost a person).
struct IdSwitch {
  double t_s = 0.0;  // the frame's time
  std::string person;
  std::uint64_t from_id = 0;  // the person's hypothesis at their last match
  std::uint64_t to_id = 0;
};

inline constexpr double kNotDefined = std::numeric_limits<double>::quiet_NaN();

struct ScoreResult {
  double gate_deg = 10.0;
  std::uint64_t frames = 0;
  double duration_s = 0.0;  // frames × frame_step_s
  // CLEAR MOT
  std::uint64_t ground_truth = 0;  // counted person-frames
  std::uint64_t matches = 0;
  std::uint64_t misses = 0;
  std::uint64_t false_positives = 0;  // hypothesis-frames
  std::uint64_t ignored = 0;          // hypothesis-frames on a person who does not count
  std::uint64_t id_switches = 0;
  std::vector<IdSwitch> switches;  // every ID switch, in time order
  double mota = kNotDefined;       // NaN without ground truth
  double motp_deg = kNotDefined;   // NaN without matches
  // IDF1
  std::uint64_t idtp = 0, idfp = 0, idfn = 0;
  double idf1 = kNotDefined;  // NaN if there is neither truth nor hypothesis
  double idp = kNotDefined;   // IDTP / (IDTP + IDFP)
  double idr = kNotDefined;   // IDTP / (IDTP + IDFN)
  // Others
  AzimuthErrorStats azimuth_error;
  std::uint64_t false_events = 0;
  double false_events_per_minute = kNotDefined;  // NaN for zero duration
  std::vector<PersonScore> people;               // in order of first appearance
};

// Smallest angle between two azimuths, degrees in [0, 180].
double azimuth_distance_deg(double a_deg, double b_deg);
// a - b wrapped to (-180, 180].
double azimuth_difference_deg(double a_deg, double b_deg);

ScoreResult score(const std::vector<ScoreFrame>& frames, const ScoreOptions& options = {});

// Minimum-cost assignment of rows to columns (Hungarian method, O(n^3)); cost[r][c], any shape.
// Returns for each row its column, or -1 if the row got none (more rows than columns).
std::vector<int> min_cost_assignment(const std::vector<std::vector<double>>& cost);

// The result as JSON (NaN → null) and as a human-readable table.
std::string score_to_json(const ScoreResult& result, int indent = 2);
std::string score_to_table(const ScoreResult& result);
// One line of key=value pairs (mota=.. motp_deg=.. ...), for scripts and tests.
std::string score_summary_line(const ScoreResult& result);

}  // namespace sigtrack::sim
