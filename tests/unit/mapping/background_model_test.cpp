// Background model on synthetic scenes with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include "common/error.h"
#include "detection/synthetic_scene.h"
#include "mapping/background_model.h"
#include "testing/test_util.h"

namespace laflector::mapping {
namespace {

using detection::SyntheticLidar;
using detection::SyntheticScene;

constexpr int64_t kDtNs = 100'000'000;  // 10 Hz

struct Fixture {
  SyntheticScene room = SyntheticScene::room(-1, -4, 8, 4);
  SyntheticLidar lidar = SyntheticLidar::make(360, 3.14159265, 12.0);
  std::mt19937 rng{42};
  int64_t t_ns = 0;

  sensors::Scan next(const SyntheticScene& scene) {
    t_ns += kDtNs;
    return renderScan(scene, lidar, t_ns, rng);
  }
  /// Learns `seconds` of `scene`; returns the foreground beam count of the last scan.
  int run(BackgroundModel& m, const SyntheticScene& scene, double seconds) {
    std::vector<BeamState> st;
    int fg = 0;
    const int n = static_cast<int>(std::lround(seconds * 10));
    for (int k = 0; k < n; ++k) {
      m.classifyAndUpdate(next(scene), st);
      fg = 0;
      for (auto s : st) fg += s == BeamState::kForeground;
    }
    return fg;
  }
  int foreground(const BackgroundModel& m, const SyntheticScene& scene) {
    std::vector<BeamState> st;
    m.classify(next(scene), st);
    int fg = 0;
    for (auto s : st) fg += s == BeamState::kForeground;
    return fg;
  }
};

/// A 0.45 m square box (a chair seen at seat height).
void addBox(SyntheticScene& s, Eigen::Vector2d c, double half = 0.225) {
  const Eigen::Vector2d a = c + Eigen::Vector2d(-half, -half), b = c + Eigen::Vector2d(half, -half),
                        d = c + Eigen::Vector2d(half, half), e = c + Eigen::Vector2d(-half, half);
  s.walls.push_back({a, b});
  s.walls.push_back({b, d});
  s.walls.push_back({d, e});
  s.walls.push_back({e, a});
}

TEST(BackgroundModel, LearnsTheWallsWhilePeopleWalkPast) {
  Fixture f;
  BackgroundModel m;
  std::vector<BeamState> st;
  // 30 s with a person walking back and forth 2 m in front of the sensor:
  // the room is never empty while learning.
  for (int k = 0; k < 300; ++k) {
    SyntheticScene s = f.room;
    const double y = -3.0 + 6.0 * std::abs(std::fmod(k * 0.012, 2.0) - 1.0);
    s.addLegs({2.0, y}, 1.57);
    m.classifyAndUpdate(f.next(s), st);
  }
  int good = 0;
  for (std::size_t i = 0; i < m.beams(); ++i) {
    const double a = f.lidar.angle_min_rad + i * f.lidar.angle_increment_rad;
    const double truth = detection::castRay(f.room, {0, 0}, {std::cos(a), std::sin(a)});
    good += std::abs(m.nearestBackground(i) - truth) < 0.05;
  }
  EXPECT_GE(good, static_cast<int>(0.98 * m.beams())) << "beams whose background is the wall";
  EXPECT_EQ(f.foreground(m, f.room), 0) << "the empty room has no moving point";
  SyntheticScene person = f.room;
  person.addLegs({3.0, 1.0});
  EXPECT_GE(f.foreground(m, person), 8) << "a person in front of the wall is foreground";
}

TEST(BackgroundModel, PersonStandingStillFiveMinutesStaysForeground) {
  Fixture f;
  BackgroundModel m;  // defaults: absorb_after_s = 600
  f.run(m, f.room, 10.0);
  SyntheticScene still = f.room;
  still.addLegs({3.0, -1.0});
  const int fg_start = f.run(m, still, 1.0);
  ASSERT_GE(fg_start, 8);
  const int fg_end = f.run(m, still, 300.0);
  EXPECT_EQ(fg_end, fg_start) << "after 5 minutes standing still the legs are still foreground";
}

TEST(BackgroundModel, ChairMovedAndLeftBecomesBackgroundAfterAbsorbTime) {
  Fixture f;
  BackgroundOptions o;
  ASSERT_DOUBLE_EQ(o.absorb_after_s, 600.0);
  BackgroundModel m(o);
  f.run(m, f.room, 10.0);
  SyntheticScene chair = f.room;
  addBox(chair, {4.0, 1.5});
  EXPECT_GE(f.run(m, chair, 1.0), 8) << "the moved chair is foreground at first";
  EXPECT_GE(f.run(m, chair, 0.97 * 600.0 - 1.0), 8) << "still foreground before absorb_after_s";
  EXPECT_EQ(f.run(m, chair, 0.06 * 600.0), 0) << "background after absorb_after_s";
  // The chair is taken away again: the wall behind is revealed, the chair's
  // surface is forgotten, and a person where the chair stood is foreground.
  f.run(m, f.room, o.forget_after_s + 2.0);
  SyntheticScene person = f.room;
  person.addLegs({4.0, 1.5});
  EXPECT_GE(f.foreground(m, person), 6);
}

TEST(BackgroundModel, ShorterConfiguredAbsorbTimeIsHonoured) {
  Fixture f;
  BackgroundOptions o;
  o.absorb_after_s = 30.0;
  BackgroundModel m(o);
  f.run(m, f.room, 10.0);
  SyntheticScene chair = f.room;
  addBox(chair, {3.0, -1.0});
  EXPECT_GE(f.run(m, chair, 29.0), 8);
  EXPECT_EQ(f.run(m, chair, 2.0), 0);
}

TEST(BackgroundModel, MixedPixelsAtEdgesAreNeverForeground) {
  Fixture f;
  f.lidar.mixed_probability = 0.5;  // half of the edge beams return a range between the surfaces
  SyntheticScene scene = f.room;
  addBox(scene, {3.0, 1.0}, 0.4);  // a pillar: four depth edges
  addBox(scene, {5.0, -2.0}, 0.3);
  BackgroundModel m;
  f.run(m, scene, 20.0);
  std::vector<BeamState> st;
  int fg_total = 0;
  for (int k = 0; k < 600; ++k) {
    const auto scan = f.next(scene);
    m.classifyAndUpdate(scan, st);
    for (auto s : st) fg_total += s == BeamState::kForeground;
  }
  EXPECT_EQ(fg_total, 0) << "mixed-pixel returns reported as moving over 60 s";
  // Without the neighbour check they would be.
  BackgroundOptions no_nb;
  no_nb.neighbour_beams = 0;
  BackgroundModel m0(no_nb);
  f.run(m0, scene, 20.0);
  int fg0 = 0;
  for (int k = 0; k < 100; ++k) fg0 += f.run(m0, scene, 0.1);
  EXPECT_GT(fg0, 0) << "the scene does produce mixed pixels";
}

TEST(BackgroundModel, NoReturnBeamsAreNeverForegroundAndOpenSpaceIsBackground) {
  Fixture f;
  SyntheticScene open = f.room;
  open.walls.erase(open.walls.begin() + 1);  // no wall at x = 8: beyond range_max there
  f.lidar.range_max_m = 6.0;
  BackgroundModel m;
  f.run(m, open, 10.0);
  EXPECT_GT(m.learntFraction(), 0.99);
  int open_beams = 0;
  for (std::size_t i = 0; i < m.beams(); ++i) open_beams += std::isinf(m.nearestBackground(i));
  EXPECT_GT(open_beams, 20) << "beams into open space have no-return background";
  // NaN, 0, inf and negative ranges inside a person: never foreground.
  SyntheticScene person = open;
  person.addLegs({4.0, 0.0});
  auto scan = f.next(person);
  std::vector<BeamState> st;
  m.classify(scan, st);
  int fg = 0;
  for (auto s : st) fg += s == BeamState::kForeground;
  ASSERT_GE(fg, 6) << "a person in front of open space is foreground";
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), 0.0f, std::numeric_limits<float>::infinity(), -1.0f};
  int k = 0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    if (st[i] == BeamState::kForeground) scan.ranges_m[i] = bad[k++ % 4];
  }
  m.classify(scan, st);
  for (auto s : st) EXPECT_NE(s, BeamState::kForeground);
}

