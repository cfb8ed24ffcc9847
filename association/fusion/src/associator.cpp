#include "sigtrack/association/associator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <utility>

namespace sigtrack::association {
namespace {

std::uint64_t pair_key(std::uint64_t a, std::uint64_t b) {
  if (a > b) std::swap(a, b);
  return (a << 32) ^ b;
}

bool older(const Stream& a, const Stream& b) {
  return a.start_ns() != b.start_ns() ? a.start_ns() < b.start_ns() : a.id() < b.id();
}

// The association's most accurate member by location (stereo, then face, then sound) among
// those `keep` accepts; nullptr if none.
template <class Keep>
const Stream* most_accurate_member(const StreamFormation& formation, const AssociationStream& a,
                                   Keep keep) {
  const Stream* best = nullptr;
  for (const auto k : a.members) {
    const Stream* s = formation.find(k);
    if (s == nullptr || !keep(*s)) continue;
    if (best == nullptr || location_rank(s->modality()) < location_rank(best->modality())) best = s;
  }
  return best;
}

}  // namespace

int location_rank(Modality m) {
  switch (m) {
    case Modality::kStereo:
      return 0;
    case Modality::kFace:
      return 1;
    case Modality::kSound:
      return 2;
    case Modality::kSpeaker:
      return 3;
  }
  return 3;
}

Associator::Associator(const AssociationSettings& settings, StreamFormation& formation)
    : settings_(settings), formation_(formation) {
  const double n = settings.association.window_ms / settings.association.sync_interval_ms;
  window_ticks_ = static_cast<std::size_t>(std::max(1.0, std::round(n)));
}

AssociationStream* Associator::group_of(const Stream& s) {
  if (s.association() == 0) return nullptr;
  for (auto& a : associations_)
    if (a.key == s.association() && !a.ended) return &a;
  return nullptr;
}

const AssociationStream* Associator::association_of(const Stream& s) const {
  if (s.association() == 0) return nullptr;
  for (const auto& a : associations_)
    if (a.key == s.association() && !a.ended) return &a;
  return nullptr;
}

std::uint64_t Associator::association_id_of(const Stream& s) const {
  const auto* a = association_of(s);
  return a != nullptr ? a->id : 0;
}

unsigned Associator::types_of(const Stream& s) const {
  const auto* a = association_of(s);
  if (a == nullptr) return modality_bit(s.modality());
  unsigned bits = 0;
  for (const auto k : a->members)
    if (const Stream* m = formation_.find(k)) bits |= modality_bit(m->modality());
  return bits;
}

bool Associator::live(const Stream& s, Nanos t_ns) const {
  return !s.ended() && static_cast<double>(t_ns - s.last_event_ns()) <=
                           settings_.formation.stream_keepalive_ms * 1e6;
}

bool Associator::may_associate(const Stream& a, const Stream& b) const {
  if (!a.confirmed() || !b.confirmed() || a.ended() || b.ended()) return false;
  const auto* ga = association_of(a);
  const auto* gb = association_of(b);
  if (ga != nullptr && ga == gb) return false;  // already together
  // Paper 2 §3.5: not associated yet -> different types; associated -> no common type.
  return (types_of(a) & types_of(b)) == 0;
}

double Associator::close_fraction(std::uint64_t ka, std::uint64_t kb) const {
  const auto it = pairs_.find(pair_key(ka, kb));
  if (it == pairs_.end()) return 0.0;
  // Slots older than the newest evaluation count as "not close".
  const auto age = tick_index_ - it->second.last_tick;
  if (age >= window_ticks_) return 0.0;
  int count = 0;
  for (std::size_t i = 0; i + age < window_ticks_; ++i)
    count += it->second.close[(it->second.last_tick + window_ticks_ - i) % window_ticks_];
  return static_cast<double>(count) / static_cast<double>(window_ticks_);
}

bool Associator::close_now(std::uint64_t ka, std::uint64_t kb) const {
  const auto it = pairs_.find(pair_key(ka, kb));
  return it != pairs_.end() && it->second.last_tick == tick_index_ &&
         it->second.close[tick_index_ % window_ticks_] != 0;
}

std::uint64_t Associator::joining_id_of(const Stream& s) const {
  const auto it = joining_.find(s.key());
  return it != joining_.end() ? it->second.target_id : 0;
}

void Associator::record_pair(std::uint64_t ka, std::uint64_t kb, bool close) {
  auto& h = pairs_[pair_key(ka, kb)];
  if (h.close.empty()) {
    h.close.assign(window_ticks_, 0);
    h.last_tick = tick_index_;
    h.close[tick_index_ % window_ticks_] = close ? 1 : 0;
    h.run = close ? 1 : 0;
    return;
  }
  h.run = close ? (tick_index_ - h.last_tick == 1 ? h.run + 1 : 1) : 0;
  // Clear the slots of ticks in which the pair was not evaluated.
  const auto gap = std::min<std::uint64_t>(tick_index_ - h.last_tick, window_ticks_);
  for (std::uint64_t i = 1; i <= gap; ++i) h.close[(h.last_tick + i) % window_ticks_] = 0;
  h.last_tick = tick_index_;
  h.close[tick_index_ % window_ticks_] = close ? 1 : 0;
}

void Associator::remove_member(AssociationStream& a, std::uint64_t key) {
  std::erase(a.members, key);
  a.diverged_since.erase(key);
  if (Stream* s = formation_.find(key)) s->set_association(0);
}

void Associator::dissolve_if_single(AssociationStream& a) {
  if (a.ended || a.members.size() >= 2) return;
  a.ended = true;
  ++stats_.dissolved;
  for (const auto k : a.members) {
    Stream* s = formation_.find(k);
    if (s == nullptr) continue;
    s->set_association(0);
    // The one that is left continues the association's track under its id.
    if (!s->ended()) {
      s->set_id(a.id);
      a.id_handed_over = true;
    }
  }
  a.members.clear();
}

bool Associator::associate(Stream& a, Stream& b, Nanos t_ns, bool check_location) {
  if (!may_associate(a, b)) {
    if ((types_of(a) & types_of(b)) != 0) ++stats_.refused_contradictions;
    return false;
  }
  if (check_location && settings_.association.check_location_on_name_association) {
    const Position pa = group_position(a, t_ns);
    const Position pb = group_position(b, t_ns);
    if (pa.located() && pb.located() &&
        azimuth_distance_deg(pa.azimuth_deg, pb.azimuth_deg) >
            settings_.deassociation.max_azimuth_diff_deg)
      return false;
  }
  if (!same_voice_or_unknown(a, b)) {
    ++stats_.refused_contradictions;
    return false;
  }
  AssociationStream* ga = group_of(a);
  AssociationStream* gb = group_of(b);
  if (ga == nullptr && gb == nullptr) {
    AssociationStream n;
    n.key = ++last_key_;
    Stream& founder = older(a, b) ? a : b;
    n.id = founder.id();
    founder.set_id(formation_.next_id());
    n.members = {founder.key(), (&founder == &a ? b : a).key()};
    n.start_ns = std::min(a.start_ns(), b.start_ns());
    a.set_association(n.key);
    b.set_association(n.key);
    associations_.push_back(std::move(n));
    ++stats_.associations_made;
    return true;
  }
  if (ga == nullptr || gb == nullptr) {
    AssociationStream* g = ga != nullptr ? ga : gb;
    Stream& joiner = ga != nullptr ? b : a;
    g->members.push_back(joiner.key());
    joiner.set_association(g->key);
    g->start_ns = std::min(g->start_ns, joiner.start_ns());
    return true;
  }
  merge_associations(*ga, *gb);
  return true;
}

bool Associator::make_room_for(const Stream& a, const Stream& b, Nanos t_ns, bool apply) {
  if (!a.confirmed() || !b.confirmed() || a.ended() || b.ended()) return false;
  AssociationStream* ga = group_of(a);
  AssociationStream* gb = group_of(b);
  if (ga != nullptr && ga == gb) return false;
  const unsigned common = types_of(a) & types_of(b);
  if (common == 0) return false;
  // The member of a type on one side: the association's, or the stream itself.
  const auto member = [&](AssociationStream* g, const Stream& s, Modality m) -> const Stream* {
    if (g != nullptr) return member_of(*g, m);
    return s.modality() == m ? &s : nullptr;
  };
  // At most one leaving member per type; called per candidate pair in update_joining, so no
  // allocation.
  std::array<std::pair<AssociationStream*, std::uint64_t>, kModalities> leaving{};
  std::size_t n_leaving = 0;
  for (const Modality m :
       {Modality::kSound, Modality::kFace, Modality::kStereo, Modality::kSpeaker}) {
    if ((common & modality_bit(m)) == 0) continue;
    const Stream* in_a = member(ga, a, m);
    const Stream* in_b = member(gb, b, m);
    if (in_a == nullptr || in_b == nullptr) return false;
    const bool live_a = live(*in_a, t_ns);
    if (live_a == live(*in_b, t_ns)) return false;  // two people side by side, or no telling
    AssociationStream* g = live_a ? gb : ga;
    if (g == nullptr) return false;  // a lone stream is live here (lower level takes live ones)
    leaving[n_leaving++] = {g, (live_a ? in_b : in_a)->key()};
  }
  if (apply)
    for (std::size_t i = 0; i < n_leaving; ++i) remove_member(*leaving[i].first, leaving[i].second);
  return true;
}

void Associator::merge_associations(AssociationStream& ga, AssociationStream& gb) {
  // The older one takes the other's members.
  AssociationStream* keep = ga.start_ns <= gb.start_ns ? &ga : &gb;
  AssociationStream* gone = keep == &ga ? &gb : &ga;
  if (keep->voice_f0_hz <= 0.0) keep->voice_f0_hz = gone->voice_f0_hz;
  for (const auto k : gone->members) {
    keep->members.push_back(k);
    if (Stream* s = formation_.find(k)) s->set_association(keep->key);
  }
  gone->members.clear();
  gone->ended = true;
  ++stats_.merges;
}

Stream* Associator::member_of(const AssociationStream& a, Modality m) {
  for (const auto k : a.members)
    if (Stream* s = formation_.find(k); s != nullptr && !s->ended() && s->modality() == m) return s;
  return nullptr;
}

std::string Associator::member_label(const AssociationStream& a, Modality m) {
  const Stream* s = member_of(a, m);
  return s == nullptr || s->label() == kUnknownLabel ? std::string() : s->label();
}

bool Associator::merge_coinciding(Nanos t_ns) {
  const auto& rules = settings_.association;
  if (!rules.merge_coinciding) return false;
  // Association keys in the pair histories: bit 31 set, apart from the streams' keys.
  constexpr std::uint64_t kAssociationBit = std::uint64_t{1} << 31;
  constexpr Modality kTypes[] = {Modality::kSound, Modality::kFace, Modality::kStereo,
                                 Modality::kSpeaker};
  bool merged = false;
  auto observed = [&](const AssociationStream& g) {
    return std::any_of(g.members.begin(), g.members.end(), [&](std::uint64_t k) {
      const Stream* s = formation_.find(k);
      return s != nullptr && live(*s, t_ns);
    });
  };
  for (std::size_t i = 0; i < associations_.size(); ++i) {
    for (std::size_t j = i + 1; j < associations_.size(); ++j) {
      AssociationStream& a = associations_[i];
      AssociationStream& b = associations_[j];
      if (a.ended || b.ended || !a.position.located() || !b.position.located()) continue;
      bool same = azimuth_distance_deg(a.position.azimuth_deg, b.position.azimuth_deg) <=
                  rules.sound_face_max_azimuth_diff_deg;
      // At most one name among both's faces and speakers.
      std::string name;
      for (const AssociationStream* g : {&a, &b})
        for (const Modality m : {Modality::kFace, Modality::kSpeaker}) {
          const std::string n = member_label(*g, m);
          if (n.empty()) continue;
          if (!name.empty() && n != name) same = false;
          name = n;
        }
      const std::uint64_t ka = a.key | kAssociationBit;
      const std::uint64_t kb = b.key | kAssociationBit;
      record_pair(ka, kb, same);
      if (!same || !(close_fraction(ka, kb) > rules.min_close_fraction)) continue;
      // Both observed now: a stale association beside a live one may be somebody who left
      // (merging those cost identity in the four-in-turn recordings).
      if (!observed(a) || !observed(b)) continue;
      // The types both hold. Two live members of one type are two people side by side (talkers
      // crossing): no merge.
      std::vector<std::pair<Stream*, Stream*>> common;
      bool two_live = false;
      for (const Modality m : kTypes) {
        Stream* in_a = member_of(a, m);
        Stream* in_b = member_of(b, m);
        if (in_a == nullptr || in_b == nullptr) continue;
        common.emplace_back(in_a, in_b);
        two_live = two_live || (live(*in_a, t_ns) && live(*in_b, t_ns));
      }
      if (two_live) continue;
      // Of a live and a dormant member of one type, the live one stays.
      for (const auto& [in_a, in_b] : common) {
        const bool a_stays = in_a->last_event_ns() >= in_b->last_event_ns();
        remove_member(a_stays ? b : a, (a_stays ? in_b : in_a)->key());
      }
      merge_associations(a, b);
      ++stats_.coinciding_merged;
      merged = true;
    }
  }
  return merged;
}

bool Associator::same_voice_or_unknown(const Stream& a, const Stream& b) const {
  const double fa = group_f0(a);
  const double fb = group_f0(b);
  // The same voice: F0s 1:1 within the harmonicity tolerance.
  return !(fa > 0.0 && fb > 0.0 &&
           harmonic_mismatch(fa, fb, 1, settings_.formation.harmonic_tolerance) < 0.0);
}

double Associator::group_f0(const Stream& s) const {
  const AssociationStream* g = association_of(s);
  if (g == nullptr) return s.modality() == Modality::kSound ? s.f0_hz() : 0.0;
  for (const auto k : g->members)
    if (const Stream* m = formation_.find(k); m != nullptr && m->modality() == Modality::kSound)
      return m->f0_hz();
  return settings_.association.voice_memory ? g->voice_f0_hz : 0.0;
}

Position Associator::group_position(const Stream& s, Nanos t_ns) {
  if (const AssociationStream* g = association_of(s)) return g->position;
  return s.position_at(t_ns);
}

void Associator::merge_duplicates(Nanos t_ns, std::vector<std::uint64_t>& ended) {
  const auto& f = settings_.formation;
  if (!f.merge_duplicates) return;
  scratch_.clear();
  for (const auto& s : formation_.streams())
    if (s->confirmed() && live(*s, t_ns) &&
        (s->modality() == Modality::kSound || s->modality() == Modality::kFace))
      scratch_.push_back(s.get());
  for (std::size_t i = 0; i < scratch_.size(); ++i) {
    for (std::size_t j = i + 1; j < scratch_.size(); ++j) {
      Stream& a = *scratch_[i];
      Stream& b = *scratch_[j];
      if (a.ended() || b.ended() || a.modality() != b.modality()) continue;
      const Position pa = a.position_at(t_ns);
      const Position pb = b.position_at(t_ns);
      bool same = false;
      if (a.modality() == Modality::kSound)
        same = (f.sound_streams_by_place ||
                harmonic_mismatch(a.f0_hz(), b.f0_hz(), f.max_harmonic_number,
                                  f.harmonic_tolerance) >= 0.0) &&
               azimuth_distance_deg(pa.azimuth_deg, pb.azimuth_deg) <=
                   f.duplicate_gate_factor * f.sound_max_azimuth_diff_deg;
      else
        same = a.label() == b.label() &&
               within_face_gate(pa, pb, f.duplicate_gate_factor * f.face_max_distance_m,
                                f.face_range_tolerance_rel);
      // Pair keys of same-type pairs never collide with lower-level pairs (different types).
      record_pair(a.key(), b.key(), same);
      // Like an association: side by side for more than min_close_fraction of the window.
      // Sooner for one voice (F0 1:1) side by side for duplicate_quick_ticks ticks in a row.
      const bool same_voice =
          a.modality() == Modality::kSound &&
          harmonic_mismatch(a.f0_hz(), b.f0_hz(), 1, f.harmonic_tolerance) >= 0.0;
      const bool quick = same_voice && f.duplicate_quick_ticks > 0 &&
                         pairs_[pair_key(a.key(), b.key())].run >= f.duplicate_quick_ticks;
      if (!quick && !(close_fraction(a.key(), b.key()) > settings_.association.min_close_fraction))
        continue;
      // Keep the associated one; else the older.
      Stream* keep = &a;
      if ((a.association() != 0) != (b.association() != 0))
        keep = a.association() != 0 ? &a : &b;
      else
        keep = older(a, b) ? &a : &b;
      Stream* gone = keep == &a ? &b : &a;
      gone->end();
      ended.push_back(gone->key());
      ++stats_.duplicates_merged;
    }
  }
}

void Associator::lower_level(Nanos t_ns) {
  const auto& rules = settings_.association;
  scratch_.clear();
  for (const auto& s : formation_.streams())
    if (s->confirmed() && live(*s, t_ns) && s->modality() != Modality::kSpeaker)
      scratch_.push_back(s.get());
  // Synchronised positions of this tick.
  std::vector<Position> pos(scratch_.size());
  for (std::size_t i = 0; i < scratch_.size(); ++i) pos[i] = scratch_[i]->position_at(t_ns);
  for (std::size_t i = 0; i < scratch_.size(); ++i) {
    for (std::size_t j = i + 1; j < scratch_.size(); ++j) {
      Stream& a = *scratch_[i];
      Stream& b = *scratch_[j];
      if (a.modality() == b.modality()) continue;
      const unsigned pair = modality_bit(a.modality()) | modality_bit(b.modality());
      bool close = false;
      if (pair == (modality_bit(Modality::kSound) | modality_bit(Modality::kFace)))
        close = azimuth_distance_deg(pos[i].azimuth_deg, pos[j].azimuth_deg) <=
                rules.sound_face_max_azimuth_diff_deg;
      else if (pair == (modality_bit(Modality::kFace) | modality_bit(Modality::kStereo)))
        close = within_face_gate(pos[i], pos[j], rules.face_stereo_max_distance_m,
                                 settings_.formation.face_range_tolerance_rel);
      else if (pair == (modality_bit(Modality::kStereo) | modality_bit(Modality::kSound)))
        close = azimuth_distance_deg(pos[i].azimuth_deg, pos[j].azimuth_deg) <=
                rules.stereo_sound_max_azimuth_diff_deg;
      else
        continue;
      record_pair(a.key(), b.key(), close);
      if (a.association() != 0 && a.association() == b.association()) continue;
      // "continues for more than 50% of a 1 sec period" (paper 2 §3.5).
      if (!(close_fraction(a.key(), b.key()) > rules.min_close_fraction)) continue;
      // With voice memory, a voice other than the dormant sound member's is refused before
      // anything moves (associate() would refuse it after).
      if (rules.live_member_replaces_dormant && !may_associate(a, b) &&
          (!rules.voice_memory || same_voice_or_unknown(a, b)) && make_room_for(a, b, t_ns, true))
        ++stats_.dormant_replaced;
      associate(a, b, t_ns, false);
    }
  }
}

void Associator::higher_level(Nanos t_ns) {
  for (const auto& sp : formation_.streams()) {
    if (sp->modality() != Modality::kSpeaker || !sp->confirmed() || !live(*sp, t_ns)) continue;
    if (sp->label().empty() || sp->label() == kUnknownLabel) continue;
    for (const auto& f : formation_.streams()) {
      if (f->modality() != Modality::kFace || !f->confirmed() || f->ended()) continue;
      if (f->label() != sp->label()) continue;
      associate(*sp, *f, t_ns, true);
    }
  }
}

void Associator::inter_level(Nanos t_ns) {
  // The face names of a stream's association stream ("" if none, "?" if several disagree).
  auto face_name = [&](const Stream& s) -> std::string {
    const AssociationStream* g = association_of(s);
    if (g == nullptr) return "";
    for (const auto k : g->members)
      if (const Stream* m = formation_.find(k); m != nullptr && m->modality() == Modality::kFace)
        return m->label();
    return "";
  };
  const unsigned sound_bit = modality_bit(Modality::kSound);
  for (const auto& sp : formation_.streams()) {
    if (sp->modality() != Modality::kSpeaker || !sp->confirmed() || !live(*sp, t_ns)) continue;
    // A speaker stream that has its sound already keeps it, unless every located member of its
    // association is dormant: then a live sound stream may take the dormant sound member's place.
    Stream* stale_sound = nullptr;
    AssociationStream* g = group_of(*sp);
    if (types_of(*sp) & sound_bit) {
      if (!settings_.association.speaker_follows_live_sound || g == nullptr) continue;
      bool located_live = false;
      for (const auto k : g->members) {
        Stream* m = formation_.find(k);
        if (m == nullptr || m->modality() == Modality::kSpeaker) continue;
        located_live = located_live || live(*m, t_ns);
        if (m->modality() == Modality::kSound) stale_sound = m;
      }
      if (located_live || stale_sound == nullptr) continue;
    }
    // With the dormant sound member left out, the types the speaker's association would hold.
    const unsigned own_types = types_of(*sp) & ~(stale_sound != nullptr ? sound_bit : 0U);
    // The place a camera saw the association at last (its most accurate dormant face or stereo
    // member), where a live sound stream must be to take the dormant one's place.
    std::optional<double> seen_deg;
    if (stale_sound != nullptr && settings_.association.speaker_follows_sound_near_seen_place) {
      if (const Stream* seen = most_accurate_member(formation_, *g, [](const Stream& m) {
            return m.modality() == Modality::kFace || m.modality() == Modality::kStereo;
          }))
        seen_deg = seen->position_at(t_ns).azimuth_deg;
    }
    Stream* best = nullptr;
    Stream* named = nullptr;
    for (const auto& so : formation_.streams()) {
      if (so->modality() != Modality::kSound || !so->confirmed() || !live(*so, t_ns)) continue;
      if (so.get() == stale_sound) continue;
      if (stale_sound == nullptr) {
        if (!may_associate(*sp, *so)) continue;
      } else if (so->association() == sp->association() || (own_types & types_of(*so)) != 0) {
        continue;
      } else if (seen_deg && azimuth_distance_deg(so->position_at(t_ns).azimuth_deg, *seen_deg) >
                                 settings_.deassociation.max_azimuth_diff_deg) {
        continue;
      }
      // Ours: a sound stream already associated with somebody else's face is not this
      // speaker's; one associated with this speaker's face is (higher level, paper 2 §3.5).
      const std::string face = face_name(*so);
      if (!face.empty() && face != kUnknownLabel && face != sp->label()) continue;
      if (!face.empty() && face == sp->label()) named = so.get();
      // "the nearest start time" (paper 2 §3.5); with one candidate, that one.
      if (best == nullptr || std::llabs(so->start_ns() - sp->start_ns()) <
                                 std::llabs(best->start_ns() - sp->start_ns()))
        best = so.get();
    }
    if (named != nullptr) best = named;
    if (best == nullptr) continue;
    if (stale_sound == nullptr) {
      associate(*sp, *best, t_ns, true);
      continue;
    }
    // The live sound stream takes the dormant one's place. No location check: the association's
    // place is the dormant member's, the stale one being replaced. If the rules refuse the new
    // member (voice memory), the dormant one stays.
    remove_member(*g, stale_sound->key());
    if (associate(*sp, *best, t_ns, false)) {
      ++stats_.speaker_sound_replaced;
    } else {
      g->members.push_back(stale_sound->key());
      stale_sound->set_association(g->key);
    }
  }
}

void Associator::deassociate_diverged(Nanos t_ns) {
  const auto& d = settings_.deassociation;
  for (auto& a : associations_) {
    if (a.ended) continue;
    // The reference: the most accurate live located member.
    const Stream* anchor = most_accurate_member(formation_, a, [&](const Stream& s) {
      return s.modality() != Modality::kSpeaker && live(s, t_ns);
    });
    if (anchor == nullptr) continue;
    const Position ref = anchor->position_at(t_ns);
    std::vector<std::uint64_t> leaving;
    for (const auto k : a.members) {
      Stream* s = formation_.find(k);
      if (s == nullptr || s == anchor || s->modality() == Modality::kSpeaker) continue;
      if (!live(*s, t_ns)) continue;  // a dormant member keeps its place
      const double diff = azimuth_distance_deg(s->position_at(t_ns).azimuth_deg, ref.azimuth_deg);
      if (diff > d.max_azimuth_diff_deg) {
        auto [it, inserted] = a.diverged_since.try_emplace(k, t_ns);
        if (static_cast<double>(t_ns - it->second) >= d.diverged_ms * 1e6) leaving.push_back(k);
      } else {
        a.diverged_since.erase(k);
      }
    }
    for (const auto k : leaving) {
      remove_member(a, k);
      ++stats_.members_diverged;
    }
    dissolve_if_single(a);
  }
}

void Associator::update_positions(Nanos t_ns) {
  for (auto& a : associations_) {
    if (a.ended) continue;
    const Stream* best = nullptr;
    bool best_live = false;
    for (const auto k : a.members) {
      const Stream* s = formation_.find(k);
      if (s == nullptr || s->modality() == Modality::kSpeaker) continue;
      const bool l = live(*s, t_ns);
      // Live before dormant; then stereo, face, sound; then the latest event.
      const auto better = [&] {
        if (best == nullptr) return true;
        if (l != best_live) return l;
        if (location_rank(s->modality()) != location_rank(best->modality()))
          return location_rank(s->modality()) < location_rank(best->modality());
        return s->last_event_ns() > best->last_event_ns();
      }();
      if (better) {
        best = s;
        best_live = l;
      }
    }
    if (best == nullptr) continue;
    Position p = best->position_at(t_ns);
    // Distance and elevation from the most accurate member that has them (paper 2, Table 3:
    // lower level association gives a sound stream distance and elevation).
    if (!p.has_distance() || std::isnan(p.elevation_deg)) {
      const Stream* with_d = nullptr;
      const Stream* with_e = nullptr;
      for (const auto k : a.members) {
        const Stream* s = formation_.find(k);
        if (s == nullptr || s->modality() == Modality::kSpeaker) continue;
        const Position q = s->position_at(t_ns);
        if (q.has_distance() &&
            (with_d == nullptr || location_rank(s->modality()) < location_rank(with_d->modality())))
          with_d = s;
        if (!std::isnan(q.elevation_deg) && with_e == nullptr) with_e = s;
      }
      if (!p.has_distance() && with_d != nullptr)
        p.distance_m = with_d->position_at(t_ns).distance_m;
      if (std::isnan(p.elevation_deg) && with_e != nullptr)
        p.elevation_deg = with_e->position_at(t_ns).elevation_deg;
    }
    a.position = p;
    a.anchor = best->modality();
    for (const auto k : a.members)
      if (const Stream* s = formation_.find(k); s != nullptr && s->modality() == Modality::kSound)
        a.voice_f0_hz = s->f0_hz();
  }
}

void Associator::tick(Nanos t_ns, std::vector<std::uint64_t>& ended) {
  ++tick_index_;
  ++stats_.ticks;
  merge_duplicates(t_ns, ended);
  // A terminated member leaves its association stream (paper 2 §3.5).
  for (const auto k : ended) {
    const Stream* s = formation_.find(k);
    if (s == nullptr || s->association() == 0) continue;
    AssociationStream* a = group_of(*s);
    if (a == nullptr) continue;
    remove_member(*a, k);
    ++stats_.members_missing;
    dissolve_if_single(*a);
  }
  update_positions(t_ns);
  lower_level(t_ns);
  update_positions(t_ns);
  inter_level(t_ns);
  higher_level(t_ns);
  deassociate_diverged(t_ns);
  update_positions(t_ns);
  if (merge_coinciding(t_ns)) update_positions(t_ns);
  mark_sound_in_view();
  update_joining(t_ns);
  reidentify(t_ns);
  // Pair histories of streams that are gone.
  std::erase_if(pairs_,
                [&](const auto& kv) { return tick_index_ - kv.second.last_tick > window_ticks_; });
}

void Associator::update_joining(Nanos t_ns) {
  joining_.clear();
  if (!settings_.association.publish_joining) {
    first_joining_ns_.clear();
    return;
  }
  const double window_ns = settings_.association.window_ms * 1e6;
  const unsigned lower_level_pairs[] = {
      modality_bit(Modality::kSound) | modality_bit(Modality::kFace),
      modality_bit(Modality::kFace) | modality_bit(Modality::kStereo),
      modality_bit(Modality::kStereo) | modality_bit(Modality::kSound)};
  const auto has_rule = [&](Modality a, Modality b) {
    const unsigned pair = modality_bit(a) | modality_bit(b);
    return std::find(std::begin(lower_level_pairs), std::end(lower_level_pairs), pair) !=
           std::end(lower_level_pairs);
  };
  // Oldest first (formation's order), so that a target's own joining is known when it is asked.
  for (const auto& bp : formation_.streams()) {
    Stream& b = *bp;
    if (!b.confirmed() || !live(b, t_ns) || b.association() != 0 ||
        b.modality() == Modality::kSpeaker)
      continue;
    const auto first = first_joining_ns_.find(b.key());
    if (first != first_joining_ns_.end() && static_cast<double>(t_ns - first->second) > window_ns)
      continue;  // the rule had its window: b is its own person
    const Stream* best = nullptr;
    double best_fraction = -1.0;
    for (const auto& mp : formation_.streams()) {
      const Stream& m = *mp;
      if (&m == &b || m.modality() == Modality::kSpeaker) continue;
      // Another type: the lower-level rule; the same type: the duplicate rule (sound, face).
      const bool same_type = m.modality() == b.modality();
      if (same_type ? !settings_.formation.merge_duplicates || b.modality() == Modality::kStereo
                    : !has_rule(b.modality(), m.modality()))
        continue;
      if (!live(m, t_ns) || !older(m, b) || joining_.contains(m.key())) continue;
      // Younger than the association stream too: a member's association may start before it.
      if (const AssociationStream* g = association_of(m);
          g != nullptr && g->start_ns > b.start_ns())
        continue;
      if (!close_now(b.key(), m.key())) continue;
      // Another type: the pair the lower-level rule may associate, directly or by making room
      // (live_member_replaces_dormant). The same voice: against the members that stay; a dormant
      // sound member giving way leaves only voice memory to tell.
      if (!same_type) {
        const bool direct = may_associate(b, m);
        if (!direct && !(settings_.association.live_member_replaces_dormant &&
                         make_room_for(b, m, t_ns, false)))
          continue;
        if ((direct || settings_.association.voice_memory) && !same_voice_or_unknown(b, m))
          continue;
      }
      const double fraction = close_fraction(b.key(), m.key());
      if (fraction > best_fraction) {
        best = &m;
        best_fraction = fraction;
      }
    }
    if (best == nullptr) continue;
    first_joining_ns_.try_emplace(b.key(), t_ns);
    const AssociationStream* g = association_of(*best);
    joining_[b.key()] = Joining{best->key(), g != nullptr ? g->id : best->id()};
  }
  // Forget streams that are gone.
  std::erase_if(first_joining_ns_,
                [&](const auto& kv) { return formation_.find(kv.first) == nullptr; });
}

void Associator::reidentify(Nanos t_ns) {
  const double memory_ns = settings_.association.identity_memory_ms * 1e6;
  if (!(memory_ns > 0.0)) {
    identities_.clear();
    return;
  }
  // The published tracks (one per person: association streams, and the streams that are neither
  // members nor joining), each named by the face ID of its face stream, a member's or a joining
  // one's.
  struct Track {
    AssociationStream* association = nullptr;
    Stream* stream = nullptr;
    std::string name;
    std::uint64_t id() const { return association != nullptr ? association->id : stream->id(); }
    Nanos start_ns() const {
      return association != nullptr ? association->start_ns : stream->start_ns();
    }
    void set_id(std::uint64_t id) const {
      if (association != nullptr)
        association->id = id;
      else
        stream->set_id(id);
    }
  };
  const double ratio = settings_.association.identity_min_vote_ratio;
  // A face names its track; a speaker stream (speaker ID, paper 2 §3.3) names a track that no
  // face names, if identity_from_speaker: a talker back after a silence out of sight is
  // re-identified by voice as soon as speaker ID tells, not only once the camera sees them.
  const auto min_speaker_events =
      static_cast<std::uint64_t>(std::max(1, settings_.association.identity_speaker_min_events));
  const auto stream_name = [&](const Stream& s, Modality by) -> std::string {
    if (s.modality() != by || !s.confirmed() || s.ended()) return "";
    // One speaker-ID event names the wrong person far more often than one face does (ours).
    if (by == Modality::kSpeaker && s.events() < min_speaker_events) return "";
    const auto labels = s.labels();
    if (labels.empty() || labels.front().name == kUnknownLabel) return "";
    if (labels.size() > 1 && !(labels[0].probability >= ratio * labels[1].probability)) return "";
    return labels.front().name;
  };
  std::vector<Track> tracks;
  std::unordered_map<std::uint64_t, std::size_t> track_of_key;  // stream key -> track
  for (auto& a : associations_) {
    if (a.ended) continue;
    tracks.push_back(Track{&a, nullptr, ""});
    for (const auto k : a.members) track_of_key[k] = tracks.size() - 1;
  }
  for (const auto& sp : formation_.streams()) {
    if (!sp->confirmed() || sp->ended() || sp->association() != 0 || joining_.contains(sp->key()))
      continue;
    tracks.push_back(Track{nullptr, sp.get(), ""});
    track_of_key[sp->key()] = tracks.size() - 1;
  }
  const auto name_tracks = [&](Modality by) {
    for (const auto& sp : formation_.streams()) {
      std::size_t t = tracks.size();
      if (const auto it = track_of_key.find(sp->key()); it != track_of_key.end()) {
        t = it->second;
      } else if (const auto j = joining_.find(sp->key()); j != joining_.end()) {
        if (const auto tt = track_of_key.find(j->second.target_key); tt != track_of_key.end())
          t = tt->second;
      }
      if (t < tracks.size() && tracks[t].name.empty()) tracks[t].name = stream_name(*sp, by);
    }
  };
  name_tracks(Modality::kFace);
  if (settings_.association.identity_from_speaker) name_tracks(Modality::kSpeaker);
  std::unordered_map<std::uint64_t, std::size_t> live_ids;
  for (std::size_t i = 0; i < tracks.size(); ++i) live_ids[tracks[i].id()] = i;
  std::set<std::string> live_names;
  for (const auto& tr : tracks) {
    if (!tr.name.empty()) live_names.insert(tr.name);
    if (const auto it = identities_.find(tr.id()); it != identities_.end())
      live_names.insert(it->second.name);
  }
  // Where a track is (and, heard only, where its mirror behind the ears would be), its voice, and
  // the best face ID (else speaker ID) of its streams: no vote ratio, a hint and not a name.
  struct Cues {
    double azimuth_deg = kNaN;
    double distance_m = kNaN;  // with a stereo body: where it stands
    bool body = false;
    double mirror_azimuth_deg = kNaN;
    double voice_f0_hz = 0.0;
    std::string face, speaker;
    bool seen = false;
  };
  // Place and voice only: what the identities keep at every tick (cues_of adds the name hints).
  const auto where_of = [&](const Track& tr) {
    Cues c;
    if (tr.association != nullptr) {
      c.azimuth_deg = tr.association->position.azimuth_deg;
      c.distance_m = tr.association->position.distance_m;
      c.voice_f0_hz = tr.association->voice_f0_hz;
    } else {
      const Position p = tr.stream->position_at(t_ns);
      c.azimuth_deg = p.azimuth_deg;
      c.distance_m = p.distance_m;
      c.voice_f0_hz = tr.stream->f0_hz();
    }
    return c;
  };
  const auto cues_of = [&](const Track& tr) {
    Cues c = where_of(tr);
    const auto take = [&c, t_ns](const Stream& s) {
      if (s.ended()) return;
      std::string* hint = s.modality() == Modality::kFace      ? &c.face
                          : s.modality() == Modality::kSpeaker ? &c.speaker
                                                               : nullptr;
      if (hint != nullptr && hint->empty())
        if (const auto labels = s.labels(); !labels.empty()) *hint = labels.front().name;
      if (s.modality() == Modality::kFace || s.modality() == Modality::kStereo) c.seen = true;
      if (s.modality() == Modality::kStereo) c.body = true;
      if (s.modality() == Modality::kSound && std::isnan(c.mirror_azimuth_deg))
        c.mirror_azimuth_deg = s.other_side_position_at(t_ns).azimuth_deg;
    };
    const auto is_part = [&tr](std::uint64_t key) {
      if (tr.association == nullptr) return tr.stream->key() == key;
      return std::find(tr.association->members.begin(), tr.association->members.end(), key) !=
             tr.association->members.end();
    };
    if (tr.association != nullptr) {
      for (const auto k : tr.association->members)
        if (const Stream* m = formation_.find(k)) take(*m);
    } else {
      take(*tr.stream);
    }
    // And the streams joining it (a face the camera found on a stereo body, not associated yet).
    for (const auto& [key, j] : joining_)
      if (is_part(j.target_key))
        if (const Stream* js = formation_.find(key)) take(*js);
    if (c.seen) c.mirror_azimuth_deg = kNaN;  // a camera sees it: in front
    return c;
  };
  // An identity whose track ended more than one tick ago (its ended record is in the last
  // snapshot, and ids are unique in a snapshot) and within the memory.
  const auto reclaimable = [&](const Identity& ident) {
    const double gone_ns = static_cast<double>(t_ns - ident.last_ns);
    return gone_ns > settings_.association.sync_interval_ms * 1e6 && gone_ns <= memory_ns;
  };
  bool renamed = false;
  const auto take_id = [&](Track& tr, std::uint64_t old_id) {
    live_ids.erase(tr.id());
    tr.set_id(old_id);
    live_ids[old_id] = 0;
    renamed = true;
  };
  const auto& f = settings_.formation;
  const double place_gate_deg = settings_.association.sound_face_max_azimuth_diff_deg;
  const double young_ns = settings_.association.window_ms * 1e6;
  if (settings_.association.identity_by_place) {
    for (auto& tr : tracks) {
      if (!tr.name.empty() || identities_.contains(tr.id())) continue;
      if (static_cast<double>(t_ns - tr.start_ns()) > young_ns) continue;  // not new
      const Cues c = cues_of(tr);
      if (std::isnan(c.azimuth_deg)) continue;
      std::uint64_t found = 0;
      int candidates = 0;
      for (const auto& [oid, ident] : identities_) {
        if (live_ids.contains(oid) || live_names.contains(ident.name) || !reclaimable(ident) ||
            std::isnan(ident.last_azimuth_deg))
          continue;
        const bool here =
            azimuth_distance_deg(ident.last_azimuth_deg, c.azimuth_deg) <= place_gate_deg;
        // A voice heard only may come from its mirror behind the ears: someone there counts too.
        const bool mirror =
            !std::isnan(c.mirror_azimuth_deg) &&
            azimuth_distance_deg(ident.last_azimuth_deg, c.mirror_azimuth_deg) <= place_gate_deg;
        if (!here && !mirror) continue;
        const bool same_voice =
            c.voice_f0_hz > 0.0 && ident.voice_f0_hz > 0.0 &&
            harmonic_mismatch(c.voice_f0_hz, ident.voice_f0_hz, 1, f.harmonic_tolerance) >= 0.0;
        const bool same_name = ident.name == (c.face.empty() ? c.speaker : c.face);
        // A body standing where they stood (the stereo gate, 40 cm on the floor).
        const bool same_spot =
            c.body && floor_distance_m(Position{c.azimuth_deg, c.distance_m, kNaN},
                                       Position{ident.last_azimuth_deg, ident.last_distance_m,
                                                kNaN}) <= f.stereo_max_distance_m;
        // A voice where somebody never heard stood (identity_by_place_unheard): nothing tells
        // otherwise, and the ambiguity rule below still asks that nobody else be a candidate.
        const bool unheard = settings_.association.identity_by_place_unheard &&
                             c.voice_f0_hz > 0.0 && !(ident.voice_f0_hz > 0.0);
        if (here && (same_voice || same_name || same_spot || unheard)) {
          found = oid;
          ++candidates;
        } else if (mirror && (same_voice || same_name || !(ident.voice_f0_hz > 0.0))) {
          // Whoever stood at the mirror may be the one heard, unless their voice is known to be
          // another: not telling who.
          ++candidates;
        }
      }
      if (candidates != 1 || found == 0) continue;  // nobody, or not telling who
      take_id(tr, found);
      live_names.insert(identities_[found].name);
    }
  }
  for (auto& tr : tracks) {
    if (tr.name.empty()) continue;
    const std::uint64_t id = tr.id();
    if (const auto it = identities_.find(id); it != identities_.end() && it->second.name == tr.name)
      continue;
    // The latest reclaimable track with this name; none if a live track carries the name.
    std::uint64_t old_id = 0;
    Nanos old_last = 0;
    bool name_live = false;
    for (const auto& [oid, ident] : identities_) {
      if (ident.name != tr.name) continue;
      if (live_ids.contains(oid)) {
        name_live = true;
        continue;
      }
      if (!reclaimable(ident)) continue;
      if (old_id == 0 || ident.last_ns > old_last) {
        old_id = oid;
        old_last = ident.last_ns;
      }
    }
    if (old_id == 0 || name_live) continue;
    take_id(tr, old_id);
  }
  for (const auto& tr : tracks) {
    auto it = identities_.find(tr.id());
    if (tr.name.empty()) {
      // A track keeps its name while it lives (a face that left its association named it).
      if (it == identities_.end()) continue;
    } else if (it == identities_.end()) {
      it = identities_.emplace(tr.id(), Identity{tr.name}).first;
    } else {
      it->second.name = tr.name;
    }
    it->second.last_ns = t_ns;
    const Cues c = where_of(tr);
    if (!std::isnan(c.azimuth_deg)) it->second.last_azimuth_deg = c.azimuth_deg;
    if (!std::isnan(c.distance_m)) it->second.last_distance_m = c.distance_m;
    if (c.voice_f0_hz > 0.0) it->second.voice_f0_hz = c.voice_f0_hz;
  }
  std::erase_if(identities_, [&](const auto& kv) {
    return static_cast<double>(t_ns - kv.second.last_ns) > memory_ns;
  });
  if (!renamed) return;
  // Joining streams name their target by its published id.
  for (auto& [key, j] : joining_) {
    if (const Stream* target = formation_.find(j.target_key)) {
      const AssociationStream* g = association_of(*target);
      j.target_id = g != nullptr ? g->id : target->id();
    }
  }
}

void Associator::mark_sound_in_view() {
  // A sound stream associated with a face or a stereo stream is where a camera sees a person:
  // in front (ours: the front-back test must not move it behind when the robot follows a walker).
  for (const auto& s : formation_.streams())
    if (s->modality() == Modality::kSound) s->set_seen_in_front(false);
  for (const auto& a : associations_) {
    if (a.ended) continue;
    bool seen = false;
    for (const auto k : a.members)
      if (const Stream* m = formation_.find(k);
          m != nullptr && !m->ended() &&
          (m->modality() == Modality::kFace || m->modality() == Modality::kStereo))
        seen = true;
    if (!seen) continue;
    for (const auto k : a.members)
      if (Stream* m = formation_.find(k); m != nullptr && m->modality() == Modality::kSound)
        m->set_seen_in_front(true);
  }
}

void Associator::purge_ended() {
  std::erase_if(associations_, [](const AssociationStream& a) { return a.ended; });
}

}  // namespace sigtrack::association
