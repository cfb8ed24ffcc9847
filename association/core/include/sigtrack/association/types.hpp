#pragma once
// The types the parts of the Association module hand each other (paper 1 §4.3, paper 2 §3.5),
// and its settings. Every number has the papers' default; config/association.yaml holds the same
// numbers and engine/association_config.hpp reads them.
//
// Time is the shared (master) time base in nanoseconds; azimuths are degrees, 0 = straight
// ahead, positive = counter-clockwise (REP 103); "world" is the room frame, "body" the robot's.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace sigtrack::association {

using Nanos = std::int64_t;

inline constexpr Nanos ms_to_ns(double ms) { return static_cast<Nanos>(std::llround(ms * 1e6)); }
inline constexpr double ns_to_ms(Nanos ns) { return static_cast<double>(ns) * 1e-6; }
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The name of an unrecognised face or voice (a face or speaker event that names nobody).
inline constexpr const char* kUnknownLabel = "unknown";

// The stream types of paper 2 §3.5 (Table 3 gives what each knows of the location).
enum class Modality : std::uint8_t { kSound = 0, kFace = 1, kSpeaker = 2, kStereo = 3 };
inline constexpr int kModalities = 4;
inline constexpr const char* to_string(Modality m) {
  switch (m) {
    case Modality::kSound:
      return "sound";
    case Modality::kFace:
      return "face";
    case Modality::kSpeaker:
      return "speaker";
    case Modality::kStereo:
      return "stereo";
  }
  return "?";
}
// A bit per modality: association streams hold at most one stream of each type.
inline constexpr unsigned modality_bit(Modality m) { return 1U << static_cast<unsigned>(m); }

struct Label {
  std::string name;
  double probability = 0.0;
};

// One detection: a sound group, one face of a frame, one speaker decision, one stereo object.
// The intake fills the body-frame fields from the event; world fields after the body yaw is known.
struct Observation {
  Modality modality = Modality::kSound;
  Nanos time_ns = 0;               // capture time
  std::uint64_t sequence = 0;      // arrival order, to keep equal capture times stable
  std::uint32_t frame_index = 0;   // index within its sensor frame (faces, objects, groups)
  double body_azimuth_deg = kNaN;  // NaN: no location (speaker)
  double azimuth_deg = kNaN;       // world frame
  double distance_m = kNaN;        // NaN: unknown (sound)
  double elevation_deg = kNaN;     // NaN: unknown (sound, stereo without it)
  double f0_hz = 0.0;              // sound
  double reliability = 1.0;        // belief / P_v / detection score of the observation, [0, 1]
  std::vector<Label> labels;       // face, speaker: n-best, best first
  double body_yaw_deg = 0.0;       // body yaw used for the conversion
  bool yaw_flagged = false;        // no motor state within the bound: last known yaw used
  bool joins_only = false;         // sound heard while the motor ran: may not start a stream

  bool located() const { return !std::isnan(body_azimuth_deg); }
  bool has_distance() const { return !std::isnan(distance_m); }
};

// ---------------------------------------------------------------- settings

struct MotorSettings {
  // Linear regression over this many motor states on each side of an event's time (ours: one
  // each side is the line through the bracketing states, exact for a potentiometer's clean reading;
  // more smooths a noisy sensor at the cost of rounding the corners of a turn).
  int regression_states_each_side = 1;
  // When no motor state follows an event, extrapolate at most this far past the last one (ours:
  // two motor cycles); beyond, the last yaw is used and the event is flagged.
  double max_extrapolation_ms = 200.0;
};

