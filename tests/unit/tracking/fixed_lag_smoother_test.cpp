#include "tracking/fixed_lag_smoother.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace laflector::tracking {
namespace {

constexpr int64_t kMs = 1000000;

/// One person walking along x at 1 m/s, seen at 10 Hz except while hidden
/// between 2 s and 3.5 s, where the tracker coasts (occluded) on a velocity
/// that is 30 % low (it entered the hiding place slowing down in its view).
struct Walk {
  std::vector<std::vector<TrackView>> frames;
  std::vector<double> truth_x;
};

Walk walk() {
  Walk w;
  MotionOptions motion;
  CvKalman kf(motion, Eigen::Vector2d(0, 0), Eigen::Matrix2d::Identity() * 1e-4);
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.1 * k;
    if (k > 0) kf.predict(0.1);
    const bool hidden = t > 2.0 && t < 3.5;
    if (k == 21) kf.scaleVelocity(0.7);
    if (!hidden) kf.update(Eigen::Vector2d(t, 0.0), Eigen::Matrix2d::Identity() * 0.03 * 0.03);
    TrackView v;
    v.id = 7;
    v.state = hidden ? TrackState::kOccluded : TrackState::kConfirmed;
    v.x = kf.mean();
    v.P = kf.covariance();
    w.frames.push_back({v});
    w.truth_x.push_back(t);
  }
  return w;
}

TEST(FixedLagSmootherTest, FillsTheHiddenStretchOnThePathAndKeepsEveryRow) {
  const Walk w = walk();
  SmoothingOptions so;
  so.lag_s = 1.0;
  std::vector<std::pair<int64_t, std::vector<TrackView>>> out;
  FixedLagSmoother sm(so, MotionOptions{}, [&](int64_t t, int64_t, const std::vector<TrackView>& v) { out.push_back({t, v}); });
  double worst_filtered = 0, worst_smoothed = 0;
  for (std::size_t k = 0; k < w.frames.size(); ++k) {
    sm.push(static_cast<int64_t>(k) * 100 * kMs, static_cast<int64_t>(k), w.frames[k]);
    EXPECT_LE(sm.held(), 21u) << "at most 2 * lag of updates held";
  }
  sm.flush();
  ASSERT_EQ(out.size(), w.frames.size());  // every update released once, in order
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].first, static_cast<int64_t>(k) * 100 * kMs);
    ASSERT_EQ(out[k].second.size(), 1u);
    EXPECT_EQ(out[k].second[0].state, w.frames[k][0].state);  // states as tracked
    if (w.frames[k][0].state == TrackState::kOccluded) {
      worst_filtered = std::max(worst_filtered, std::abs(w.frames[k][0].x(0) - w.truth_x[k]));
      worst_smoothed = std::max(worst_smoothed, std::abs(out[k].second[0].x(0) - w.truth_x[k]));
    }
  }
  EXPECT_GT(worst_filtered, 0.35);  // the online prediction lags behind the person
  EXPECT_LT(worst_smoothed, 0.12);  // the smoothed one walks with them
}

// A person hidden at the end of their track who is never seen again (they
// left, or were lost, while hidden): offline, their occluded rows are left
// out; the hidden stretch of one who comes back is kept (the first test).
TEST(FixedLagSmootherTest, HiddenRowsOfATrackThatEndsUnseenAreLeftOut) {
  auto run = [](bool drop) {
    SmoothingOptions so;
    so.lag_s = 1.0;
    so.drop_unresolved_hidden = drop;
    so.drop_unseen_tail = false;  // its rows 20-22 (confirmed, unseen): the next test
    int64_t occluded_out = 0, rows = 0;
    FixedLagSmoother sm(so, MotionOptions{}, [&](int64_t, int64_t, const std::vector<TrackView>& v) {
      for (const auto& t : v) {
        ++rows;
        occluded_out += t.state == TrackState::kOccluded;
      }
    });
    for (int k = 0; k < 60; ++k) {
      std::vector<TrackView> tracks;
      if (k < 40) {  // seen until k = 19, then hidden until deleted at k = 40
        TrackView v;
        v.id = 3;
        v.x(0) = 0.1 * std::min(k, 19);
        v.last_seen_ns = std::min(k, 19) * 100 * kMs;
        v.state = k <= 22 ? TrackState::kConfirmed : TrackState::kOccluded;
        tracks.push_back(v);
      }
      sm.push(k * 100 * kMs, k, tracks);
    }
    sm.flush();
    EXPECT_EQ(sm.droppedHidden(), drop ? 17 : 0);
    return std::make_pair(rows, occluded_out);
  };
  EXPECT_EQ(run(true), std::make_pair(int64_t{23}, int64_t{0}));
  EXPECT_EQ(run(false), std::make_pair(int64_t{40}, int64_t{17}));
}

