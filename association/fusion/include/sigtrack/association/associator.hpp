#pragma once
// Association of streams (paper 1 §4.3, paper 2 §3.5), run at every sync tick (100 ms):
//
//  - Duplicates (ours): two sound or face streams the formation rules would join, side by side
//    for more than 50 % of the window, are one; the younger (or the one outside an association)
//    ends. Two sound streams of one voice (F0 1:1) merge after duplicate_quick_ticks ticks.
//  - Synchronisation: every stream's position at the tick from its regression line (a stream
//    without an event in the slot is interpolated the same way).
//  - Lower level, by location: sound-face within ±10°, face-stereo within 10 cm, stereo-sound
//    within ±10°, each close for more than 50 % of the last 1 s (the window's ticks).
//  - Higher level, by name: a speaker stream and a face stream with the same ID.
//  - Inter level: a speaker stream with the only sound stream, or else the one whose start time
//    is nearest its own. Ours: not with a sound stream already associated with another
//    person's face; first with one associated with this speaker's face.
//  - Against contradictions: streams not associated yet only with a different type; associated
//    streams only when their association streams share no type (paper 2 §3.5). Ours: a name
//    association is not made where it would put located members further apart than the
//    de-association threshold (30°); and an association stream remembers its voice (the F0 of
//    its last sound member), so that a sound stream of another F0 does not take the place of a
//    talker who fell silent (two talkers crossing).
//  - De-association: a member whose events stopped for 3 s ends and leaves (formation ends it);
//    a member whose direction differs from the association's by more than 30° for 3 s leaves;
//    an association left with one member dissolves (paper 1 §4.3, paper 2 §3.5).
//  - Position: of the most accurate live member, stereo, then face, then sound (paper 2 §3.5).
//  - Joining (ours, AssociationRules::publish_joining): a young confirmed stream within the
//    lower-level gate of an older stream it may be associated with is, for at most the window
//    from its first such tick, published as joining that stream (or its association stream)
//    instead of as a person of its own, while the 50 %-of-1 s rule accumulates.
//  - Re-identification (ours, AssociationRules::identity_memory_ms): a new published track named
//    by the face (or the speaker stream) of an ended track takes that track's id; a new track not
//    named yet takes it by place and voice (AssociationRules::identity_by_place).
//
// Published ids (ours, why: scorers and the attention node follow a person by id): a new
// association stream takes over the id of its oldest member, which gets a fresh id; when an
// association dissolves to one member, that member takes the association's id back. Ids are never
// reused.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "sigtrack/association/stream_formation.hpp"
#include "sigtrack/association/types.hpp"

namespace sigtrack::association {

struct AssociationStream {
  std::uint64_t key = 0;
  std::uint64_t id = 0;
  std::vector<std::uint64_t> members;  // stream keys, in joining order
  Nanos start_ns = 0;
  Position position;                   // at the last tick
  Modality anchor = Modality::kSound;  // the member the position came from
  double voice_f0_hz = 0.0;            // F0 of its latest sound member, kept after that member left
  bool ended = false;
  bool id_handed_over = false;  // ended by dissolving: its id lives on in the member left
  std::unordered_map<std::uint64_t, Nanos> diverged_since;  // member key -> first tick > 30°
};

struct AssociatorStats {
  std::uint64_t ticks = 0;
  std::uint64_t associations_made = 0;
  std::uint64_t merges = 0;
  std::uint64_t members_missing = 0;   // left because their events stopped (3 s)
  std::uint64_t members_diverged = 0;  // left because of the 30° for 3 s rule
  std::uint64_t dissolved = 0;
  std::uint64_t refused_contradictions = 0;
  std::uint64_t duplicates_merged = 0;
  std::uint64_t coinciding_merged = 0;  // association streams of one person merged (ours)
  // A live member took a dormant one's place (ours): lower level; inter level, a speaker's sound.
  std::uint64_t dormant_replaced = 0;
  std::uint64_t speaker_sound_replaced = 0;
};

class Associator {
 public:
  Associator(const AssociationSettings& settings, StreamFormation& formation);

  // One sync tick at `t_ns`; `ended` holds the keys of streams formation ended up to now (the
  // tick adds the duplicates it ends).
  void tick(Nanos t_ns, std::vector<std::uint64_t>& ended);
  // Forgets ended association streams (after their last snapshot).
  void purge_ended();