struct IntakeSettings {
  double short_term_memory_ms = 2000.0;  // paper 1 §4.3: "kept only for 2 seconds"
  double delay_ms = 200.0;               // paper 2 §3.5: "with 200 ms delay"
  MotorSettings motor;
  // Sound events give n-best directions on a 5° grid: the direction is interpolated between the
  // best candidate and its neighbours at most this far away (ours: one grid step; 0: off).
  double sound_refine_window_deg = 5.0;
  // What becomes of a sound event the sensor heard while the motor ran (SoundEvent.motor_noise;
  // ours, "listen when still"): kept as any other, dropped and counted, or taken only by a
  // confirmed sound stream it matches, never starting one (join). With two ears much of what
  // sig-sound hears while turning is the motor at its own apparent direction. Measured on
  // closed-loop recordings of the four bundled scenes (paper 2, Fig. 5, crossing, four in turn),
  // sig-sound re-run on the recorded turns: 40-75 % of those events lay more than 10 deg off every
  // talker (14-28 % at rest); re-associated without them, MOTA 0.09 / 0.13 / 0.30 / 0.30 ->
  // 0.11 / 0.42 / 0.47 / 0.35. Dropping them loses every talker during every turn, and with it the
  // turn that tells a sound's front from its back: the replay scenes (sim event level, which
  // hears as well while turning) keep / join / drop 0.914 / 0.823 / 0.802 (paper 2), 0.983 /
  // 0.983 / 0.780 (Fig. 5), 0.995 all (crossing), 0.917 / 0.929 / 0.817 (four in turn). On the
  // closed-loop recordings of 2026-12-14 (made with drop), re-associated offline: keep / join /
  // drop 0.047 / 0.112 / 0.081, 0.029 / 0.143 / 0.264, 0.272 / 0.258 / 0.235, 0.220 / 0.340 /
  // 0.375: join keeps the confirmed false streams alive through a turn too (Fig. 5: 760 more
  // false-positive frames than drop). Letting only streams seen by a camera take them was drop's
  // figures on both. The library keeps them; config/association.yaml, for sig-sound's two ears,
  // drops them; join suits a sensor whose turning noise is mostly cancelled (4 channels).
  enum class MotorNoiseSound { kKeep, kJoin, kDrop };
  MotorNoiseSound sound_motor_noise = MotorNoiseSound::kKeep;
};

