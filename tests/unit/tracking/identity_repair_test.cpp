#include "tracking/identity_repair.h"

#include <cmath>

#include "tracking/fixed_lag_smoother.h"

#include <gtest/gtest.h>

namespace laflector::tracking {
namespace {

constexpr int64_t kMs = 1000000;

TrackView at(int64_t id, double x, double y, double vx, double vy) {
  TrackView v;
  v.id = id;
  v.state = TrackState::kConfirmed;
  v.x << x, y, vx, vy;
  v.P = Matrix4d::Identity() * 1e-6;  // the smoother keeps such states as they are
  return v;
}

/// Two people at 1 m/s on parallel lines `gap_m` apart, meeting head-on at
/// t = 3 s (A eastwards, B westwards), seen at 20 Hz for 8 s. The tracker's
/// track 1 is on A and track 2 on B until `swap_at_s`, then on the other one.
std::vector<std::vector<TrackView>> headOn(double gap_m, double swap_at_s) {
  std::vector<std::vector<TrackView>> frames;
  for (int k = 0; k <= 160; ++k) {
    const double t = 0.05 * k;
    const TrackView a = at(1, -3.0 + t, 0.0, 1.0, 0.0), b = at(2, 3.0 - t, gap_m, -1.0, 0.0);
    const bool swapped = t >= swap_at_s;
    TrackView on_a = a, on_b = b;
    on_a.id = swapped ? 2 : 1;
    on_b.id = swapped ? 1 : 2;
    frames.push_back({on_a, on_b});
  }
  return frames;
}

/// Output id per person (A: y == 0) at every released frame.
std::vector<std::pair<int64_t, int64_t>> run(const std::vector<std::vector<TrackView>>& frames,
                                             const SmoothingOptions& so) {
  std::vector<std::pair<int64_t, int64_t>> ids;
  IdentityRepair r(so, [&](int64_t, int64_t, const std::vector<TrackView>& v) {
    int64_t a = -1, b = -1;
    for (const TrackView& t : v) (t.x(1) == 0.0 ? a : b) = t.id;
    ids.emplace_back(a, b);
  });
  for (std::size_t k = 0; k < frames.size(); ++k)
    r.push(static_cast<int64_t>(k) * 50 * kMs, static_cast<int64_t>(k), frames[k]);
  r.flush();
  EXPECT_EQ(ids.size(), frames.size());
  return ids;
}

TEST(IdentityRepairTest, TwoTracksThatExchangedPeopleInAPassGetThemBack) {
  SmoothingOptions so;
  std::vector<std::pair<int64_t, int64_t>> ids;
  int64_t swaps = 0, judged = 0;
  {
    IdentityRepair r(so, [&](int64_t, int64_t, const std::vector<TrackView>& v) {
      int64_t a = -1, b = -1;
      for (const TrackView& t : v) (t.x(1) == 0.0 ? a : b) = t.id;
      ids.emplace_back(a, b);
    });
    const auto frames = headOn(0.2, 3.0);
    for (std::size_t k = 0; k < frames.size(); ++k)
      r.push(static_cast<int64_t>(k) * 50 * kMs, static_cast<int64_t>(k), frames[k]);
    r.flush();
    swaps = r.swapsRepaired();
    judged = r.encountersJudged();
    // Bounded: at most the hold window (4 + 2 x 1 + 0.5 s at 20 Hz) plus one.
    EXPECT_LE(r.maxHeld(), 6.5 * 20 + 2);
  }
  EXPECT_EQ(judged, 1);
  EXPECT_EQ(swaps, 1);
  ASSERT_EQ(ids.size(), 161u);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    EXPECT_EQ(ids[k].first, 1) << "frame " << k;   // A keeps the identity it started with
    EXPECT_EQ(ids[k].second, 2) << "frame " << k;  // and B its own
  }
}

TEST(IdentityRepairTest, APassWithoutExchangeIsLeftAlone) {
  const auto ids = run(headOn(0.2, 100.0), SmoothingOptions{});
  for (const auto& [a, b] : ids) {
    EXPECT_EQ(a, 1);
    EXPECT_EQ(b, 2);
  }
}

TEST(IdentityRepairTest, WalkingTogetherIsNotJudged) {
  SmoothingOptions short_encounters;
  short_encounters.swap_max_encounter_s = 0.3;  // the head-on encounter (~0.8 s) counts as walking together
  const auto ids = run(headOn(0.2, 3.0), short_encounters);
  // The tracker's exchange stays: after 3 s person A is on track 2.
  EXPECT_EQ(ids.front().first, 1);
  EXPECT_EQ(ids.back().first, 2);
}

/// The pass of headOn() where the tracker's track 2 (on B) ends at the
/// pass, track 1 goes on with B, and A gets a new track 3 from `born_s` on.
std::vector<std::vector<TrackView>> headOnWithBirth(double gap_m, double born_s) {
  std::vector<std::vector<TrackView>> frames;
  for (int k = 0; k <= 160; ++k) {
    const double t = 0.05 * k;
    TrackView a = at(1, -3.0 + t, 0.0, 1.0, 0.0), b = at(2, 3.0 - t, gap_m, -1.0, 0.0);
    std::vector<TrackView> f;
    if (t < 3.0) {
      f = {a, b};
    } else {
      b.id = 1;
      f = {b};
      if (t >= born_s) {
        a.id = 3;
        f.push_back(a);
      }
    }
    frames.push_back(f);
  }
  return frames;
}

TEST(IdentityRepairTest, ATrackBornAfterAPassInWhichOneEndedIsJudgedAsItsAfterPiece) {
  for (double window : {0.0, 1.5}) {
    SmoothingOptions so;
    so.swap_birth_window_s = window;
    std::vector<std::pair<int64_t, int64_t>> ids;
    IdentityRepair r(so, [&](int64_t, int64_t, const std::vector<TrackView>& v) {
      int64_t a = -1, b = -1;
      for (const TrackView& t : v) (t.x(1) == 0.0 ? a : b) = t.id;
      ids.emplace_back(a, b);
    });
    const auto frames = headOnWithBirth(0.2, 3.4);
    for (std::size_t k = 0; k < frames.size(); ++k)
      r.push(static_cast<int64_t>(k) * 50 * kMs, static_cast<int64_t>(k), frames[k]);
    r.flush();
    // Bounded: the hold window grows by the birth window.
    EXPECT_LE(r.maxHeld(), (6.5 + window) * 20 + 2);
    ASSERT_EQ(ids.size(), 161u);
    SCOPED_TRACE(window);
    if (window == 0.0) {
      EXPECT_EQ(r.swapsRepaired(), 0);
      EXPECT_EQ(ids.back().first, 3);   // A: the newborn track
      EXPECT_EQ(ids.back().second, 1);  // B: A's old track
      continue;
    }
    EXPECT_EQ(r.swapsRepaired(), 1);
    EXPECT_EQ(r.birthSwapsRepaired(), 1);
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (ids[k].first >= 0) {
        EXPECT_EQ(ids[k].first, 1) << "frame " << k;  // A: its own identity (unseen 3.0-3.4 s)
      }
      EXPECT_EQ(ids[k].second, 2) << "frame " << k;                       // B: its own
    }
  }
}