  const std::vector<AssociationStream>& associations() const { return associations_; }
  const AssociationStream* association_of(const Stream& s) const;
  // The published id of the association stream `s` belongs to (0: none).
  std::uint64_t association_id_of(const Stream& s) const;
  // Fraction of the window in which the pair was close (0 if never evaluated).
  double close_fraction(std::uint64_t key_a, std::uint64_t key_b) const;
  // The published id of the stream or association stream `s` is joining at the last tick (0:
  // none; see publish_joining).
  std::uint64_t joining_id_of(const Stream& s) const;
  const AssociatorStats& stats() const { return stats_; }

  // Whether `a` and `b` may be associated now (contradiction rules); exposed for tests.
  bool may_associate(const Stream& a, const Stream& b) const;

 private:
  void mark_sound_in_view();
  void update_joining(Nanos t_ns);
  void reidentify(Nanos t_ns);
  // Whether the pair was evaluated at this tick and was close.
  bool close_now(std::uint64_t key_a, std::uint64_t key_b) const;
  // The voice rule: two sound F0s (own or remembered by the association) must be one voice.
  bool same_voice_or_unknown(const Stream& a, const Stream& b) const;
  struct PairHistory {
    std::vector<std::uint8_t> close;  // ring of the window's ticks
    std::uint64_t last_tick = 0;      // tick index of the newest slot
    int run = 0;                      // consecutive close ticks up to the newest
  };
  AssociationStream* group_of(const Stream& s);
  unsigned types_of(const Stream& s) const;
  void merge_associations(AssociationStream& a, AssociationStream& b);
  // Merges one person's association streams side by side (merge_coinciding); true if any.
  bool merge_coinciding(Nanos t_ns);
  // a's member of modality m that has not ended (nullptr if none), and its label ("" when none
  // or unknown).
  Stream* member_of(const AssociationStream& a, Modality m);
  std::string member_label(const AssociationStream& a, Modality m);
  bool live(const Stream& s, Nanos t_ns) const;
  void remove_member(AssociationStream& a, std::uint64_t key);
  void dissolve_if_single(AssociationStream& a);
  bool associate(Stream& a, Stream& b, Nanos t_ns, bool check_location);
  // Ours (live_member_replaces_dormant): for each type that a's and b's associations both hold,
  // a dormant member gives way to a live one of that type; false (nothing changed) if a type has
  // two live or two dormant members. With apply false it only says whether it would.
  bool make_room_for(const Stream& a, const Stream& b, Nanos t_ns, bool apply);
  void merge_duplicates(Nanos t_ns, std::vector<std::uint64_t>& ended);
  void lower_level(Nanos t_ns);
  void higher_level(Nanos t_ns);
  void inter_level(Nanos t_ns);
  void deassociate_diverged(Nanos t_ns);
  void update_positions(Nanos t_ns);
  Position group_position(const Stream& s, Nanos t_ns);
  double group_f0(const Stream& s) const;
  void record_pair(std::uint64_t ka, std::uint64_t kb, bool close);

  AssociationSettings settings_;
  StreamFormation& formation_;
  std::vector<AssociationStream> associations_;
  std::unordered_map<std::uint64_t, PairHistory> pairs_;
  struct Joining {
    std::uint64_t target_key = 0;  // the stream it is close to (or a member of the association)
    std::uint64_t target_id = 0;   // the published id it joins
  };
  std::unordered_map<std::uint64_t, Joining> joining_;         // stream key -> what it joins
  std::unordered_map<std::uint64_t, Nanos> first_joining_ns_;  // stream key -> its first tick
  struct Identity {
    std::string name;                // the face (or speaker) ID that named the track
    Nanos last_ns = 0;               // the last tick the track was live
    double last_azimuth_deg = kNaN;  // world, at that tick
    double last_distance_m = kNaN;
    double voice_f0_hz = 0.0;  // its voice's F0 then (0: never heard)
  };
  std::unordered_map<std::uint64_t, Identity> identities_;  // published id -> its face name
  std::size_t window_ticks_;
  std::uint64_t tick_index_ = 0;
  std::uint64_t last_key_ = 0;
  AssociatorStats stats_;
  std::vector<Stream*> scratch_;
};

// Accuracy order of located members for the association's position: stereo, face, sound.
int location_rank(Modality m);

}  // namespace sigtrack::association
