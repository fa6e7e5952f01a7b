#include "tracking/tracker.h"

#include <map>
#include <set>

#include <gtest/gtest.h>

namespace laflector::tracking {
namespace {

constexpr int64_t kMs = 1000000;

/// Answers the same for every query.
class FixedOracle : public VisibilityOracle {
 public:
  explicit FixedOracle(Visibility v) : v_(v) {}
  Visibility query(int, const Eigen::Vector2d&, const std::vector<Eigen::Vector2d>&, int) const override { return v_; }
  Visibility v_;
};

MeasurementBatch batch(int64_t t_ns, std::vector<Eigen::Vector2d> zs, int sensor = 0) {
  MeasurementBatch b;
  b.stamp_ns = t_ns;
  b.sensors = {sensor};
  for (const auto& z : zs) {
    Measurement m;
    m.z_m = z;
    m.R_m2 = Eigen::Matrix2d::Identity() * 0.03 * 0.03;
    m.sensor = sensor;
    b.measurements.push_back(m);
  }
  return b;
}

std::set<int64_t> ids(const std::vector<TrackView>& v) {
  std::set<int64_t> s;
  for (const auto& t : v) s.insert(t.id);
  return s;
}

TEST(TrackerTest, ConfirmsAfterHitsAndKeepsOneIdentity) {
  TrackerOptions opt;
  Tracker tr(opt);
  int64_t confirmed_at = -1;
  std::set<int64_t> seen_ids;
  for (int k = 0; k < 30; ++k) {
    tr.update(batch(k * 100 * kMs, {{0.1 * k, 1.0}}));
    for (const auto& t : tr.confirmedTracks()) {
      seen_ids.insert(t.id);
      if (confirmed_at < 0) confirmed_at = k;
    }
  }
  EXPECT_EQ(confirmed_at, 3);  // 4th hit, 0.3 s old
  EXPECT_EQ(seen_ids, std::set<int64_t>{1});
  ASSERT_EQ(tr.confirmedTracks().size(), 1u);
  EXPECT_NEAR(tr.confirmedTracks()[0].x(2), 1.0, 0.05);
  EXPECT_EQ(tr.stats().confirmed_ever, 1);
}

TEST(TrackerTest, StaticClutterStaysTentative) {
  TrackerOptions opt;
  ClutterMap clutter;
  for (int k = 0; k < 10; ++k) {
    clutter.addScan();
    if (k % 2) clutter.addDetection({2.05, 2.0});
  }
  EXPECT_TRUE(clutter.isClutter({2.0, 2.0}));
  EXPECT_FALSE(clutter.isClutter({4.0, 2.0}));
  Tracker tr(opt);
  tr.setClutterMap(&clutter);
  for (int k = 0; k < 100; ++k) tr.update(batch(k * 100 * kMs, {{2.0, 2.0}}));
  ASSERT_EQ(tr.tracks().size(), 1u);
  EXPECT_EQ(tr.tracks()[0].state, TrackState::kTentative);
  EXPECT_EQ(tr.stats().confirmed_ever, 0);
  // Once it moves it is a person.
  for (int k = 100; k < 110; ++k) tr.update(batch(k * 100 * kMs, {{2.0 + 0.1 * (k - 99), 2.0}}));
  EXPECT_EQ(tr.stats().confirmed_ever, 1);
  EXPECT_EQ(tr.confirmedTracks().at(0).id, 1);
}

/// Walks a person along y = 2 at 1 m/s from x = 0 (two-leg detections) and
/// feeds lone-leg detections (0.6) on a clutter spot at (2, 2); `stop`: the
/// person stops at the spot and only the lone legs there are left.
TrackerStats flickerRun(const TrackerOptions& opt, bool stop, std::vector<TrackView>* end = nullptr) {
  ClutterMap clutter;
  for (int k = 0; k < 10; ++k) {
    clutter.addScan();
    if (k % 2) clutter.addDetection({2.05, 2.0});
  }
  Tracker tr(opt);
  tr.setClutterMap(&clutter);
  for (int k = 0; k < 60; ++k) {
    const double x = stop ? std::min(0.1 * k, 2.0) : 0.1 * k;
    MeasurementBatch b = batch(k * 100 * kMs, {{x, 2.0}});
    if (std::abs(x - 2.0) < 0.5) b.measurements[0].likelihood = 0.6;  // on the spot: lone legs only
    tr.update(b);
  }
  if (end) *end = tr.confirmedTracks();
  return tr.stats();
}

TEST(TrackerTest, FlickerOnClutterKeepsNoStandingTrackAlive) {
  TrackerOptions opt;
  std::vector<TrackView> end;
  // Someone walking over a clutter spot keeps their track on its lone legs.
  TrackerStats s = flickerRun(opt, false, &end);
  EXPECT_EQ(s.confirmed_ever, 1);
  ASSERT_EQ(end.size(), 1u);
  EXPECT_GT(end[0].x(0), 5.0);
  // A track that came to a stop there is not kept alive by the spot's
  // flicker (stationary_populated_3: 21 s and 15 s on a thin object).
  s = flickerRun(opt, true, &end);
  EXPECT_TRUE(end.empty());
  EXPECT_GT(s.clutter_ignored, 0);
  opt.lifecycle.weak_clutter_ignored = false;
  flickerRun(opt, true, &end);
  EXPECT_EQ(end.size(), 1u);
}

TEST(TrackerTest, SingleSpuriousDetectionNeverConfirms) {
  TrackerOptions opt;
  FixedOracle free(Visibility::kFree);
  Tracker tr(opt, &free);
  tr.update(batch(0, {{2.0, 2.0}}));
  EXPECT_EQ(tr.tracks().size(), 1u);
  EXPECT_EQ(tr.tracks()[0].state, TrackState::kTentative);
  for (int k = 1; k < 10; ++k) tr.update(batch(k * 100 * kMs, {}));
  EXPECT_TRUE(tr.tracks().empty());
  EXPECT_EQ(tr.stats().confirmed_ever, 0);
}

// Walks for 2 s, then detections stop. Returns how long after the last
// detection the track was deleted, and the states seen while unseen.
double deletionDelay(Visibility v, std::set<TrackState>* states, double speed = 1.0) {
  TrackerOptions opt;
  FixedOracle oracle(v);
  Tracker tr(opt, &oracle);
  int k = 0;
  for (; k < 20; ++k) tr.update(batch(k * 100 * kMs, {{speed * 0.1 * k, 0.0}}));
  const int last = k - 1;
  for (; k < 2000; ++k) {
    tr.update(batch(k * 100 * kMs, {}));
    if (tr.tracks().empty()) return 0.1 * (k - last);
    states->insert(tr.tracks()[0].state);
  }
  return 1e9;
}

TEST(TrackerTest, VisibleAndUnseenIsDroppedSoonerThanOccluded) {
  std::set<TrackState> s_free, s_occ;
  const double free_delay = deletionDelay(Visibility::kFree, &s_free);
  const double occ_delay = deletionDelay(Visibility::kOccluded, &s_occ);
  EXPECT_GE(free_delay, 0.8);
  EXPECT_LE(free_delay, 1.0);
  EXPECT_GE(occ_delay, 4.0);
  EXPECT_LE(occ_delay, 4.2);
  EXPECT_TRUE(s_occ.count(TrackState::kCoasting));
  EXPECT_TRUE(s_occ.count(TrackState::kConfirmed));
}

TEST(TrackerTest, StandingPersonIsHeldWhileTheBeamStillHitsThem) {
  TrackerOptions opt;
  FixedOracle occupied(Visibility::kOccupied);
  Tracker tr(opt, &occupied);
  // Walks in (a static blob is never confirmed), stands for 3 s, then is no
  // longer detected for 60 s.
  for (int k = 0; k < 10; ++k) tr.update(batch(k * 100 * kMs, {{2.0 + 0.1 * k, 1.0}}));
  for (int k = 10; k < 40; ++k) tr.update(batch(k * 100 * kMs, {{3.0, 1.0}}));
  for (int k = 40; k < 640; ++k) tr.update(batch(k * 100 * kMs, {}));
  ASSERT_EQ(tr.confirmedTracks().size(), 1u);
  const auto t = tr.confirmedTracks()[0];
  EXPECT_EQ(t.id, 1);
  EXPECT_TRUE(t.held);
  EXPECT_EQ(t.state, TrackState::kConfirmed);
  EXPECT_LT((t.x.head<2>() - Eigen::Vector2d(3.0, 1.0)).norm(), 0.05);
  EXPECT_LT(std::sqrt(t.P(0, 0)), 0.2);
  // A walking track that vanishes on an occupied spot is not held.
  std::set<TrackState> states;
  EXPECT_LE(deletionDelay(Visibility::kOccupied, &states, 1.2), 4.2);
}

TEST(TrackerTest, OccludedTrackResumesWithItsIdentity) {
  TrackerOptions opt;
  FixedOracle occluded(Visibility::kOccluded);
  Tracker tr(opt, &occluded);
  int k = 0;
  for (; k < 20; ++k) tr.update(batch(k * 100 * kMs, {{0.1 * k, 0.0}}));
  for (; k < 35; ++k) tr.update(batch(k * 100 * kMs, {}));  // 1.5 s behind an obstacle
  ASSERT_EQ(tr.confirmedTracks().size(), 1u);
  EXPECT_EQ(tr.confirmedTracks()[0].state, TrackState::kOccluded);
  EXPECT_TRUE(isPublished(tr.confirmedTracks()[0].state));
  tr.update(batch(k * 100 * kMs, {{0.1 * k, 0.0}}));
  ASSERT_EQ(tr.confirmedTracks().size(), 1u);
  EXPECT_EQ(tr.confirmedTracks()[0].state, TrackState::kConfirmed);
  EXPECT_EQ(tr.confirmedTracks()[0].id, 1);
}

// Unseen and hidden: published as occluded (at the prediction) for
// max_shown_occluded_s, then coasting (kept, not published) until deleted.
// Unseen in clear view: coasting, never occluded. Hidden outside the site
// (setInsideSite: behind the walls, out through a door): coasting.
TEST(TrackerTest, HiddenTrackIsOccludedForMaxShownThenCoasting) {
  auto run = [](Visibility v, bool inside, double* first_coasting_s, double* last_occluded_s) {
    TrackerOptions opt;
    FixedOracle oracle(v);
    Tracker tr(opt, &oracle);
    if (!inside) tr.setInsideSite([](const Eigen::Vector2d& p) { return p.x() < 1.5; });
    int k = 0;
    for (; k < 20; ++k) tr.update(batch(k * 100 * kMs, {{0.1 * k, 0.0}}));
    *first_coasting_s = *last_occluded_s = -1;
    for (; k < 70 && !tr.tracks().empty(); ++k) {
      tr.update(batch(k * 100 * kMs, {}));
      if (tr.tracks().empty()) break;
      const double unseen = 0.1 * (k - 19);
      const TrackView t = tr.tracks()[0];
      if (t.state == TrackState::kOccluded) {
        *last_occluded_s = unseen;
        EXPECT_GT(t.x(0), 1.9) << "the prediction walks on";
      }
      if (t.state == TrackState::kCoasting && *first_coasting_s < 0) *first_coasting_s = unseen;
    }
  };
  double coast = 0, occ = 0;
  run(Visibility::kOccluded, true, &coast, &occ);
  EXPECT_NEAR(occ, 3.0, 0.05);    // occluded from coast_after_s (0.3 s) to max_shown_occluded_s
  EXPECT_NEAR(coast, 3.1, 0.05);  // then coasting until max_unseen_occluded_s (4 s)
  run(Visibility::kFree, true, &coast, &occ);
  EXPECT_LT(occ, 0);               // in clear view and absent: never shown hidden
  EXPECT_NEAR(coast, 0.35, 0.06);  // coast_after_s
  run(Visibility::kOutOfView, true, &coast, &occ);
  EXPECT_LT(occ, 0);               // out of every field of view: not hidden
  run(Visibility::kOccluded, false, &coast, &occ);
  EXPECT_LT(occ, 0);               // hidden, but outside the site
  EXPECT_NEAR(coast, 0.35, 0.06);  // coast_after_s
}

/// Answers per sensor whatever the test set last.
class PerSensorOracle : public VisibilityOracle {
 public:
  Visibility query(int sensor, const Eigen::Vector2d&, const std::vector<Eigen::Vector2d>&, int) const override {
    return sensor >= 0 && sensor < 2 ? v[sensor] : Visibility::kUnknown;
  }
  Visibility v[2] = {Visibility::kOccluded, Visibility::kOccluded};
};

// Each scan re-judges its own sensor's verdict (issue 13: a track stayed
// occluded while its only sensor no longer had anything in front of it).
// One sensor: hidden, then out of its view -> no longer shown hidden. Two
// sensors: one hides it and the other loses it from view -> still hidden;
// the first no longer hides it either -> not hidden.
TEST(TrackerTest, EachScanRejudgesItsSensorsOcclusionVerdict) {
  auto walk = [](Tracker& tr, int sensors) {
    int k = 0;
    for (; k < 20; ++k)
      for (int s = 0; s < sensors; ++s) tr.update(batch((k * 100 + s) * kMs, {{0.1 * k, 0.0}}, s));
    return k;
  };
  {
    PerSensorOracle oracle;
    Tracker tr(TrackerOptions{}, &oracle);
    int k = walk(tr, 1);
    for (int n = 0; n < 5; ++n, ++k) tr.update(batch(k * 100 * kMs, {}, 0));
    ASSERT_EQ(tr.confirmedTracks().size(), 1u);
    EXPECT_EQ(tr.confirmedTracks()[0].state, TrackState::kOccluded);
    oracle.v[0] = Visibility::kOutOfView;  // walked out of the field of view
    tr.update(batch(k * 100 * kMs, {}, 0));
    ASSERT_EQ(tr.tracks().size(), 1u);
    EXPECT_EQ(tr.tracks()[0].state, TrackState::kCoasting) << "out of view is not hidden";  // kept, not shown
  }
  {
    PerSensorOracle oracle;
    Tracker tr(TrackerOptions{}, &oracle);
    int k = walk(tr, 2);
    for (int n = 0; n < 5; ++n, ++k)
      for (int s = 0; s < 2; ++s) tr.update(batch((k * 100 + s) * kMs, {}, s));
    ASSERT_EQ(tr.confirmedTracks().size(), 1u);
    EXPECT_EQ(tr.confirmedTracks()[0].state, TrackState::kOccluded);
    oracle.v[1] = Visibility::kOutOfView;
    for (int n = 0; n < 3; ++n, ++k)
      for (int s = 0; s < 2; ++s) tr.update(batch((k * 100 + s) * kMs, {}, s));
    ASSERT_EQ(tr.confirmedTracks().size(), 1u);
    EXPECT_EQ(tr.confirmedTracks()[0].state, TrackState::kOccluded) << "sensor 0 still hides it";
    oracle.v[0] = Visibility::kOutOfView;
    tr.update(batch(k * 100 * kMs, {}, 0));
    ASSERT_EQ(tr.tracks().size(), 1u);
    EXPECT_EQ(tr.tracks()[0].state, TrackState::kCoasting) << "no sensor hides it any more";
  }
}

// Two people pass through each other's outline at 90 degrees: while the
// detector sees one merged blob between them, neither track fuses it (both
// keep their own velocity) and each leaves the pass on its own course.
TEST(TrackerTest, MergedBlobInACloseDiagonalPassUpdatesNeitherTrack) {
  auto run = [](double pass_distance_m, int64_t* pass_holds) {
    TrackerOptions opt;
    opt.association.pass_distance_m = pass_distance_m;
    FixedOracle occluded(Visibility::kOccluded);  // the one not detected is behind the other
    Tracker tr(opt, &occluded);
    std::map<int64_t, Eigen::Vector2d> start;
    for (int k = 0; k <= 50; ++k) {
      const double t = 0.1 * k;
      const Eigen::Vector2d a(t, 2.5), b(2.5, t);  // cross at (2.5, 2.5) at t = 2.5 s
      if ((a - b).norm() < 0.5) tr.update(batch(k * 100 * kMs, {0.5 * (a + b)}));
      else tr.update(batch(k * 100 * kMs, {a, b}));
      if (k == 10)
        for (const auto& v : tr.confirmedTracks()) start[v.id] = v.x.head<2>();
    }
    *pass_holds = tr.stats().pass_holds;
    int kept = 0;
    for (const auto& v : tr.confirmedTracks()) {
      if (!start.count(v.id)) continue;
      const bool was_a = std::abs(start[v.id].y() - 2.5) < 0.1;
      const Eigen::Vector2d expect = was_a ? Eigen::Vector2d(5.0, 2.5) : Eigen::Vector2d(2.5, 5.0);
      kept += (v.x.head<2>() - expect).norm() < 0.3;
    }
    return kept;
  };
  int64_t holds = 0;
  EXPECT_EQ(run(0.6, &holds), 2);
  EXPECT_GT(holds, 0);
  run(0.0, &holds);
  EXPECT_EQ(holds, 0);  // off: the merged blob is fused as before
}

TEST(TrackerTest, CrossingWalkersKeepTheirIdentities) {
  TrackerOptions opt;
  Tracker tr(opt);
  // A walks +x, B walks +y; they cross at (2, 2) at t = 2 s.
  std::map<int64_t, Eigen::Vector2d> start;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    tr.update(batch(k * 100 * kMs, {{t, 2.0}, {2.0, t}}));
    if (k == 10)
      for (const auto& v : tr.confirmedTracks()) start[v.id] = v.x.head<2>();
  }
  ASSERT_EQ(start.size(), 2u);
  const auto end = tr.confirmedTracks();
  ASSERT_EQ(end.size(), 2u);
  for (const auto& v : end) {
    ASSERT_TRUE(start.count(v.id));
    const bool was_a = std::abs(start[v.id].y() - 2.0) < 0.1;
    const Eigen::Vector2d expect = was_a ? Eigen::Vector2d(4.0, 2.0) : Eigen::Vector2d(2.0, 4.0);
    EXPECT_LT((v.x.head<2>() - expect).norm(), 0.1) << "id " << v.id;
  }
  EXPECT_EQ(tr.stats().confirmed_ever, 2);
}

TEST(TrackerTest, TwoSensorsSeeingOnePersonMakeOneTrack) {
  TrackerOptions opt;
  FixedOracle occluded(Visibility::kOccluded);
  Tracker tr(opt, &occluded);
  // Sensor 0 sees the walker 5 cm to the left, sensor 1 5 cm to the right
  // (a calibration residual), 10 Hz each, phases 50 ms apart; then for a
  // second both scans come in one batch.
  size_t max_confirmed = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.05 * k;
    const Eigen::Vector2d p(1.0 * t, 0.0);
    if (k < 40) {
      const int s = k % 2;
      tr.update(batch(k * 50 * kMs, {p + Eigen::Vector2d(0, s == 0 ? 0.05 : -0.05)}, s));
    } else {
      MeasurementBatch b = batch(k * 50 * kMs, {p + Eigen::Vector2d(0, 0.05)}, 0);
      MeasurementBatch b1 = batch(k * 50 * kMs, {p + Eigen::Vector2d(0, -0.05)}, 1);
      b.sensors.push_back(1);
      b.measurements.push_back(b1.measurements[0]);
      tr.update(b);
    }
    max_confirmed = std::max(max_confirmed, tr.confirmedTracks().size());
    EXPECT_LE(tr.tracks().size(), 1u) << "at step " << k;
  }
  EXPECT_EQ(max_confirmed, 1u);
  EXPECT_EQ(tr.stats().confirmed_ever, 1);
  ASSERT_EQ(tr.confirmedTracks().size(), 1u);
  EXPECT_TRUE(tr.confirmedTracks()[0].sensors_recent & 1u);
  EXPECT_TRUE(tr.confirmedTracks()[0].sensors_recent & 2u);
}