// A smoothed hidden row whose place the scans of its time saw through (the
// check says so) keeps the online estimate; the others are smoothed. Here
// the check sees through everything with x < 2.6 m: the smoothed rows that
// walk there go back to the (lagging) prediction, judged hidden online.
TEST(FixedLagSmootherTest, HiddenRowsInAPlaceSeenThroughKeepTheOnlineEstimate) {
  const Walk w = walk();
  SmoothingOptions so;
  so.lag_s = 1.0;
  std::vector<std::vector<TrackView>> out;
  FixedLagSmoother sm(so, MotionOptions{}, [&](int64_t, int64_t, const std::vector<TrackView>& v) { out.push_back(v); });
  std::vector<int64_t> asked;
  sm.setHiddenCheck([&](int64_t t, const Eigen::Vector2d& p) {
    asked.push_back(t);
    return p.x() < 2.6;
  });
  for (std::size_t k = 0; k < w.frames.size(); ++k)
    sm.push(static_cast<int64_t>(k) * 100 * kMs, static_cast<int64_t>(k), w.frames[k]);
  sm.flush();
  ASSERT_EQ(out.size(), w.frames.size());
  int online = 0, smoothed = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (w.frames[k][0].state != TrackState::kOccluded) continue;
    const double x = out[k][0].x(0);
    if (x == w.frames[k][0].x(0)) {
      ++online;
    } else {
      ++smoothed;
      EXPECT_GE(x, 2.6) << "a smoothed hidden row where the sensors saw through, at " << k;
    }
  }
  EXPECT_EQ(asked.size(), 14u);  // every hidden row (2.1 .. 3.4 s), once, in time order
  EXPECT_TRUE(std::is_sorted(asked.begin(), asked.end()));
  EXPECT_EQ(online, sm.hiddenKeptOnline());
  EXPECT_GT(online, 0);
  EXPECT_GT(smoothed, 0);
}

// A person who walked out: the track is published for coast_after_s past
// its last detection, then coasts unpublished until deleted. Offline, the
// rows after the last detection of a track that ended unseen are left out,
// unless the track was held there as a standing person (a beam ended on it).
TEST(FixedLagSmootherTest, RowsAfterTheLastDetectionOfATrackThatEndedAreLeftOut) {
  auto run = [](bool drop, bool held) {
    SmoothingOptions so;
    so.lag_s = 1.0;
    so.drop_unseen_tail = drop;
    std::vector<int> confirmed_ks;
    FixedLagSmoother sm(so, MotionOptions{}, [&](int64_t t, int64_t, const std::vector<TrackView>& v) {
      for (const auto& u : v)
        if (u.state == TrackState::kConfirmed) confirmed_ks.push_back(static_cast<int>(t / (100 * kMs)));
    });
    for (int k = 0; k < 60; ++k) {
      std::vector<TrackView> tracks;
      if (k < 30) {  // seen until k = 19, published until 22, coasting until deleted at k = 30
        TrackView v;
        v.id = 3;
        v.x(0) = 0.1 * std::min(k, 19);
        v.last_seen_ns = std::min(k, 19) * 100 * kMs;
        v.state = k <= 22 ? TrackState::kConfirmed : TrackState::kCoasting;
        v.held = held && k > 19;
        tracks.push_back(v);
      }
      sm.push(k * 100 * kMs, k, tracks);
    }
    sm.flush();
    EXPECT_EQ(sm.droppedTail(), drop && !held ? 3 : 0);
    EXPECT_EQ(sm.droppedHidden(), 0);
    return confirmed_ks;
  };
  std::vector<int> seen(20), published(23);
  for (int k = 0; k < 23; ++k) (k < 20 ? seen[k] : published[k]) = k;
  for (int k = 0; k < 20; ++k) published[k] = k;
  EXPECT_EQ(run(true, false), seen);
  EXPECT_EQ(run(false, false), published);
  EXPECT_EQ(run(true, true), published);  // held: a standing person the detector lost
}

