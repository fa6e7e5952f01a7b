#include "eval/csv_io.h"
#include "eval/evaluate.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "common/error.h"
#include "eval/sequence.h"
#include "testing/test_util.h"

namespace laflector::eval {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::makeTempDir("eval_csv") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvIoTest, FindsColumnsByNameInAnyOrderWithExtraColumns) {
  const auto p = writeTemp("gt.csv", "y,extra,person_id,t,x\n2.5,foo,7,0.1,1.5\n\n# comment\n-1,bar,p2,0.2,3\r\n");
  const auto r = readGroundTruthCsv(p);
  ASSERT_EQ(r.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(r.samples[0].t_s, 0.1);
  EXPECT_EQ(r.samples[0].person_id, "7");
  EXPECT_DOUBLE_EQ(r.samples[0].p.x_m, 1.5);
  EXPECT_DOUBLE_EQ(r.samples[0].p.y_m, 2.5);
  EXPECT_EQ(r.samples[1].person_id, "p2");
  EXPECT_DOUBLE_EQ(r.samples[1].p.y_m, -1.0);
  EXPECT_EQ(r.skips.total(), 0);
}

TEST(CsvIoTest, CountsNanAndInfRowsAsSkips) {
  const auto p = writeTemp("tr.csv", "t,track_id,x,y,vx,vy\n0,1,nan,0,0,0\n0,2,1,inf,0,0\nnan,3,1,1,0,0\n0,4,1,1,0.5,-0.5\n");
  const auto r = readTracksCsv(p);
  ASSERT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples[0].track_id, "4");
  EXPECT_DOUBLE_EQ(r.samples[0].vx_mps, 0.5);
  EXPECT_DOUBLE_EQ(r.samples[0].vy_mps, -0.5);
  EXPECT_EQ(r.skips.count("non-finite position"), 2);
  EXPECT_EQ(r.skips.count("non-finite time"), 1);
}