TEST(TrackerTest, DuplicateTracksOnOnePersonAreMerged) {
  TrackerOptions opt;
  opt.lifecycle.birth_exclusion_m = 0.0;  // let a duplicate be born
  opt.association.gate_chi2 = 2.0;        // and survive association for a while
  FixedOracle occluded(Visibility::kOccluded);
  Tracker tr(opt, &occluded);
  for (int k = 0; k < 30; ++k) tr.update(batch(k * 100 * kMs, {{0.1 * k, 0.0}, {0.1 * k, 0.2}}));
  EXPECT_EQ(tr.confirmedTracks().size(), 1u);
  EXPECT_GE(tr.stats().duplicates_removed, 1);
}

/// A person walking along x at 1 m/s with a full (two-leg) detection, and a
/// second detection `beside_m` to their side with likelihood `beside_lik`,
/// both from the start (after `start_k` scans). Returns ids ever confirmed.
int64_t confirmedBeside(const TrackerOptions& opt, double beside_m, double beside_lik, int start_k = 5) {
  Tracker tr(opt);
  for (int k = 0; k < 40; ++k) {
    MeasurementBatch b = batch(k * 100 * kMs, {{0.1 * k, 0.0}});
    if (k >= start_k) {
      MeasurementBatch side = batch(k * 100 * kMs, {{0.1 * k, beside_m}});
      side.measurements[0].likelihood = beside_lik;
      b.measurements.push_back(side.measurements[0]);
    }
    tr.update(b);
  }
  return tr.stats().confirmed_ever;
}

