#pragma once
// The stream snapshot published at every sync tick: every stream with its id, kind, members,
// world azimuth, distance and elevation where known, name labels with belief, age and state.
// Streams ended since the last snapshot appear once more with STREAM_ENDED, so a subscriber sees
// the end (not a dissolved association whose id lives on in its last member: ids are unique in a
// snapshot); tentative streams (too few events yet) are left out unless asked for.

#include "sigtrack/association/associator.hpp"
#include "sigtrack/association/stream_formation.hpp"
#include "sigtrack/proto/sigtrack.pb.h"

namespace sigtrack::association {

v1::StreamState stream_state(const Stream& s, Nanos t_ns, const FormationSettings& settings);
v1::StreamKind stream_kind(Modality m);

// Fills `out.streams` (and only that) for the tick at `t_ns`.
void fill_snapshot(const StreamFormation& formation, const Associator& associator, Nanos t_ns,
                   const AssociationSettings& settings, v1::StreamSnapshot& out);

}  // namespace sigtrack::association