TEST(IdentityRepairTest, ANewPersonAfterAPassIsNotLinked) {
  // Track 2 (B) ends at the pass and track 1 goes on with A as it should;
  // someone new appears 1 s later 2 m away walking north: nothing to exchange.
  SmoothingOptions so;
  so.swap_birth_window_s = 1.5;
  IdentityRepair r(so, [](int64_t, int64_t, const std::vector<TrackView>&) {});
  for (int k = 0; k <= 160; ++k) {
    const double t = 0.05 * k;
    std::vector<TrackView> f = {at(1, -3.0 + t, 0.0, 1.0, 0.0)};
    if (t < 3.0) f.push_back(at(2, 3.0 - t, 0.2, -1.0, 0.0));
    if (t >= 4.0) f.push_back(at(3, 0.0, -2.0 + (t - 4.0), 0.0, 1.0));
    r.push(static_cast<int64_t>(k) * 50 * kMs, k, f);
  }
  r.flush();
  EXPECT_EQ(r.swapsRepaired(), 0);
}

TEST(IdentityRepairTest, TheSmootherRunsItByDefaultAndNotWhenOff) {
  const auto frames = headOn(0.2, 3.0);
  for (bool on : {true, false}) {
    SmoothingOptions so;
    so.swap_repair = on;
    std::vector<int64_t> a_ids;
    FixedLagSmoother sm(so, MotionOptions{}, [&](int64_t, int64_t, const std::vector<TrackView>& v) {
      for (const TrackView& t : v)
        if (std::abs(t.x(1)) < 0.1) a_ids.push_back(t.id);
    });
    for (std::size_t k = 0; k < frames.size(); ++k)
      sm.push(static_cast<int64_t>(k) * 50 * kMs, static_cast<int64_t>(k), frames[k]);
    sm.flush();
    ASSERT_EQ(a_ids.size(), frames.size());
    EXPECT_EQ(a_ids.back(), on ? 1 : 2);
    EXPECT_EQ(sm.repair() != nullptr, on);
  }
}

}  // namespace
}  // namespace laflector::tracking