/// A wall at 5.4 m (range_max 5.6 m) across beams 0-19 whose beams 8-11 (a
/// dark patch) return only every other scan, and beams 30-33 seeing
/// something at 5.3 m in open space that flickers the same way.
sensors::Scan flickerScan(int k, bool patch, bool far_thing) {
  sensors::Scan s;
  s.sensor = "far";
  s.stamp_ns = static_cast<int64_t>(k) * kDtNs;
  s.angle_min_rad = -0.35f;
  s.angle_increment_rad = 0.0175f;
  s.range_max_m = 5.6f;
  s.ranges_m.assign(40, std::numeric_limits<float>::infinity());
  for (int i = 0; i < 20; ++i) s.ranges_m[static_cast<std::size_t>(i)] = 5.4f;
  for (int i = 8; i < 12; ++i) s.ranges_m[static_cast<std::size_t>(i)] = patch ? 5.38f : std::nanf("");
  for (int i = 30; i < 34; ++i)
    if (far_thing) s.ranges_m[static_cast<std::size_t>(i)] = 5.3f;
  return s;
}

int foregroundIn(const std::vector<BeamState>& st, int from, int to) {
  int n = 0;
  for (int i = from; i < to; ++i) n += st[static_cast<std::size_t>(i)] == BeamState::kForeground;
  return n;
}

