// Re-identification (AssociationRules::identity_memory_ms): a new track named by the face an
// ended track carried takes the ended track's id; within the memory only, and never while a live
// track carries that name.
#include <gtest/gtest.h>

#include "../support/driver.hpp"

namespace sigtrack::association {
namespace {

using testing::Driver;
using testing::face;
using testing::of_kind;
using testing::stereo;

AssociationSettings exact() {
  AssociationSettings s;
  s.formation.position_fit_ms = 0.0;
  return s;
}

// The published id of the face stream's track at the last snapshot: its association's, its
// target's if joining, else its own (0: no face stream).
std::uint64_t track_id_of_face(const v1::StreamSnapshot& s) {
  const auto faces = of_kind(s, v1::STREAM_FACE);
  if (faces.empty()) return 0;
  if (faces[0].association_id() != 0) return faces[0].association_id();
  if (faces[0].joining_id() != 0) return faces[0].joining_id();
  return faces[0].id();
}

// Mr. A seen at 0° (face and stereo, associated) for 2 s, then gone (out of sight, silent): his
// association stream lives on with dormant members for 3 s (paper 1: missing 3 s) and ends at
// ~5 s. He comes back at 40° after `gap_s`: 4 s (1 s after his track ended) is within a memory of
// 5 s (his track's id again), 9 s (6 s after) is not (a new id). Somebody else (mr_b) coming back
// is a new track either way.
TEST(Reidentify, AFaceSeenAgainWithinTheMemoryGetsItsTracksId) {
  for (const auto& [gap_s, name, same] : std::vector<std::tuple<double, std::string, bool>>{
           {4.0, "mr_a", true}, {9.0, "mr_a", false}, {4.0, "mr_b", false}}) {
    AssociationSettings s = exact();
    s.association.identity_memory_ms = 5000.0;
    Driver d(s);
    d.every(0.0, 2.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "mr_a"); });
    d.every(0.0, 2.0, 0.05, [](double t) { return stereo(t, 0.0, 2.0); });
    d.process_until(1.9);
    const std::uint64_t first = track_id_of_face(d.last());
    ASSERT_NE(first, 0U);
    const double back = 2.0 + gap_s;
    d.every(back, back + 2.0, 0.15, [&](double t) { return face(t, 40.0, 2.0, name); });
    d.every(back, back + 2.0, 0.05, [&](double t) { return stereo(t, 40.0, 2.0); });
    d.process_until(back + 1.9);
    const std::uint64_t second = track_id_of_face(d.last());
    ASSERT_NE(second, 0U);
    EXPECT_EQ(second == first, same) << gap_s << " " << name;
  }
}

// While mr_a's first track lives, a second face named mr_a elsewhere does not take its id.
TEST(Reidentify, NotWhileATrackWithTheNameIsLive) {
  Driver d(exact());
  d.every(0.0, 4.0, 0.15, [](double t) { return face(t, 0.0, 2.0, "mr_a"); });
  d.every(2.0, 4.0, 0.15, [](double t) { return face(t, 60.0, 2.0, "mr_a", 1); });
  d.process_until(3.9);
  const auto faces = of_kind(d.last(), v1::STREAM_FACE);
  ASSERT_EQ(faces.size(), 2U);
  EXPECT_NE(faces[0].id(), faces[1].id());
}

}  // namespace
}  // namespace sigtrack::association