TEST(TrackerTest, LoneLegBesideATrackedPersonIsTheirs) {
  TrackerOptions opt;
  // A lone-leg-strength blob 0.42 m beside a tracked person for 3.5 s (a
  // trolley, a bag, a fragment of their outline): one person.
  EXPECT_EQ(confirmedBeside(opt, 0.42, 0.6), 1);
  // The same blob seen whole (two legs, a body-wide cluster): a second person.
  EXPECT_EQ(confirmedBeside(opt, 0.42, 1.0), 2);
  // A lone leg farther than beside_distance_m is someone else.
  EXPECT_EQ(confirmedBeside(opt, 0.7, 0.6), 2);
  // Off: the lone leg becomes a second track, as it did before the option.
  opt.lifecycle.beside_distance_m = 0.0;
  EXPECT_EQ(confirmedBeside(opt, 0.42, 0.6), 2);
}

/// As confirmedBeside, but the second detection is attached in its scan to
/// a nearer cluster (Measurement::attached) at `host_m` to the person's side.
int64_t confirmedAttached(const TrackerOptions& opt, double beside_m, double host_m, double lik, bool attached) {
  Tracker tr(opt);
  for (int k = 0; k < 40; ++k) {
    MeasurementBatch b = batch(k * 100 * kMs, {{0.1 * k, 0.0}});
    if (k >= 5) {
      MeasurementBatch side = batch(k * 100 * kMs, {{0.1 * k, beside_m}});
      Measurement m = side.measurements[0];
      m.likelihood = lik;
      m.attached = attached;
      m.attached_to_m = Eigen::Vector2d(0.1 * k, host_m);
      b.measurements.push_back(m);
    }
    tr.update(b);
  }
  return tr.stats().confirmed_ever;
}