TEST(BackgroundModel, AFlickeringPatchOfAWallBecomesBackgroundAFlickeringThingInOpenSpaceDoesNot) {
  BackgroundModel m;  // flicker_flips 150
  std::vector<BeamState> st;
  int patch_fg_early = 0, patch_fg_late = 0, far_fg_late = 0;
  for (int k = 0; k < 600; ++k) {  // 60 s, both flicker at 50 %
    const bool on = k % 2 == 0;
    m.classifyAndUpdate(flickerScan(k, on, on), st);
    if (!on) continue;
    if (k >= 100 && k < 200) patch_fg_early += foregroundIn(st, 8, 12);
    if (k >= 400) patch_fg_late += foregroundIn(st, 8, 12);
    if (k >= 400) far_fg_late += foregroundIn(st, 30, 34);
  }
  // Beams 8 and 11 are background already next to the wall (mixed-pixel
  // rule); 9 and 10 are not, until the patch has flickered 150 times.
  EXPECT_EQ(patch_fg_early, 50 * 2) << "before 150 flips the patch is not background yet";
  EXPECT_EQ(patch_fg_late, 0) << "after 150 flips (30 s) the dark patch of the wall is background";
  EXPECT_EQ(far_fg_late, 100 * 4) << "a flickering thing in open space (a person far away) stays foreground";

  // People walking through a dark patch, one every 4 s: the pauses restart
  // the count, so the patch never becomes background.
  BackgroundModel walk;
  int walk_fg_late = 0;
  for (int k = 0; k < 1200; ++k) {
    const bool on = k % 40 < 6 && k % 2 == 0;
    walk.classifyAndUpdate(flickerScan(k, on, false), st);
    if (on && k >= 1000) walk_fg_late += foregroundIn(st, 8, 12);
  }
  EXPECT_EQ(walk_fg_late, 15 * 2);

  BackgroundOptions off;
  off.flicker_flips = 0;
  BackgroundModel never(off);
  int never_fg_late = 0;
  for (int k = 0; k < 600; ++k) {
    const bool on = k % 2 == 0;
    never.classifyAndUpdate(flickerScan(k, on, false), st);
    if (on && k >= 400) never_fg_late += foregroundIn(st, 8, 12);
  }
  EXPECT_EQ(never_fg_late, 100 * 2) << "flicker_flips 0 turns the rule off";
}

TEST(BackgroundModel, SaveAndLoadGiveTheSameClassification) {
  Fixture f;
  BackgroundModel m;
  f.run(m, f.room, 10.0);
  const std::string path = testing::makeTempDir() + "/background_synthetic.yaml";
  m.save(path);
  const BackgroundModel loaded = BackgroundModel::load(path);
  ASSERT_EQ(loaded.beams(), m.beams());
  EXPECT_EQ(loaded.sensor(), "synthetic");
  for (std::size_t i = 0; i < m.beams(); ++i) EXPECT_NEAR(loaded.nearestBackground(i), m.nearestBackground(i), 1e-4);
  SyntheticScene person = f.room;
  person.addLegs({2.5, 0.5});
  const auto scan = f.next(person);
  std::vector<BeamState> a, b;
  m.classify(scan, a);
  loaded.classify(scan, b);
  EXPECT_EQ(a, b);
}

