// The fixed train/test split of the labelled real recordings.
#include <gtest/gtest.h>

#include "common/error.h"
#include "eval/csv_io.h"
#include "eval/held_apart_split.h"
#include "testing/test_util.h"

namespace laflector::eval {
namespace {

TEST(HeldApartSplit, TimeSpanAndScanCountRules) {
  // Span 0..100 ns, 60 %: boundary 60; stamps at 60 and later are test.
  EXPECT_EQ(testStartNs({100, 0, 10, 50, 59, 60, 61}, SplitBy::kTimeSpan, 0.6), 60);
  // Count: 6 distinct stamps (a repeat ignored), 50 % -> the 4th stamp starts the test part.
  EXPECT_EQ(testStartNs({5, 1, 2, 2, 3, 100, 200}, SplitBy::kScanCount, 0.5), 5);
  EXPECT_EQ(splitPartOf(4, 5), SplitPart::kTrain);
  EXPECT_EQ(splitPartOf(5, 5), SplitPart::kTest);
  EXPECT_THROW(testStartNs({}, SplitBy::kTimeSpan, 0.5), InputError);
  EXPECT_EQ(parseSplitSelection("test"), SplitSelection::kTest);
  EXPECT_THROW(parseSplitSelection("val"), ConfigError);
}

TEST(HeldApartSplit, KnownLabelFiles) {
  const auto* legs = heldApartSplitFor("/some/where/two_lasers_walkers_back_legs.csv");
  ASSERT_NE(legs, nullptr);
  EXPECT_EQ(legs->by, SplitBy::kTimeSpan);
  EXPECT_DOUBLE_EQ(legs->train_fraction, 0.6);
  const auto* outdoor = heldApartSplitFor("person_following_outdoor_gt.csv");
  ASSERT_NE(outdoor, nullptr);
  EXPECT_EQ(outdoor->by, SplitBy::kScanCount);
  EXPECT_EQ(outdoor->recording, "ros1/person_following_outdoor.bag.zip");
  EXPECT_EQ(heldApartSplitFor("counting_unique_people.csv"), nullptr);
}

TEST(HeldApartSplit, RealLabelBoundaries) {
  LAFLECTOR_REQUIRE_DATA(front, "labels/two_lasers_walkers_front_legs.csv");
  LAFLECTOR_REQUIRE_DATA(back, "labels/two_lasers_walkers_back_legs.csv");
  LAFLECTOR_REQUIRE_DATA(outdoor, "labels/person_following_outdoor_gt.csv");
  for (const auto& [path, frames_train, frames_test] : std::vector<std::tuple<std::string, int, int>>{
           {front, 259, 236}, {back, 382, 220}, {outdoor, 3089, 3090}}) {
    const auto labels = readLabelsCsv(path);
    std::vector<int64_t> stamps;
    for (const auto& l : labels.samples) stamps.push_back(l.stamp_ns);
    const auto* split = heldApartSplitFor(path);
    ASSERT_NE(split, nullptr);
    const int64_t start = testStartNs(stamps, split->by, split->train_fraction);
    std::sort(stamps.begin(), stamps.end());
    stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
    int train = 0, test = 0;
    for (int64_t s : stamps) (splitPartOf(s, start) == SplitPart::kTrain ? train : test)++;
    std::printf("%s: test from %lld ns, %d train / %d test label frames\n", path.c_str(),
                static_cast<long long>(start), train, test);
    EXPECT_EQ(train, frames_train) << path;
    EXPECT_EQ(test, frames_test) << path;
  }
}

}  // namespace
}  // namespace laflector::eval