TEST(TrackerTest, DetectionCutByATrackedPersonsOutlineIsTheirs) {
  TrackerOptions opt;
  // counting_example8: a flat segment 0.53 m beyond a walker's track, cut
  // by the walker's own cluster (no free space between): one person,
  // whether the segment scores as a lone leg or is paired into two legs.
  EXPECT_EQ(confirmedAttached(opt, 0.75, 0.2, 0.6, true), 1);
  EXPECT_EQ(confirmedAttached(opt, 0.75, 0.2, 1.0, true), 1);
  // Not attached, or attached to a cluster nobody tracks: someone else.
  EXPECT_EQ(confirmedAttached(opt, 0.75, 0.2, 0.6, false), 2);
  EXPECT_EQ(confirmedAttached(opt, 0.75, 0.65, 0.6, true), 2);
  // Off: as before the option.
  opt.lifecycle.beside_attached = false;
  EXPECT_EQ(confirmedAttached(opt, 0.75, 0.2, 0.6, true), 2);
}

TEST(TrackerTest, FarDetectionOutsideTheGateStartsANewTrack) {
  TrackerOptions opt;
  Tracker tr(opt);
  for (int k = 0; k < 10; ++k) tr.update(batch(k * 100 * kMs, {{0.1 * k, 0.0}}));
  tr.update(batch(1000 * kMs, {{1.0, 0.0}, {1.0, 1.5}}));
  EXPECT_EQ(tr.tracks().size(), 2u);
  EXPECT_EQ(ids(tr.confirmedTracks()), std::set<int64_t>{1});
}