struct FormationSettings {
  double stream_keepalive_ms = 500.0;  // paper 1 §4.3 / paper 2 §3.5: 500 ms
  // Among the streams an event may join, the most reliable wins (paper 1 §4.3); a stream's
  // reliability grows with its age up to this (ours: the association window; 0: nearest wins).
  double reliability_age_ms = 1000.0;
  // A stream is "active" (not in its keep-alive margin) while its last event is at most this old
  // (ours: a little more than the slowest sensor's cycle, the speaker's 200 ms).
  double active_max_gap_ms = 250.0;
  double sound_max_azimuth_diff_deg = 10.0;  // paper 2 §3.5: ±10°
  double harmonic_tolerance = 0.06;          // DESIGN.md / audition: harmonicity 0.06
  int max_harmonic_number = 4;               // ours: F0s related as n:1 up to n = 4
  double face_max_distance_m = 0.40;         // paper 2 §3.5: 40 cm
  // "Same face ID": the stream's ID is the event's best or, up to this rank, a runner-up (ours: 2
  // lets one identification error join its stream, whose vote then corrects it, paper 2 §3.5).
  int face_id_max_rank = 2;
  // Ours: an unrecognised face (face ID "unknown") is nobody in particular, not another person:
  // its event may join any face stream within the 40 cm gate (after the streams whose ID it
  // has), and a stream of unrecognised faces takes a named face at its place. In the closed loop
  // sig-face names a face in some frames and not in others; by "same face ID" each run of
  // unknown frames started a second face stream on one person (a duplicate track).
  bool face_unknown_matches_any = true;
  // A live speaker stream with fewer events than this takes any speaker event (its first name
  // may be an identification error, corrected by the vote); an established one only its own
  // speaker's (same rank rule as faces), so that a change of speaker starts a new stream (ours).
  int speaker_established_events = 4;
  // Ours: a live speaker stream whose best name has less than this many times its runner-up's
  // votes is not sure of its speaker yet: an event naming the runner-up is its own too (its
  // first speaker-ID event was wrong). Else one voice makes two speaker streams, whose two
  // associations share a type and never merge. 0: off.
  double speaker_clear_vote_ratio = 2.0;
  // A dormant speaker stream (an association member whose speaker fell silent) is woken only by
  // an event that names its speaker best, not as its runner-up (ours). A live stream takes its
  // runner-up because one speaker talks at a time and the stream is that talker's; a dormant one
  // has no such claim: 20 % of the sim's speaker events name someone else best, and one naming
  // F second while H talked woke F's stream, which then took H's voice and gave H F's id.
  bool speaker_wakes_on_best_name = true;
  // A face's distance comes from its size and is far less accurate than its direction (about 10 %,
  // sim/events): along the line of sight the face gates (40 cm here, 10 cm face-stereo) widen by
  // this fraction of the distance; across it they stay as the paper has them (ours).
  double face_range_tolerance_rel = 0.2;
  double stereo_max_distance_m = 0.40;  // paper 2 §3.5: 40 cm
  // Events a stream needs before it stands for a person (ours: one false alarm is not a person).
  int sound_confirm_events = 6;
  int face_confirm_events = 2;
  int speaker_confirm_events = 1;
  int stereo_confirm_events = 3;
  // A stream's position at a sync tick: linear regression over its events of this span (ours).
  double position_fit_ms = 500.0;
  // The line's slope is used only when its events span at least this long; a shorter span gives
  // the mean (ours: a slope from a fifth of a second of ±5° sound events is mostly noise).
  double min_slope_span_ms = 300.0;
  // How far past its last event a stream's line is followed (ours: one sync cycle).
  double max_extrapolation_ms = 100.0;
  // The slope of a sound stream's line is fitted with the walker's speed prior (ours): a MAP line,
  // slope = Sxy / (Sxx + (front_back_direction_sd_deg / front_back_walker_speed_sd_deg_s)^2).
  // Least squares over a young stream's few ±5° events gives a slope that carries its position
  // 10-20° off a still talker at the line's end (the four-in-turn replay with 7° sound); the prior
  // pulls a short span's slope towards a still source and leaves a long walk's as it is.
  bool sound_slope_prior = true;
  // Label votes: an event's vote is its probability times (1 + gain · its time into the stream, s)
  // (paper 2 §3.5: "a later connected event has higher belief"; ours: 0.5 makes an event 2 s into
  // the stream count twice as much as the first).
  double label_recency_gain_per_s = 0.5;
  // Two sound streams with a common F0 within the ±10° gate, or two face streams with the same ID
  // within 40 cm, that stay so for more than min_close_fraction of the association window are one
  // person's stream split by an outlier: the younger (or the one outside an association) ends
  // (ours). Stereo streams are never merged: two people crossing are within 40 cm for a while.
  bool merge_duplicates = true;
  // ... with the gates widened by this factor: the two halves of a talker's ±5° events settle
  // about one gate apart, each stream taking the events nearer to it (ours).
  double duplicate_gate_factor = 1.5;
  // Two sound streams of one voice (F0 1:1) side by side this many ticks in a row are merged
  // without waiting for the window (ours; 0: off).
  int duplicate_quick_ticks = 2;
  // When a sound stream is confirmed, the tentative streams of its voice (F0 1:1) within the
  // duplicate gate are absorbed into it, their events its own (ours; needs merge_duplicates).
  bool absorb_tentative_duplicates = true;
  // Sound streams are told apart by place (ours): sig-sound's harmonic grouping splits one real
  // voice into two or three groups of unrelated F0 in the same frames (e.g. 202 and 133 Hz, sub-
  // combs of one voice), each a stream of its own by the papers' common-F0 rule. With this on, a
  // group within the ±10° gate of a stream that took another group of the same frame is absorbed,
  // not a new stream; and two sound streams side by side merge whatever their F0s (the window
  // rule). Joining a stream still needs a common F0 (a false alarm beside a talker does not pull
  // their stream). Two talkers within 15° for half a second cannot be told apart by direction.
  bool sound_streams_by_place = true;
  // Front-back ambiguity of two ears (ours; the papers' hypotheses span only ±90°): a sound at
  // body azimuth θ is heard alike from its mirror ±180° − θ behind the robot. While the body
  // turns, the two world tracks of a sound stream's last front_back_window_ms differ: the wrong
  // one moves at twice the turn's speed past a still source, and bends where the turn does past a
  // walker. Each track is scored as a walker's (a line in time; residuals of sd
  // front_back_direction_sd_deg, speed with a prior of sd front_back_walker_speed_sd_deg_s); the
  // stream moves to the other track when that track's cost is lower by
  // front_back_decision_margin, once the body has turned front_back_min_yaw_span_deg within the
  // window. A track puts each event on its candidate (θ or its mirror) nearer the track's line,
  // so a source the turn carries across the side line (±90°) stays on one track; each new event
  // joins at its candidate nearer the track the stream follows. A sound stream associated with a
  // face or stereo stream is in front.
  bool resolve_front_back = true;
  double front_back_window_ms = 3000.0;            // ours: the papers' 3 s of de-association
  double front_back_min_yaw_span_deg = 10.0;       // ours: 2 x the 5° sound grid
  double front_back_direction_sd_deg = 5.0;        // ours: the papers' ±10° for sound as 2 sd
  double front_back_walker_speed_sd_deg_s = 20.0;  // ours: 0.7 m/s across at 2 m
  double front_back_decision_margin = 9.0;         // ours: a likelihood ratio of e^4.5 (~90:1)
  // A voice back where it was (ours): a new sound stream starts behind when its mirror, not its
  // front reading, is within the sound gate (sound_max_azimuth_diff_deg) of where a sound stream
  // of the same voice (F0 1:1 within harmonic_tolerance) found behind ended in the last
  // front_back_memory_ms. A talker who pauses and speaks again from about the same place
  // behind the robot is then heard there from the first event, not at the front image until the
  // next turn; the stream stays front_back_unresolved, and the front-back test may still move
  // it (0: off).
  double front_back_memory_ms = 10000.0;  // ours: a pause between turns of a conversation
};