TEST(CsvIoTest, MalformedRowsNameFileLineAndColumn) {
  const auto p = writeTemp("bad.csv", "t,person_id,x,y\n0,1,0,0\n0.1,1,abc,0\n");
  const std::string e = errorOf([&] { readGroundTruthCsv(p); });
  EXPECT_NE(e.find(p + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("'x'"), std::string::npos) << e;
  EXPECT_NE(e.find("abc"), std::string::npos) << e;

  const auto short_row = writeTemp("short.csv", "t,person_id,x,y\n0,1,0\n");
  const std::string e2 = errorOf([&] { readGroundTruthCsv(short_row); });
  EXPECT_NE(e2.find(short_row + ":2"), std::string::npos) << e2;

  const auto no_col = writeTemp("nocol.csv", "t,id,x,y\n0,1,0,0\n");
  const std::string e3 = errorOf([&] { readTracksCsv(no_col); });
  EXPECT_NE(e3.find("track_id"), std::string::npos) << e3;

  const auto empty = writeTemp("empty.csv", "");
  EXPECT_NE(errorOf([&] { readGroundTruthCsv(empty); }).find("empty"), std::string::npos);
  EXPECT_NE(errorOf([&] { readGroundTruthCsv("/nonexistent/gt.csv"); }).find("/nonexistent/gt.csv"),
            std::string::npos);
}

TEST(CsvIoTest, ReadsTheSimulatorsSittingAndVisibleFlags) {
  // laflector-sim's header; person 2 sits, person 3 is occluded (no hits).
  const auto p = writeTemp("gt.csv",
                           "t,person_id,x,y,vx,vy,sitting,visible,hits\n"
                           "1700000000.100000,1,0,0,0,0,0,1,12\n"
                           "1700000000.100000,2,1,1,0,0,1,0,0\n"
                           "1700000000.100000,3,2,2,0,0,0,0,0\n");
  const auto r = readGroundTruthCsv(p);
  ASSERT_EQ(r.samples.size(), 3u);
  EXPECT_NEAR(r.samples[0].t_s, 1700000000.1, 1e-6);
  EXPECT_TRUE(r.samples[0].in_scan_plane && r.samples[0].seen);
  EXPECT_FALSE(r.samples[1].in_scan_plane);
  EXPECT_TRUE(r.samples[2].in_scan_plane);
  EXPECT_FALSE(r.samples[2].seen);
  // Scored by default; filters drop them but keep the frame.
  const std::vector<TrackSample> none;
  EXPECT_EQ(buildSequence(r.samples, none, 0.05).num_gt_samples, 3);
  GtFilter sit;
  sit.exclude_sitting = true;
  const Sequence s1 = buildSequence(r.samples, none, 0.05, sit);
  EXPECT_EQ(s1.num_gt_samples, 2);
  EXPECT_EQ(s1.excluded_gt_rows, 1);
  GtFilter both = sit;
  both.exclude_unseen = true;
  const Sequence s2 = buildSequence(r.samples, none, 0.05, both);
  EXPECT_EQ(s2.num_gt_samples, 1);
  EXPECT_EQ(s2.person_ids, std::vector<std::string>{"1"});
  ASSERT_EQ(s2.frames.size(), 1u);
}

// A track that follows a hidden person (laflector-tracker's occluded rows) is
// neither a hit nor a false positive when that person is not scored; one far
// from every person still is a false positive. Old and new tracks CSVs read alike.
TEST(CsvIoTest, TrackRowsOnAnExcludedPersonAreNotScored) {
  const auto gt = readGroundTruthCsv(writeTemp("gt2.csv",
                                               "t,person_id,x,y,sitting,visible\n"
                                               "10.0,1,0,0,0,1\n"
                                               "10.0,2,3,0,0,0\n"));
  const auto old_csv = readTracksCsv(writeTemp("tr_old.csv", "t,track_id,x,y,vx,vy\n10.0,5,0.1,0,0,0\n10.0,6,3.2,0,0,0\n"
                                                             "10.0,7,8,8,0,0\n"));
  const auto new_csv = readTracksCsv(writeTemp("tr_new.csv", "t,track_id,x,y,vx,vy,state\n10.0,5,0.1,0,0,0,confirmed\n"
                                                             "10.0,6,3.2,0,0,0,occluded\n10.0,7,8,8,0,0,confirmed\n"));
  ASSERT_EQ(old_csv.samples.size(), 3u);
  ASSERT_EQ(new_csv.samples.size(), 3u);
  for (const auto* tr : {&old_csv, &new_csv}) {
    EvalOptions o;
    o.gt_filter.exclude_unseen = true;
    const EvalReport r = evaluate(gt.samples, tr->samples, o);
    EXPECT_EQ(r.seq.track_rows_on_excluded, 1);
    EXPECT_EQ(r.mot.matches, 1);
    EXPECT_EQ(r.mot.misses, 0);
    EXPECT_EQ(r.mot.false_positives, 1);  // track 7, on nobody
    // Scoring everyone: track 6 is on person 2.
    const EvalReport all = evaluate(gt.samples, tr->samples, {});
    EXPECT_EQ(all.mot.matches, 2);
    EXPECT_EQ(all.seq.track_rows_on_excluded, 0);
  }
}

TEST(CsvIoTest, ReadsLabelAndDetectionFiles) {
  const auto legs = writeTemp("legs.csv",
                              "1669045981373979781,front_laser_link,-1.281016,1.595903\n"
                              "1669045981373979781,front_laser_link,-0.771621,1.774950\n");
  const auto l = readLabelsCsv(legs);
  ASSERT_EQ(l.samples.size(), 2u);
  EXPECT_EQ(l.samples[0].stamp_ns, 1669045981373979781LL);
  EXPECT_EQ(l.samples[0].tag, "front_laser_link");
  EXPECT_DOUBLE_EQ(l.samples[1].p.y_m, 1.774950);

  const auto person = writeTemp("p.csv", "scan_stamp_ns,person_id,x,y,bag_time_ns\n"
                                         "1400160223374193937,2,1.184665,0.209292,1400160093128571500\n");
  const auto pl = readLabelsCsv(person);
  ASSERT_EQ(pl.samples.size(), 1u);
  EXPECT_EQ(pl.samples[0].tag, "2");
  const auto bad = writeTemp("bad.csv", "1,a,0,0\nxx,a,0,0\n");
  EXPECT_NE(errorOf([&] { readLabelsCsv(bad); }).find(bad + ":2"), std::string::npos);

  const auto det = writeTemp("det.csv", "t,sensor,x,y,score\n1.5,front,0.5,0.25,0.9\n");
  const auto d = readDetectionsCsv(det);
  ASSERT_EQ(d.samples.size(), 1u);
  EXPECT_EQ(d.samples[0].sensor, "front");
  EXPECT_DOUBLE_EQ(d.samples[0].score, 0.9);
}

}  // namespace
}  // namespace laflector::eval