TEST(TrackerTest, StaleBatchIsAppliedWithoutPredictingBackwards) {
  TrackerOptions opt;
  Tracker tr(opt);
  for (int k = 0; k < 10; ++k) tr.update(batch(k * 100 * kMs, {{0.1 * k, 0.0}}));
  tr.update(batch(500 * kMs, {{0.9, 0.0}}));
  EXPECT_EQ(tr.stats().stale_batches, 1);
  EXPECT_EQ(tr.nowNs(), 900 * kMs);
  EXPECT_EQ(tr.confirmedTracks().size(), 1u);
}

TEST(TrackerTest, ParticleFilterTracksLikeTheKalmanFilter) {
  TrackerOptions opt;
  opt.motion.model = MotionModel::kParticle;
  Tracker tr(opt);
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    tr.update(batch(k * 100 * kMs, {{t, 2.0}, {2.0, t}}));
  }
  EXPECT_EQ(tr.stats().confirmed_ever, 2);
  ASSERT_EQ(tr.confirmedTracks().size(), 2u);
}

/// Static structure: x >= 5 (a wall); seen free: y < 3.
class HalfPlaneEvidence : public StaticEvidence {
 public:
  bool isStatic(const Eigen::Vector2d& p) const override { return p.x() >= 5.0; }
  bool seenFree(const Eigen::Vector2d& p) const override { return p.y() < 3.0; }
};

