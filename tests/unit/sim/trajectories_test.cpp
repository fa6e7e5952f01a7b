// Real-trajectory input of laflector-sim: obsmat and CSV readers, frame
// step, the Hermite path (exact at samples, smooth between), windows, the
// scene made of a window, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "common/error.h"
#include "sim/simulate.h"
#include "sim/trajectories.h"
#include "testing/test_util.h"

namespace laflector::sim {
namespace {

using Eigen::Vector2d;

/// One obsmat row: frame id x z y vx vz vy.
std::string row(double frame, double id, double x, double y) {
  char b[200];
  std::snprintf(b, sizeof b, "   %.7e   %.7e   %.7e   0.0000000e+00   %.7e   0.0e+00   0.0e+00   0.0e+00\n", frame, id,
                x, y);
  return b;
}

/// `parse()` throws an InputError whose message contains `what`.
template <typename F>
void expectInputError(F parse, const std::string& what) {
  try {
    parse();
    ADD_FAILURE() << "no error for: " << what;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

const TrajectoryPerson& person(const TrajectorySet& s, int64_t id) {
  for (const auto& p : s.people)
    if (p.id == id) return p;
  throw std::runtime_error("no person " + std::to_string(id));
}

TEST(Obsmat, ReadsXAndYAndMapsFramesBySampleStep) {
  // Frame step 10 (25 fps video, a sample every 0.4 s); person 2 has a gap of two steps.
  std::string t;
  for (int k = 0; k < 5; ++k) t += row(100 + 10 * k, 1, 1.0 + 0.5 * k, -2.0);
  t += row(100, 2, 3.0, 4.0) + row(110, 2, 3.0, 4.5) + row(130, 2, 3.0, 5.5);
  const TrajectorySet s = parseObsmat(t, "mem");
  EXPECT_EQ(s.format, "obsmat");
  EXPECT_DOUBLE_EQ(s.frame_step, 10.0);
  EXPECT_DOUBLE_EQ(s.seconds_per_frame, 0.04);
  EXPECT_EQ(s.rows, 8);
  ASSERT_EQ(s.people.size(), 2u);
  const auto& p1 = person(s, 1);
  ASSERT_EQ(p1.samples.size(), 5u);
  EXPECT_DOUBLE_EQ(p1.tFirst(), 4.0);
  EXPECT_DOUBLE_EQ(p1.tLast(), 5.6);
  EXPECT_DOUBLE_EQ(p1.samples[2].p.x(), 2.0);  // column 3 is x
  EXPECT_DOUBLE_EQ(p1.samples[2].p.y(), -2.0);  // column 5 is y (column 4, z, is height)
  EXPECT_DOUBLE_EQ(person(s, 2).tLast(), 5.2);
  EXPECT_EQ(s.skips.total(), 0);
}

TEST(Obsmat, FrameStepIsTheMostCommonDifferenceWithinOnePerson) {
  // ETH seq_eth steps 6 frames per sample; ids interleave in frame order.
  EXPECT_DOUBLE_EQ(mostCommonFrameStep({{1, 780}, {2, 780}, {1, 786}, {2, 786}, {1, 792}, {2, 804}, {1, 798}}), 6.0);
  // Differences between different people (780 -> 781) do not count.
  EXPECT_DOUBLE_EQ(mostCommonFrameStep({{1, 780}, {2, 781}, {1, 790}, {2, 791}, {1, 800}}), 10.0);
  // A tie goes to the smaller step; nobody with two samples gives 0.
  EXPECT_DOUBLE_EQ(mostCommonFrameStep({{1, 0}, {1, 6}, {2, 0}, {2, 10}}), 6.0);
  EXPECT_DOUBLE_EQ(mostCommonFrameStep({{1, 0}, {2, 6}}), 0.0);
}

TEST(Obsmat, BadRowsAreCountedSkipsOrErrorsNamingTheLine) {
  std::string good;
  for (int k = 0; k < 4; ++k) good += row(6 * k, 1, k, 0.0);
  // NaN and inf coordinates, a truncated row, a person with one sample, a repeated sample.
  std::string t = good + row(0, 2, 1.0, 1.0) + row(6, 2, NAN, 1.0) + row(12, 2, 1.0, INFINITY) + row(18, 2, 1.5, 1.0) +
                  "   2.4e+01   2.0e+00   1.0e+00\n" + row(0, 3, 5.0, 5.0) + row(18, 1, 9.0, 9.0);
  const TrajectorySet s = parseObsmat(t, "mem");
  EXPECT_EQ(s.skips.count("non-finite value"), 2);
  EXPECT_EQ(s.skips.count("truncated row"), 1);
  EXPECT_EQ(s.skips.count("person with a single sample"), 1);
  EXPECT_EQ(s.skips.count("repeated sample"), 1);
  ASSERT_EQ(s.people.size(), 2u);  // 1 and 2; 3 had one sample
  EXPECT_EQ(person(s, 2).samples.size(), 2u);
  EXPECT_DOUBLE_EQ(person(s, 1).samples.back().p.x(), 3.0);  // the first of the repeated samples is kept

  auto throwsNaming = [](const std::string& text, const std::string& what) {
    expectInputError([&] { parseObsmat(text, "f.txt"); }, what);
  };
  throwsNaming(good + "   3.0e+01   1.0e+00   abc   0.0   1.0   0   0   0\n", "f.txt:5: 'abc' is not a number");
  throwsNaming(good + "   3.0e+01   1.0e+00   1.0   0.0   1.0   0   0   0   7\n", "f.txt:5: 9 columns");
  throwsNaming(good + row(30.5, 1, 1, 1), "f.txt:5: the frame must be an integer");
  throwsNaming("", "no person has two samples");
  throwsNaming(row(0, 1, 0, 0) + row(6, 2, 0, 0), "no person has two samples");
  throwsNaming(row(0, 1, NAN, 0) + row(6, 1, INFINITY, 0), "no person has two samples");
}

TEST(TrajectoryCsv, AnyColumnOrderAndCountedSkips) {
  const TrajectorySet s = parseTrajectoryCsv(
      "x, person_id ,t,y\n1.0,7,0.0,2.0\n2.0,7,0.5,2.0\n3.0,7,1.5,2.0\n0,8,0.2,0\n0,8,nan,0\n1,8\n1,8,0.7,1\n", "a.csv");
  EXPECT_EQ(s.format, "csv");
  EXPECT_EQ(s.rows, 7);
  EXPECT_EQ(s.skips.count("non-finite value"), 1);
  EXPECT_EQ(s.skips.count("truncated row"), 1);
  ASSERT_EQ(s.people.size(), 2u);
  const auto& p = person(s, 7);
  ASSERT_EQ(p.samples.size(), 3u);
  EXPECT_DOUBLE_EQ(p.samples[1].t_s, 0.5);
  EXPECT_DOUBLE_EQ(p.samples[2].p.x(), 3.0);
  EXPECT_DOUBLE_EQ(p.samples[2].p.y(), 2.0);
  EXPECT_DOUBLE_EQ(person(s, 8).tLast(), 0.7);

  auto throwsNaming = [](const std::string& text, const std::string& what) {
    expectInputError([&] { parseTrajectoryCsv(text, "b.csv"); }, what);
  };
  throwsNaming("t,person_id,x,y,speed\n0,1,0,0,1\n", "b.csv:1: unknown column 'speed'");
  throwsNaming("t,person_id,x\n0,1,0\n", "no column 'y'");
  throwsNaming("t,t,person_id,x,y\n", "column 't' twice");
  throwsNaming("", "empty file");
  throwsNaming("t,person_id,x,y\n0,1,0,0\n1,1,zero,0\n", "b.csv:3: x 'zero' is not a number");
  throwsNaming("t,person_id,x,y\n0,1.5,0,0\n", "b.csv:2: person_id must be an integer");
  throwsNaming("t,person_id,x,y\n0,1,0,0\n1,2,0,0\n", "no usable trajectory");
}

TEST(TrajectoryFile, ReadsCsvOrObsmatByContentAndTheGroupsBesideIt) {
  const std::string dir = testing::makeTempDir("traj_file");
  std::string t;
  for (int k = 0; k < 3; ++k) t += row(10 * k, 1, k, 0) + row(10 * k, 2, k, 1) + row(10 * k, 3, k, 5);
  std::ofstream(dir + "/x_obsmat.txt") << t;
  std::ofstream(dir + "/x_groups.txt") << "1 2\n3 99\n\n";
  const TrajectorySet s = readTrajectories(dir + "/x_obsmat.txt");
  EXPECT_EQ(s.format, "obsmat");
  EXPECT_EQ(s.groups, 1);  // "3 99": 99 is not in the file, so 3 walks alone
  EXPECT_EQ(s.groups_source, dir + "/x_groups.txt");
  EXPECT_EQ(person(s, 1).group, 1);
  EXPECT_EQ(person(s, 2).group, 1);
  EXPECT_EQ(person(s, 3).group, 0);
  std::ofstream(dir + "/y.csv") << "person_id,t,x,y\n4,0,0,0\n4,1,1,0\n";
  EXPECT_EQ(readTrajectories(dir + "/y.csv").format, "csv");
  EXPECT_THROW(readTrajectories(dir + "/missing.txt"), InputError);
  std::ofstream(dir + "/z_groups.txt") << "1 x\n";
  std::ofstream(dir + "/z_obsmat.txt") << t;
  EXPECT_THROW(readTrajectories(dir + "/z_obsmat.txt"), InputError);
}

std::vector<PathSample> samplesOf(const std::vector<std::pair<double, Vector2d>>& tp) {
  std::vector<PathSample> s;
  for (const auto& [t, p] : tp) {
    PathSample q;
    q.t_s = t;
    q.p = p;
    s.push_back(q);
  }
  finishPath(s);
  return s;
}

TEST(TrajectoryPath, ExactAtSamplesAndSmoothBetween) {
  // Samples on a circle of radius 3 m every 0.4 s (~1 m/s), one sample at an uneven time.
  std::vector<std::pair<double, Vector2d>> tp;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.4 * k + (k == 7 ? 0.1 : 0.0);
    tp.push_back({t, {3.0 * std::cos(t / 3.0), 3.0 * std::sin(t / 3.0)}});
  }
  const auto s = samplesOf(tp);
  Vector2d p, v, p2, v2;
  for (const auto& [t, q] : tp) {
    pathAt(s, t, p, v);
    EXPECT_NEAR((p - q).norm(), 0.0, 1e-12) << "at sample t " << t;
    // Continuous velocity through the sample (C1): the same from both sides.
    pathAt(s, t - 1e-7, p, v);
    pathAt(s, t + 1e-7, p2, v2);
    if (t > 0 && t < tp.back().first) {
      EXPECT_NEAR((v - v2).norm(), 0.0, 1e-5) << "at sample t " << t;
    }
  }
  // Between samples the curve stays on the circle (the chord would be up to 2.2 mm inside) and at ~1 m/s.
  double worst = 0.0;
  for (double t = 0.4; t < 7.6; t += 0.013) {
    pathAt(s, t, p, v);
    worst = std::max(worst, std::abs(p.norm() - 3.0));
    EXPECT_NEAR(v.norm(), 1.0, 0.02) << t;
  }
  EXPECT_LT(worst, 3e-4);
  // Arc length: a third of a circumference per pi seconds.
  EXPECT_NEAR(s.back().walked_m, s.back().t_s, 2e-3);
  // Straight motion at constant speed is reproduced exactly (Catmull-Rom keeps lines).
  const auto line = samplesOf({{0.0, {0, 0}}, {0.4, {0.5, 0}}, {0.8, {1.0, 0}}, {1.2, {1.5, 0}}});
  pathAt(line, 0.5, p, v);
  EXPECT_NEAR(p.x(), 0.625, 1e-12);
  EXPECT_NEAR(v.x(), 1.25, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  // Headings follow the motion and are held while standing.
  const auto stop = samplesOf({{0.0, {0, 0}}, {0.4, {0, 0.5}}, {0.8, {0, 1.0}}, {1.2, {0, 1.02}}, {1.6, {0.01, 1.02}}});
  EXPECT_NEAR(stop.back().heading_rad, 0.5 * M_PI, 1e-9);
}

TrajectorySet threePeople() {
  // A: 0..100 s, B: 50..70 s, C: 200..205 s, straight lines.
  std::string csv = "t,person_id,x,y\n";
  for (int k = 0; k <= 250; ++k) csv += std::to_string(0.4 * k) + ",1," + std::to_string(0.04 * k) + ",0\n";
  for (int k = 0; k <= 50; ++k) csv += std::to_string(50 + 0.4 * k) + ",2,5," + std::to_string(0.1 * k) + "\n";
  csv += "200,3,0,-3\n205,3,1,-3\n";
  return parseTrajectoryCsv(csv, "three.csv");
}

TEST(TrajectoryWindow, DensestIsTheHighestMeanNumberPresentEarliestFirst) {
  const TrajectorySet s = threePeople();
  EXPECT_NEAR(meanPeoplePresent(s, 0, 60), 70.0 / 60.0, 1e-9);
  const TimeWindow w = densestWindow(s, 60.0);
  // Any start in [10, 50] covers all of B and 60 s of A: the earliest is 10 s.
  EXPECT_NEAR(w.start_s, 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(w.duration_s, 60.0);
  EXPECT_NEAR(w.mean_people, 80.0 / 60.0, 1e-9);
  EXPECT_EQ(w.people, 2);
  // Shorter file than the window: the whole span.
  EXPECT_NEAR(densestWindow(s, 1000.0).duration_s, 205.0, 1e-9);
  EXPECT_EQ(checkedWindow(s, 199.0, 10.0).people, 1);
  EXPECT_THROW(checkedWindow(s, 120.0, 60.0), ConfigError);  // nobody between 100 and 200 s
  EXPECT_THROW(checkedWindow(s, 0.0, 0.0), ConfigError);
  EXPECT_DOUBLE_EQ(parseWindow("12.5,30").start_s, 12.5);
  EXPECT_DOUBLE_EQ(parseWindow("12.5,30").duration_s, 30.0);
  for (const char* bad : {"12", "a,b", "1,-3", "1,0", "nan,3", "1,inf", "1,2,3"})
    EXPECT_THROW(parseWindow(bad), ConfigError) << bad;
}

TEST(TrajectoryScene, WallsSensorsPeopleAndPresenceOfTheWindow) {
  const TrajectorySet s = threePeople();
  TrajectorySceneOptions o;
  o.has_window = true;
  o.window_start_s = 40.0;
  o.window_duration_s = 60.0;
  TimeWindow used;
  const Scenario sc = makeTrajectoryScenario(s, o, &used);
  EXPECT_DOUBLE_EQ(used.start_s, 40.0);
  EXPECT_DOUBLE_EQ(sc.duration_s, 60.0);
  ASSERT_EQ(sc.people.size(), 2u);
  EXPECT_EQ(sc.people[0].id, 1);
  // A is present from the window's start to their last sample, B from 10 s to 30 s.
  EXPECT_DOUBLE_EQ(sc.people[0].tStart(), 0.0);
  EXPECT_NEAR(sc.people[0].tEnd(), 60.0, 1e-9);
  EXPECT_NEAR(sc.people[1].tStart(), 10.0, 1e-9);
  EXPECT_NEAR(sc.people[1].tEnd(), 30.0, 1e-9);
  EXPECT_TRUE(sc.people[1].at(30.0).present);
  EXPECT_FALSE(sc.people[1].at(30.01).present);
  EXPECT_FALSE(sc.people[1].at(9.99).present);
  EXPECT_NEAR(sc.people[0].at(10.0).center.x(), 0.1 * 50, 1e-9);  // x = 0.1 t at file time 50 s
  // Extent in the window: A from x 4 to 10 at y 0, B at x 5 from y 0 to 5; walls 1.5 m outside.
  EXPECT_NEAR(sc.world.boundsMin().x(), 4.0 - 1.5, 1e-9);
  EXPECT_NEAR(sc.world.boundsMin().y(), -1.5, 1e-9);
  EXPECT_NEAR(sc.world.boundsMax().x(), 11.5, 1e-9);
  EXPECT_NEAR(sc.world.boundsMax().y(), 6.5, 1e-9);
  ASSERT_EQ(sc.sensors.size(), 4u);
  EXPECT_EQ(sc.sensors[0].name, "lidar_sw");
  EXPECT_NEAR(sc.sensors[0].pose.x, 2.5 + 0.2, 1e-9);
  EXPECT_NEAR(sc.sensors[0].pose.y, -1.5 + 0.2, 1e-9);
  EXPECT_NEAR(sc.sensors[1].pose.y, 6.5 - 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(sc.sensors[0].fov_deg, 270.0);
  o.sensors = 6;
  EXPECT_EQ(makeTrajectoryScenario(s, o).sensors[5].name, "lidar_n");
  o.sensors = 9;
  EXPECT_THROW(makeTrajectoryScenario(s, o), ConfigError);
  o.sensors = 4;
  o.window_start_s = 120;
  EXPECT_THROW(makeTrajectoryScenario(s, o), ConfigError);  // empty window
}

TEST(TrajectoryScene, OnePersonFileSimulatesDeterministically) {
  const TrajectorySet s = parseTrajectoryCsv("t,person_id,x,y\n0,1,0,0\n2,1,2,0\n4,1,2,2\n", "one.csv");
  TrajectorySceneOptions o;
  o.sensors = 2;
  const Scenario sc = makeTrajectoryScenario(s, o);
  EXPECT_DOUBLE_EQ(sc.duration_s, 4.0);  // the whole (short) file
  const SimOutput a = simulate(sc), b = simulate(sc);
  ASSERT_EQ(a.scans.size(), 2u * 60u);  // 2 sensors, 4 s at 15 Hz
  ASSERT_EQ(a.ground_truth.size(), 60u);
  for (std::size_t i = 0; i < a.scans.size(); ++i) ASSERT_EQ(a.scans[i].ranges_m, b.scans[i].ranges_m);
  int seen = 0;
  for (const auto& r : a.ground_truth) seen += r.visible();
  EXPECT_EQ(seen, 60);  // in an empty room both sensors see the one person all the time
  o.seed = 1;
  const SimOutput c = simulate(makeTrajectoryScenario(s, o));
  EXPECT_NE(a.scans[3].ranges_m, c.scans[3].ranges_m);
}

}  // namespace
}  // namespace laflector::sim

namespace laflector::sim {
namespace {

// A real file of ../shared/data (skips when absent): the densest minute of
// UCY zara01, and a window of ETH seq_hotel where three people stand
// throughout, which the ray caster must see.
TEST(RealTrajectories, Zara01DensestMinuteExactCounts) {
  LAFLECTOR_REQUIRE_DATA(path, "trajectories/ucy_zara01_obsmat.txt");
  const TrajectorySet set = readTrajectories(path);
  EXPECT_DOUBLE_EQ(set.frame_step, 10.0);
  EXPECT_EQ(set.people.size(), 148u);
  EXPECT_EQ(set.skips.total(), 0);
  EXPECT_EQ(set.groups, 45);
  TimeWindow w;
  const Scenario sc = makeTrajectoryScenario(set, TrajectorySceneOptions{}, &w);
  EXPECT_NEAR(w.start_s, 206.04, 1e-9);
  EXPECT_DOUBLE_EQ(w.duration_s, 60.0);
  EXPECT_NEAR(w.mean_people, 8.28, 0.005);
  EXPECT_EQ(w.people, 43);
  ASSERT_EQ(sc.people.size(), 43u);
  EXPECT_EQ(sc.sensors.size(), 4u);
  const SimOutput out = simulate(sc);
  EXPECT_EQ(out.scans.size(), 3600u);  // 4 sensors, 60 s at 15 Hz
  EXPECT_EQ(out.ground_truth.size(), 7452u);
  int seen = 0;
  for (const auto& r : out.ground_truth) seen += r.visible();
  EXPECT_GT(seen, 0.95 * out.ground_truth.size());
}

TEST(RealTrajectories, HotelStandingPeopleAreSeenByTheRayCaster) {
  LAFLECTOR_REQUIRE_DATA(path, "trajectories/eth_seq_hotel_obsmat.txt");
  const TrajectorySet set = readTrajectories(path);
  EXPECT_DOUBLE_EQ(set.frame_step, 10.0);
  EXPECT_EQ(set.skips.count("person with a single sample"), 1);  // person 314
  TrajectorySceneOptions o;
  o.has_window = true;
  o.window_start_s = 644.84;
  o.window_duration_s = 18.4;
  const Scenario sc = makeTrajectoryScenario(set, o);
  EXPECT_EQ(sc.people.size(), 31u);
  const SimOutput out = simulate(sc);
  EXPECT_EQ(out.ground_truth.size(), 3642u);
  // People 361, 369 and 371 stand there for the whole window (every frame,
  // within 0.5 m of their mean position: laflector-eval's definition).
  std::map<int64_t, std::vector<GroundTruthRow>> rows;
  for (const auto& r : out.ground_truth) rows[r.person_id].push_back(r);
  const std::size_t frames = 276;  // 18.4 s at 15 Hz
  for (int64_t id : {361, 369, 371}) {
    const auto& p = rows.at(id);
    ASSERT_EQ(p.size(), frames) << id;
    double mx = 0, my = 0;
    for (const auto& r : p) mx += r.x / frames, my += r.y / frames;
    int seen = 0;
    for (const auto& r : p) {
      EXPECT_LE(std::hypot(r.x - mx, r.y - my), 0.5) << id;
      seen += r.visible();
    }
    EXPECT_GE(seen, 0.9 * frames) << "person " << id << " is seen in " << seen << " of " << frames << " frames";
  }
}

}  // namespace
}  // namespace laflector::sim