struct AssociationRules {
  double sync_interval_ms = 100.0;  // both papers: "synchronized every 100 msec"
  double window_ms = 1000.0;        // "more than 50% of the 1 sec period"
  double min_close_fraction = 0.5;
  double sound_face_max_azimuth_diff_deg = 10.0;    // paper 2: Sound - Face ±10°
  double face_stereo_max_distance_m = 0.10;         // paper 2: Face - Stereo 10 cm
  double stereo_sound_max_azimuth_diff_deg = 10.0;  // paper 2: Stereo - Sound ±10°
  // Ours: two streams with locations are not associated by name (speaker-face, speaker-sound)
  // when that would put directions further apart than the de-association threshold.
  bool check_location_on_name_association = true;
  // Ours (standard multi-object tracking practice): a confirmed stream that is younger than a
  // stream it may be associated with (or than that stream's association stream), within the
  // lower-level gate of it at a tick, is published as joining it (Stream.joining_id) while the
  // rule above accumulates its "more than 50 % of 1 s": it is that person meanwhile, not a
  // second one. This lasts at most window_ms from the stream's first such tick; a stream the rule
  // has not associated by then is its own track again. The rule itself is unchanged.
  bool publish_joining = true;
  // Ours: two association streams within sound_face_max_azimuth_diff_deg of each other for more
  // than min_close_fraction of window_ms, both with a member observed now, whose faces and
  // speakers name at most one person, and without two live members of one type (two people
  // side by side, talkers crossing), are one person's: the older takes the other's members, and
  // of a live and a dormant member of one type the live one stays (paper 2 §3.5 lets no
  // association hold two). In the closed loop a stale face or a voice's second sound stream kept
  // two associations of one person side by side for seconds: their common type forbade the
  // lower-level rule to merge them.
  bool merge_coinciding = false;
  // Ours: an association stream whose sound member left keeps that voice's F0 and takes no sound
  // stream of another F0 (1:1 within the harmonicity tolerance). Off in the shipped config: on
  // real grouping one voice's streams carry F0s 2-4x the voice's, varying from word to word, so
  // the memory kept a person's next sound stream out of their own association (closed loop).
  bool voice_memory = true;
  // Ours: a live speaker stream whose association holds a sound member but no live located
  // member (every sound, face and stereo member dormant) takes the live sound stream the
  // inter-level rule would give an unassociated speaker stream; the dormant sound member leaves.
  // The voice the speaker stream hears now is the live one: in the closed loop a talker's first
  // sound stream, at the folded front image of a voice behind the ears' axis, went dormant while
  // the turn brought their new stream to the right place, and the association stayed at the
  // stale place for up to 3 s beside it (a false track and a missed person).
  bool speaker_follows_live_sound = true;
  // Ours: ... but where the association holds a dormant face or stereo member, only a live sound
  // stream within the de-association gate (deassociation.max_azimuth_diff_deg, paper 1's 30°) of
  // that seen place: a camera's place is no folded image, and a person does not jump further in
  // the dormant member's 3 s. In the closed loop a talker's association (face and stereo seen at
  // 21°, both just gone dormant as the body turned) took the voice of the person 36° beside her
  // through their common "unknown" speaker stream, and both changed ids.
  bool speaker_follows_sound_near_seen_place = true;
  // Ours: two live streams that the lower-level rule associates, but whose associations hold a
  // member of a common type, are associated when that member is dormant on one side and live on
  // the other: the dormant member leaves (paper 2 §3.5 lets no association hold two of a type).
  // A person's face seen again after an occlusion, or their voice's next sound stream, beside
  // the association that still holds the dormant one, was a second track for up to 3 s.
  bool live_member_replaces_dormant = true;
  // Ours (re-identification, standard multi-object tracking practice): a person's face ID names
  // their published track; when a new track is named by a face that an ended track carried up to
  // identity_memory_ms ago, and no live track carries it, the new track takes the ended one's id
  // (whoever follows a person by id keeps following them after they were silent and out of
  // sight). A face names a track once its stream is confirmed and the name has at least
  // identity_min_vote_ratio times the votes of the runner-up. 0: off.
  double identity_memory_ms = 60000.0;
  double identity_min_vote_ratio = 2.0;  // ours: a clear winner of the stream's re-vote
  // Ours: a confirmed speaker stream names its track too when no face does (the same vote
  // ratio), so a talker back after a silence out of sight keeps their id from their first words.
  bool identity_from_speaker = true;
  int identity_speaker_min_events = 2;  // ours: the speaker stream's events before it names
  // Ours: before any name tells, a new track takes the id of the one ended named track (within
  // identity_memory_ms) whose last position is within the lower-level sound gate of it and
  // whose voice it has (F0 1:1 within the harmonic tolerance; a face track: its best face ID is
  // that name). A talker who was silent and out of sight and speaks again from where they were
  // keeps their id from their first words; a name that tells otherwise later renames it.
  bool identity_by_place = true;
  // Ours: ...and a new voice takes by place the id of such a track that was never heard (seen
  // only; its voice cannot tell against it). Four in turn: each talker is seen at the start and
  // out of sight by their first turn; their first sound stream was a new id until the speaker
  // stream named it a few ticks later (two ID switches a talker).
  bool identity_by_place_unheard = true;
};

struct DeassociationRules {
  double missing_ms = 3000.0;          // paper 1 §4.3: "not been found for more than 3 sec"
  double max_azimuth_diff_deg = 30.0;  // paper 1 §4.3: "more than 30°"
  double diverged_ms = 3000.0;         // "... for 3 sec"
};

struct AssociationSettings {
  IntakeSettings intake;
  FormationSettings formation;
  AssociationRules association;
  DeassociationRules deassociation;
  bool publish_tentative_streams = false;  // ours: snapshots carry confirmed streams only
};

}  // namespace sigtrack::association