TEST(TrackerTest, DetectionsOnStaticStructureNeverConfirmATrack) {
  TrackerOptions opt;
  HalfPlaneEvidence ev;
  Tracker tr(opt);
  tr.setStaticEvidence(&ev);
  for (int k = 0; k < 50; ++k) tr.update(batch(k * 100 * kMs, {{5.5, 0.0}}));
  EXPECT_EQ(tr.stats().confirmed_ever, 0);
  // Without the evidence the same detections give a confirmed track.
  Tracker plain(opt);
  for (int k = 0; k < 50; ++k) plain.update(batch(k * 100 * kMs, {{5.5, 0.0}}));
  EXPECT_EQ(plain.stats().confirmed_ever, 1);
}

TEST(TrackerTest, AConfirmedTrackThatKeepsLandingOnStaticStructureLosesItsSupport) {
  TrackerOptions opt;
  HalfPlaneEvidence ev;
  Tracker tr(opt);
  tr.setStaticEvidence(&ev);
  // Walks at 0.5 m/s from x = 3 onto the "wall" (x >= 5 from k = 40) and stays there.
  int last_confirmed = -1;
  for (int k = 0; k < 80; ++k) {
    const double x = std::min(3.0 + 0.05 * k, 5.3);
    tr.update(batch(k * 100 * kMs, {{x, 0.0}}));
    if (!tr.confirmedTracks().empty()) last_confirmed = k;
  }
  EXPECT_EQ(tr.stats().confirmed_ever, 1);
  EXPECT_EQ(tr.stats().static_support_lost, 1);
  // x >= 5 from k = 40: the 6th hit in a row on structure is k = 45.
  EXPECT_EQ(last_confirmed, 44);
}

