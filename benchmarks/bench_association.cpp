// Speed of the Association module (issue 8): events per second through the intake, stream
// formation and association (aim >= 100,000 on one core), and the cost of one sync tick with 20
// live streams (synchronisation, association rules, de-association, the snapshot; aim < 1 ms).
// Single-threaded: the figures are for one core of this machine.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "sigtrack/association/association_engine.hpp"
#include "sigtrack/association/associator.hpp"
#include "sigtrack/association/snapshot.hpp"
#include "sigtrack/association/stream_formation.hpp"

namespace {

using namespace sigtrack::association;

Nanos s_to_ns(double s) { return static_cast<Nanos>(std::llround(s * 1e9)); }

// `people` talkers in view at distinct directions, 20 s, the sensors at paper 2's cycles (sound
// 30 ms, face 150 ms, speaker 200 ms, stereo 50 ms, motor 100 ms), with noise and false alarms.
std::vector<Observation> scenario(int people, double duration_s) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Observation> out;
  auto az_of = [&](int p, double t) {
    return -80.0 + 160.0 * (p + 0.5) / people + 2.0 * std::sin(t);
  };
  for (double t = 0.0; t < duration_s; t += 0.03)
    for (int p = 0; p < people; ++p) {
      Observation o;
      o.modality = Modality::kSound;
      o.time_ns = s_to_ns(t);
      o.body_azimuth_deg = az_of(p, t) + 5.0 * g(rng);
      o.f0_hz = (100.0 + 37.0 * p) * (1.0 + 0.01 * g(rng));
      out.push_back(o);
      if (u(rng) < 0.015) {  // false alarm, 0.5 per second
        o.body_azimuth_deg = -90.0 + 180.0 * u(rng);
        o.f0_hz = 100.0 + 200.0 * u(rng);
        out.push_back(o);
      }
    }
  for (double t = 0.0; t < duration_s; t += 0.15)
    for (int p = 0; p < people; ++p) {
      Observation o;
      o.modality = Modality::kFace;
      o.time_ns = s_to_ns(t);
      o.frame_index = static_cast<std::uint32_t>(p);
      o.body_azimuth_deg = az_of(p, t) + g(rng);
      o.distance_m = 2.0 * (1.0 + 0.1 * g(rng));
      o.elevation_deg = 0.0;
      o.labels = {{"person" + std::to_string(p), 0.8}, {"guest", 0.1}};
      out.push_back(o);
    }
  for (double t = 0.0; t < duration_s; t += 0.05)
    for (int p = 0; p < people; ++p) {
      Observation o;
      o.modality = Modality::kStereo;
      o.time_ns = s_to_ns(t);
      o.frame_index = static_cast<std::uint32_t>(p);
      o.body_azimuth_deg = az_of(p, t) + 0.5 * g(rng);
      o.distance_m = 2.0 * (1.0 + 0.03 * g(rng));
      out.push_back(o);
    }
  for (double t = 0.0; t < duration_s; t += 0.2) {
    Observation o;
    o.modality = Modality::kSpeaker;
    o.time_ns = s_to_ns(t);
    o.labels = {{"person" + std::to_string(static_cast<int>(t / 5.0) % people), 0.8}};
    out.push_back(o);
  }
  std::stable_sort(out.begin(), out.end(), [](const Observation& a, const Observation& b) {
    return a.time_ns < b.time_ns;
  });
  return out;
}

// Events in, stream snapshots out, as the node does: each event added with the clock at its
// capture time + 50 ms (a sensor's latency), the engine advanced after each.
void BM_EventsThroughFormationAndAssociation(benchmark::State& state) {
  const auto events = scenario(static_cast<int>(state.range(0)), 20.0);
  std::vector<sigtrack::v1::StreamSnapshot> snaps;
  std::size_t streams = 0;
  for (auto _ : state) {
    AssociationEngine engine;
    for (double t = 0.0; t <= 21.0; t += 0.1) engine.add_motor_state(s_to_ns(t), 0.0);
    for (const auto& o : events) {
      engine.add(o);
      engine.advance(o.time_ns + s_to_ns(0.05), snaps);
      snaps.clear();
    }
    engine.finish(snaps);
    streams = engine.stats().formation.streams_started;
    benchmark::DoNotOptimize(snaps.data());
    snaps.clear();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(events.size()));
  state.counters["events"] = static_cast<double>(events.size());
  state.counters["streams_started"] = static_cast<double>(streams);
}
BENCHMARK(BM_EventsThroughFormationAndAssociation)->Arg(2)->Arg(5)->Unit(benchmark::kMillisecond);

// One sync tick (expiry, duplicates, the three kinds of association, de-association, positions,
// the snapshot) with 20 live streams: 7 sound, 7 stereo and 6 face streams of 7 people.
void BM_SyncTick20Streams(benchmark::State& state) {
  AssociationSettings settings;
  StreamFormation formation(settings.formation, settings.deassociation);
  Associator associator(settings, formation);
  auto feed = [&](double t) {
    std::vector<Observation> frame;
    for (int p = 0; p < 7; ++p) {
      const double az = -75.0 + 25.0 * p;
      Observation s;
      s.modality = Modality::kSound;
      s.time_ns = s_to_ns(t);
      s.body_azimuth_deg = s.azimuth_deg = az;
      s.f0_hz = 100.0 + 30.0 * p;
      formation.connect({s});
      Observation st = s;
      st.modality = Modality::kStereo;
      st.f0_hz = 0.0;
      st.distance_m = 2.0;
      st.frame_index = static_cast<std::uint32_t>(p);
      frame.push_back(st);
    }
    formation.connect(frame);
    frame.clear();
    for (int p = 0; p < 6; ++p) {
      Observation f;
      f.modality = Modality::kFace;
      f.time_ns = s_to_ns(t);
      f.body_azimuth_deg = f.azimuth_deg = -75.0 + 25.0 * p;
      f.distance_m = 2.0;
      f.elevation_deg = 0.0;
      f.frame_index = static_cast<std::uint32_t>(p);
      f.labels = {{"person" + std::to_string(p), 0.8}};
      frame.push_back(f);
    }
    formation.connect(frame);
  };
  double t = 0.0;
  std::vector<std::uint64_t> ended;
  // Two seconds of history: every pair's window is full, the associations are made.
  for (; t < 2.0; t += 0.1) {
    feed(t);
    formation.expire(s_to_ns(t), ended);
    associator.tick(s_to_ns(t), ended);
    ended.clear();
  }
  std::size_t live = 0;
  for (const auto& s : formation.streams()) live += s->ended() ? 0 : 1;
  for (auto _ : state) {
    state.PauseTiming();
    feed(t);
    state.ResumeTiming();
    formation.expire(s_to_ns(t), ended);
    associator.tick(s_to_ns(t), ended);
    sigtrack::v1::StreamSnapshot snap;
    fill_snapshot(formation, associator, s_to_ns(t), settings, snap);
    benchmark::DoNotOptimize(snap);
    ended.clear();
    t += 0.1;
  }
  state.counters["live_streams"] = static_cast<double>(live);
  state.counters["associations"] = static_cast<double>(associator.associations().size());
}
BENCHMARK(BM_SyncTick20Streams)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
