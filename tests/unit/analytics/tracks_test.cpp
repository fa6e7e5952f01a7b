#include "analytics/tracks.h"

#include <gtest/gtest.h>

#include <sstream>

#include "common/error.h"

namespace laflector::analytics {
namespace {

TEST(TracksCsvTest, ReadsColumnsByNameInAnyOrderWithExtraColumns) {
  std::istringstream in(
      "x,y,track_id,t,state,vx,vy,extra\n"
      "1.0,2.0,7,0.2,1,0.5,0,a\n"
      "0.5,2.0,7,0.1,1,0.5,0,b\n"
      "3,4,2,0.1,1,0,-1,c\n");
  SkipCounter skips;
  const TrackSet s = parseTracksCsv(in, "mem.csv", &skips);
  ASSERT_EQ(s.tracks.size(), 2u);
  EXPECT_EQ(s.tracks[0].id, 2);
  EXPECT_EQ(s.tracks[1].id, 7);
  ASSERT_EQ(s.tracks[1].samples.size(), 2u);
  // Sorted by time although the rows were not.
  EXPECT_DOUBLE_EQ(s.tracks[1].samples[0].t_s, 0.1);
  EXPECT_DOUBLE_EQ(s.tracks[1].samples[0].x_m, 0.5);
  EXPECT_DOUBLE_EQ(s.tracks[0].samples[0].vy_mps, -1.0);
  EXPECT_TRUE(s.has_velocity);
  EXPECT_EQ(skips.total(), 0);
  EXPECT_EQ(s.sampleCount(), 3u);
  EXPECT_DOUBLE_EQ(s.firstTime(), 0.1);
  EXPECT_DOUBLE_EQ(s.lastTime(), 0.2);
}

// laflector-tracker's state column: occluded rows are people (hidden, at the
// predicted position), coasting rows (--csv-coasting: unseen in clear view) are nobody.
TEST(TracksCsvTest, OccludedRowsArePeopleCoastingRowsAreNot) {
  std::istringstream in(
      "t,track_id,x,y,vx,vy,state,sigma_x_m\n"
      "0.1,4,1,1,0,0,confirmed,0.05\n"
      "0.2,4,1.1,1,0,0,occluded,0.07\n"
      "0.3,4,1.2,1,0,0,coasting,0.09\n"
      "0.1,5,3,3,0,0,tentative,0.2\n");
  SkipCounter skips;
  const TrackSet s = parseTracksCsv(in, "states.csv", &skips);
  ASSERT_EQ(s.tracks.size(), 1u);
  ASSERT_EQ(s.tracks[0].samples.size(), 2u);
  EXPECT_FALSE(s.tracks[0].samples[0].occluded);
  EXPECT_TRUE(s.tracks[0].samples[1].occluded);
  EXPECT_EQ(skips.total(), 0);
}

TEST(TracksCsvTest, GroundTruthAndHeaderlessFiles) {
  std::istringstream gt("t,person_id,x,y\n0,1,0,0\n1,1,1,0\n");
  const TrackSet g = parseTracksCsv(gt, "gt.csv");
  EXPECT_EQ(g.id_column, "person_id");
  EXPECT_FALSE(g.has_velocity);
  ASSERT_EQ(g.tracks.size(), 1u);
  EXPECT_DOUBLE_EQ(g.tracks[0].samples[1].x_m, 1.0);

  std::istringstream bare("0.0,3,1.5,2.5,0.1,0.2\n0.1,3,1.6,2.5,0.1,0.2\n");
  const TrackSet b = parseTracksCsv(bare, "bare.csv");
  ASSERT_EQ(b.tracks.size(), 1u);
  EXPECT_EQ(b.tracks[0].id, 3);
  EXPECT_DOUBLE_EQ(b.tracks[0].samples[1].x_m, 1.6);
  EXPECT_DOUBLE_EQ(b.tracks[0].samples[1].vy_mps, 0.2);
}

TEST(TracksCsvTest, BadRowsAndDuplicatesAreCountedNotFatal) {
  std::istringstream in(
      "t,track_id,x,y,vx,vy\n"
      "0.0,1,0,0,0,0\n"
      "0.1,1,nan,0,0,0\n"     // non-finite
      "0.2,1,0.2\n"           // truncated
      "abc,1,0,0,0,0\n"       // not a number
      "0.0,1,5,5,0,0\n"       // duplicate time: first kept
      "0.3,1,0.3,0,0,0\n");
  SkipCounter skips("mem.csv");
  skips.setQuiet(true);
  const TrackSet s = parseTracksCsv(in, "mem.csv", &skips);
  EXPECT_EQ(skips.count("bad row"), 3);
  EXPECT_EQ(skips.count("duplicate time"), 1);
  ASSERT_EQ(s.tracks.size(), 1u);
  ASSERT_EQ(s.tracks[0].samples.size(), 2u);
  EXPECT_DOUBLE_EQ(s.tracks[0].samples[0].x_m, 0.0);
  EXPECT_DOUBLE_EQ(s.tracks[0].samples[1].t_s, 0.3);
}

TEST(TracksCsvTest, MissingColumnOrFileNamesIt) {
  std::istringstream in("t,x,y\n0,1,2\n");
  try {
    parseTracksCsv(in, "noid.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("noid.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("track_id"), std::string::npos);
  }
  EXPECT_THROW(loadTracksCsv("/nonexistent/tracks.csv"), InputError);
}

}  // namespace
}  // namespace laflector::analytics