TEST(TrackerTest, ABirthInSpaceNeverSeenFreeNeedsMotionToBeConfirmed) {
  TrackerOptions opt;
  HalfPlaneEvidence ev;
  Tracker still(opt);
  still.setStaticEvidence(&ev);
  for (int k = 0; k < 50; ++k) still.update(batch(k * 100 * kMs, {{1.0, 4.0}}));
  EXPECT_EQ(still.stats().confirmed_ever, 0) << "standing where space was never seen free, no motion";
  Tracker moving(opt);
  moving.setStaticEvidence(&ev);
  int confirmed_at = -1;
  for (int k = 0; k < 50 && confirmed_at < 0; ++k) {
    moving.update(batch(k * 100 * kMs, {{1.0 + 0.1 * k, 4.0}}));
    if (!moving.confirmedTracks().empty()) confirmed_at = k;
  }
  EXPECT_EQ(confirmed_at, 4) << "its estimate moved 0.3 m by its 5th hit";
  opt.lifecycle.unseen_free_needs_motion = false;
  Tracker off(opt);
  off.setStaticEvidence(&ev);
  for (int k = 0; k < 50; ++k) off.update(batch(k * 100 * kMs, {{1.0, 4.0}}));
  EXPECT_EQ(off.stats().confirmed_ever, 1);
}

}  // namespace
}  // namespace laflector::tracking