TEST(BackgroundModel, ScanWithOtherBeamCountIsAnInputError) {
  Fixture f;
  BackgroundModel m;
  f.run(m, f.room, 0.5);
  f.lidar = SyntheticLidar::make(100, 3.0, 10.0);
  EXPECT_THROW(m.update(f.next(f.room)), InputError);
}

/// Three identical beams at `range_m`.
sensors::Scan threeBeams(int64_t t_ns, float range_m) {
  sensors::Scan s;
  s.sensor = "s";
  s.stamp_ns = t_ns;
  s.angle_min_rad = -0.01f;
  s.angle_increment_rad = 0.01f;
  s.range_min_m = 0.05f;
  s.range_max_m = 20.0f;
  s.ranges_m.assign(3, range_m);
  return s;
}

/// The limit the model must classify with: the nearest background range
/// minus its tolerance (here 3 sigma: match_min_m tiny, match_rel 0).
float expectedLimit(const BackgroundModel& m, std::size_t i) {
  float lim = std::numeric_limits<float>::quiet_NaN();
  for (const RangeMode& r : m.modes(i)) {
    if (!r.background) continue;
    const float l = r.noReturn() ? std::numeric_limits<float>::infinity()
                                 : static_cast<float>(r.range_m - std::max(1e-4, 3.0 * static_cast<double>(r.sigma_m)));
    if (std::isnan(lim) || l < lim) lim = l;
  }
  return lim;
}

// A wall at 2 m learnt, then gone: the wall behind it at 4 m becomes
// background and, ten seconds later, the contradicted 2 m surface is
// forgotten in a scan that hits the 4 m one (its slot moves down while its
// spread is being learnt). After every scan the classification bound is the
// one the modes give, to the bit: a return at the bound is background, the
// float just in front of it foreground.
TEST(BackgroundModel, ForgettingASurfaceWhileTheOneBehindIsHitKeepsTheBoundExact) {
  BackgroundOptions o;
  o.match_min_m = 1e-4;
  o.match_rel = 0.0;
  BackgroundModel m(o);
  int64_t t = 0;
  for (int k = 0; k < 60; ++k) m.update(threeBeams(t += kDtNs, k % 2 ? 2.0f : 2.015f));
  ASSERT_EQ(m.modes(1).size(), 1u);
  ASSERT_TRUE(m.modes(1)[0].background);
  bool forgotten = false;
  std::vector<BeamState> st;
  // The 4 m surface's running mean and spread, computed here as the model
  // documents them (a = mean_alpha), from its first return on.
  float mean = 0.0f, sigma = 0.0f;
  for (int k = 0; k < 150; ++k) {
    const std::size_t before = m.modes(1).size();
    const float r = k % 3 ? 4.0f : 4.03f;
    m.update(threeBeams(t += kDtNs, r));
    if (k == 0) {
      mean = r;
      sigma = static_cast<float>(o.sigma_init_m);
    } else {
      const double a = o.mean_alpha, d = static_cast<double>(r) - mean;
      mean += static_cast<float>(a * d);
      sigma = static_cast<float>(std::max(o.sigma_min_m, std::sqrt((1.0 - a) * (sigma * sigma + a * d * d))));
    }
    const RangeMode* far = nullptr;
    for (const RangeMode& x : m.modes(1))
      if (x.range_m > 3.0f) far = &x;
    ASSERT_NE(far, nullptr);
    EXPECT_EQ(far->range_m, mean) << "scan " << k;
    EXPECT_EQ(far->sigma_m, sigma) << "scan " << k;
    if (before == 2 && m.modes(1).size() == 1) {
      forgotten = true;
      EXPECT_EQ(far, &m.modes(1)[0]);  // the surface hit, in slot 0 now
    }
    const float lim = expectedLimit(m, 1);
    if (std::isnan(lim)) continue;
    ASSERT_TRUE(std::isfinite(lim));
    m.classify(threeBeams(t, lim), st);
    EXPECT_EQ(st[1], BeamState::kBackground) << "scan " << k;
    m.classify(threeBeams(t, std::nextafter(lim, 0.0f)), st);
    EXPECT_EQ(st[1], BeamState::kForeground) << "scan " << k;
  }
  EXPECT_TRUE(forgotten);
  ASSERT_EQ(m.modes(1).size(), 1u);
  EXPECT_TRUE(m.modes(1)[0].background);
  EXPECT_GT(m.modes(1)[0].sigma_m, o.sigma_min_m);  // learnt from the 3 cm jitter, not the floor
}