// A track is confirmed a few updates after its first detection (live must
// wait for the hits); offline, its rows start at the first detection, on its
// first published state propagated back under constant velocity.
TEST(FixedLagSmootherTest, ATrackIsPublishedFromItsFirstDetection) {
  auto run = [](bool fill) {
    SmoothingOptions so;
    so.lag_s = 1.0;
    so.fill_births = fill;
    std::map<int, double> x_at;
    FixedLagSmoother sm(so, MotionOptions{}, [&](int64_t t, int64_t, const std::vector<TrackView>& v) {
      for (const auto& u : v) {
        EXPECT_EQ(u.state, TrackState::kConfirmed);
        x_at[static_cast<int>(t / (100 * kMs))] = u.x(0);
      }
    });
    for (int k = 0; k < 40; ++k) {
      std::vector<TrackView> tracks;
      if (k >= 13) {  // born at k = 10 (first detection), confirmed at k = 13, walking 1 m/s along x
        TrackView v;
        v.id = 5;
        v.born_ns = 10 * 100 * kMs;
        v.last_seen_ns = k * 100 * kMs;
        v.x << 0.1 * k, 0.0, 1.0, 0.0;
        v.P = Matrix4d::Identity() * 1e-4;
        v.state = TrackState::kConfirmed;
        tracks.push_back(v);
      }
      sm.push(k * 100 * kMs, k, tracks);
    }
    sm.flush();
    EXPECT_EQ(sm.birthsFilled(), fill ? 3 : 0);
    return x_at;
  };
  const auto filled = run(true);
  ASSERT_EQ(filled.size(), 30u);
  EXPECT_EQ(filled.begin()->first, 10);
  for (const auto& [k, x] : filled) EXPECT_NEAR(x, 0.1 * k, 1e-6) << k;
  const auto as_tracked = run(false);
  ASSERT_EQ(as_tracked.size(), 27u);
  EXPECT_EQ(as_tracked.begin()->first, 13);
}

TEST(FixedLagSmootherTest, HoldsAtMostTwiceTheLagWhateverTheLength) {
  SmoothingOptions so;
  so.lag_s = 0.5;
  int64_t released = 0;
  FixedLagSmoother sm(so, MotionOptions{}, [&](int64_t, int64_t, const std::vector<TrackView>&) { ++released; });
  TrackView v;
  for (int k = 0; k < 5000; ++k) {
    v.x(0) = 0.01 * k;
    sm.push(static_cast<int64_t>(k) * 10 * kMs, k, {v});
  }
  EXPECT_LE(sm.maxHeld(), 101u);
  // The swap repair after it (on by default) holds swap_max_encounter_s +
  // 2 swap_window_s + 0.5 s (6.5 s: 650 updates at 100 Hz) more.
  ASSERT_NE(sm.repair(), nullptr);
  EXPECT_LE(sm.repair()->maxHeld(), 652u);
  EXPECT_GE(released, 5000 - 101 - 652);
  sm.flush();
  EXPECT_EQ(released, 5000);
  EXPECT_EQ(sm.held(), 0u);
}

}  // namespace
}  // namespace laflector::tracking