namespace laflector::tracking {
namespace {

TEST(TrackerTest, PlatformMotionUncertaintyWidensThePrediction) {
  // Two trackers fed the same person 2 m ahead of a platform at the origin;
  // in one, the platform's motion since the last scan is unsure by 0.1 m
  // and 3 deg (a pose from the motion prior alone): the prediction gets
  // J C J' on top, J = [I, perp(p - platform)].
  TrackerOptions opt;
  Tracker still(opt), moving(opt);
  for (int k = 0; k < 10; ++k) {
    still.update(batch(k * 100 * kMs, {{2.0, 0.0}}));
    moving.update(batch(k * 100 * kMs, {{2.0, 0.0}}));
  }
  MeasurementBatch a = batch(1000 * kMs, {}), b = batch(1000 * kMs, {});
  const double yaw_sigma = 3.0 * 3.14159265358979 / 180.0;
  b.platform_motion_cov = Eigen::Vector3d(0.01, 0.01, yaw_sigma * yaw_sigma).asDiagonal();
  b.platform_xy = Eigen::Vector2d(0.0, 0.0);
  still.update(a);
  moving.update(b);
  ASSERT_EQ(still.tracks().size(), 1u);
  ASSERT_EQ(moving.tracks().size(), 1u);
  const Matrix4d d = moving.tracks()[0].P - still.tracks()[0].P;
  EXPECT_NEAR(d(0, 0), 0.01, 1e-6);                                      // along: translation only
  EXPECT_NEAR(d(1, 1), 0.01 + 2.0 * 2.0 * yaw_sigma * yaw_sigma, 1e-6);  // across: + the turn at 2 m
  EXPECT_NEAR(d(0, 1), 0.0, 1e-9);
  EXPECT_NEAR(d(2, 2), 0.0, 1e-9);  // the velocity is the person's own
  // A zero covariance (a still frame) changes nothing.
  Tracker again(opt);
  for (int k = 0; k < 10; ++k) again.update(batch(k * 100 * kMs, {{2.0, 0.0}}));
  again.update(batch(1000 * kMs, {}));
  EXPECT_EQ(again.tracks()[0].P, still.tracks()[0].P);
}

/// A person walking along x at 0.5 m/s, seen in clear view (kFree when
/// missed), undetected from 3.0 s to `gap_end_s`; the ids of the confirmed
/// tracks on them over the run, and a stranger confirmed at `stranger` (if
/// given) during the gap.
std::vector<int64_t> idsAcrossAMiss(double recall_window_s, double gap_end_s, const Eigen::Vector2d* stranger = nullptr,
                                    TrackerStats* stats = nullptr) {
  TrackerOptions opt;
  opt.lifecycle.recall_window_s = recall_window_s;
  FixedOracle free(Visibility::kFree);
  Tracker tr(opt, &free);
  std::vector<int64_t> out;
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k;
    std::vector<Eigen::Vector2d> zs;
    if (t < 3.0 || t >= gap_end_s) zs.push_back({0.5 * t, 1.0});
    if (stranger && t >= 3.5 && t < 4.5) zs.push_back(*stranger);
    tr.update(batch(static_cast<int64_t>(k) * 100 * kMs, zs));
    for (const auto& v : tr.confirmedTracks())
      if (std::abs(v.x(1) - 1.0) < 0.3 && std::abs(v.x(0) - 0.5 * t) < 0.5 &&
          (out.empty() || out.back() != v.id))
        out.push_back(v.id);
  }
  if (stats) *stats = tr.stats();
  return out;
}

TEST(TrackerTest, APersonMissedInClearViewTakesTheirIdentityBackWithinTheRecallWindow) {
  // Missed for 1.5 s: deleted after 0.8 s in clear view; re-found inside the
  // gate of the lost track's carried-on prediction, the new track takes the
  // identity back (recall_window_s 4 s, as on a moving platform).
  TrackerStats st;
  EXPECT_EQ(idsAcrossAMiss(4.0, 4.5, nullptr, &st), std::vector<int64_t>({1}));
  EXPECT_EQ(st.recalled, 1);
  EXPECT_EQ(st.confirmed_ever, 1);
  // Off (0, and -1: a static site's default): a new identity.
  EXPECT_EQ(idsAcrossAMiss(0.0, 4.5), std::vector<int64_t>({1, 2}));
  EXPECT_EQ(idsAcrossAMiss(-1.0, 4.5), std::vector<int64_t>({1, 2}));
  // Found again after the window (last seen at 2.9 s, found at 7.0 s): a new identity.
  EXPECT_EQ(idsAcrossAMiss(4.0, 7.0).size(), 2u);
}

TEST(TrackerTest, AStrangerOutsideTheLostTracksGateDoesNotTakeItsIdentity) {
  // Someone confirmed 3 m to the side during the gap is not the lost person;
  // the person, found again where their track predicted them, is.
  const Eigen::Vector2d stranger(1.5, 4.0);
  TrackerStats st;
  EXPECT_EQ(idsAcrossAMiss(4.0, 4.8, &stranger, &st), std::vector<int64_t>({1}));
  EXPECT_EQ(st.recalled, 1);
  EXPECT_EQ(st.confirmed_ever, 2);  // the person and the stranger
}

}  // namespace
}  // namespace laflector::tracking