// An empty-site reference from two seconds of an empty room: reveal's
// presence score needs ~3.5 s, promoteSteady makes every steady surface
// background at once, and a person standing there later is foreground.
TEST(BackgroundModel, PromoteSteadyCompletesAShortEmptySiteReference) {
  Fixture f;
  BackgroundModel m;
  f.run(m, f.room, 2.0);
  EXPECT_LT(m.learntFraction(), 0.5) << "two seconds are too few for reveal alone";
  EXPECT_NEAR(m.learntSeconds(), 2.0, 0.11);
  EXPECT_GT(m.promoteSteady(0.3), 300);
  EXPECT_DOUBLE_EQ(m.learntFraction(), 1.0);
  SyntheticScene with_person = f.room;
  with_person.addLegs({3.0, 1.0});
  EXPECT_GE(f.foreground(m, with_person), 4) << "the legs are in front of the reference";
  EXPECT_EQ(f.foreground(m, f.room), 0);
  EXPECT_THROW(m.promoteSteady(0.0), ConfigError);
}

// A passer-by in the reference recording is hit in few scans: not promoted.
TEST(BackgroundModel, PromoteSteadyLeavesAPasserByOut) {
  Fixture f;
  BackgroundModel m;
  std::vector<BeamState> st;
  for (int k = 0; k < 30; ++k) {
    SyntheticScene s = f.room;
    if (k < 5) s.addLegs({3.0, 1.0});  // 0.5 s of 3 s
    m.update(f.next(s));
  }
  m.promoteSteady(0.3);
  SyntheticScene with_person = f.room;
  with_person.addLegs({3.0, 1.0});
  EXPECT_GE(f.foreground(m, with_person), 4);
}

TEST(BackgroundModel, GeometryMismatchNamesBeamsAndAngles) {
  Fixture f;
  BackgroundModel m;
  EXPECT_EQ(m.geometryMismatch(f.next(f.room)), "") << "no geometry yet";
  f.run(m, f.room, 0.5);
  EXPECT_EQ(m.geometryMismatch(f.next(f.room)), "");
  sensors::Scan other = f.next(f.room);
  other.ranges_m.resize(100);
  EXPECT_EQ(m.geometryMismatch(other), "scans have 100 beams, the model 360");
  sensors::Scan turned = f.next(f.room);
  turned.angle_min_rad += 0.1f;
  EXPECT_NE(m.geometryMismatch(turned).find("scans start at"), std::string::npos);
  sensors::Scan finer = f.next(f.room);
  finer.angle_increment_rad *= 0.5f;
  EXPECT_NE(m.geometryMismatch(finer).find("rad apart"), std::string::npos);
  // Saved and loaded (9 digits): still the same geometry.
  const std::string path = testing::makeTempDir() + "/bg.yaml";
  m.save(path);
  EXPECT_EQ(BackgroundModel::load(path).geometryMismatch(f.next(f.room)), "");
}

TEST(BackgroundOptions, StrictYamlLoadsKeysAndRejectsTypos) {
  const std::string dir = testing::makeTempDir();
  {
    std::ofstream(dir + "/ok.yaml") << "absorb_after_s: 120\nneighbour_beams: 2\n";
    std::ofstream(dir + "/typo.yaml") << "absorb_after: 120\n";
    std::ofstream(dir + "/bad.yaml") << "reveal_presence: 1.5\n";
  }
  const auto o = BackgroundOptions::fromYaml(dir + "/ok.yaml");
  EXPECT_DOUBLE_EQ(o.absorb_after_s, 120.0);
  EXPECT_EQ(o.neighbour_beams, 2);
  EXPECT_DOUBLE_EQ(o.forget_after_s, BackgroundOptions().forget_after_s);
  try {
    BackgroundOptions::fromYaml(dir + "/typo.yaml");
    FAIL() << "typo accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("absorb_after"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("typo.yaml"), std::string::npos);
  }
  EXPECT_THROW(BackgroundOptions::fromYaml(dir + "/bad.yaml"), ConfigError);
}

}  // namespace
}  // namespace laflector::mapping
