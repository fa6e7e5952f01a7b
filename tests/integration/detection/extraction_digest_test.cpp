// The per-sensor extraction (background classification and online learning,
// clustering, leg pairing) gives bit for bit the output it gave before it was
// made faster: a digest of everything it yields per scan (beam states, moving
// beams, clusters, detections, absorbed-shape detections) and of the learnt
// background model at the end, on real recordings and a simulated scene.
// The expected digests were recorded with the code before the speed work
// (issue 16 part 3); a change that moves any bit of the output changes them.
// If an intended change of the extraction moves them, record the new values
// and say in the commit which figures moved.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <map>

#include "detection/detection_pipeline.h"
#include "sensors/scan_source.h"
#include "sim/simulate.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

/// FNV-1a over the bytes of every value added.
struct Digest {
  uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
  template <typename T>
  void add(const T& v) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>);
    bytes(&v, sizeof v);
  }
  void add(const Eigen::Vector2d& v) { add(v.x()), add(v.y()); }
  void add(const Eigen::Matrix2d& m) { add(m(0, 0)), add(m(0, 1)), add(m(1, 0)), add(m(1, 1)); }
  void add(const detection::Detection& d) {
    add(d.position_m), add(d.covariance), add(d.width_m), add(d.npoints), add(d.likelihood), add(d.off_reference);
  }
};

void addScanOutput(Digest& g, const detection::DetectionPipeline& p, const detection::SensorDetections& out) {
  g.add(out.stamp_ns), g.add(out.seq);
  g.add(p.beamStates().size());
  for (mapping::BeamState s : p.beamStates()) g.add(s);
  g.add(p.movingBeams().size());
  for (int b : p.movingBeams()) g.add(b);
  g.add(p.clusters().size());
  for (const detection::Cluster& c : p.clusters()) {
    for (int b : c.beams) g.add(b);
    for (const Eigen::Vector2d& q : c.points) g.add(q);
    g.add(c.centroid), g.add(c.covariance), g.add(c.width_m), g.add(c.extent_m), g.add(c.depth_m), g.add(c.range_m);
  }
  g.add(out.detections.size());
  for (const detection::Detection& d : out.detections) g.add(d);
  g.add(p.absorbedDetections().size());
  for (const detection::Detection& d : p.absorbedDetections()) g.add(d);
}

void addModel(Digest& g, const mapping::BackgroundModel& m) {
  g.add(m.beams()), g.add(m.scansLearnt()), g.add(m.learntSeconds());
  for (std::size_t i = 0; i < m.beams(); ++i) {
    g.add(m.modes(i).size());
    for (const mapping::RangeMode& r : m.modes(i)) {
      g.add(r.range_m), g.add(r.sigma_m), g.add(r.presence), g.add(r.seen_s), g.add(r.miss_s), g.add(r.flips),
          g.add(r.background);
    }
    g.add(m.nearestBackground(i));
  }
}

struct Result {
  uint64_t digest = 0;
  int64_t scans = 0, detections = 0;
};

/// One pipeline per sensor name, every scan in order, learning online
/// (the tracker's default); `absorbed` also looks for absorbed shapes.
/// With `reference`: every pipeline compares with it too (one sensor only).
Result run(const std::vector<sensors::Scan>& scans, bool absorbed,
           std::shared_ptr<const mapping::BackgroundModel> reference = nullptr) {
  detection::DetectorOptions o;
  o.absorbed_shape = absorbed;
  std::map<std::string, detection::DetectionPipeline> pipes;
  Digest g;
  Result r;
  for (const sensors::Scan& s : scans) {
    auto it = pipes.find(s.sensor);
    if (it == pipes.end()) {
      it = pipes.emplace(s.sensor, detection::DetectionPipeline(s.sensor, site::MountHeight::kLeg, o)).first;
      if (reference) it->second.setReference(reference);
    }
    const detection::SensorDetections out = it->second.process(s);
    addScanOutput(g, it->second, out);
    ++r.scans;
    r.detections += static_cast<int64_t>(out.detections.size());
  }
  for (const auto& [name, p] : pipes) addModel(g, *p.background());
  r.digest = g.h;
  return r;
}

std::vector<sensors::Scan> readAll(const std::string& path) {
  sensors::SourceOptions o;
  o.quiet = true;
  return sensors::readAllScans(path, o);
}

struct Expected {
  uint64_t digest;
  int64_t scans, detections;
};

void expectDigest(const std::string& what, const Result& r, const Expected& want) {
  std::printf("%s: %" PRId64 " scans, %" PRId64 " detections, digest %016" PRIx64 "\n", what.c_str(), r.scans,
              r.detections, r.digest);
  EXPECT_EQ(r.scans, want.scans) << what;
  EXPECT_EQ(r.detections, want.detections) << what;
  EXPECT_EQ(r.digest, want.digest) << what << ": the extraction's output changed";
}

TEST(ExtractionDigest, StationaryPopulated768Beams) {
  const std::pair<const char*, Expected> cases[] = {
      {"ros1/stationary_populated_1.bag", {0x61623284f836397eULL, 400, 628}},
      {"ros1/stationary_populated_2.bag", {0x3ea253b7a1bf5728ULL, 243, 306}},
      {"ros1/stationary_populated_3.bag", {0xcf15bb4da183fc31ULL, 345, 1136}},
  };
  for (const auto& [file, want] : cases) {
    LAFLECTOR_REQUIRE_DATA(path, file);
    const auto scans = readAll(path);
    ASSERT_FALSE(scans.empty());
    EXPECT_EQ(scans.front().size(), 768u) << file;
    expectDigest(file, run(scans, false), want);
  }
}

TEST(ExtractionDigest, WithEmptySiteReference) {
  // A reference made the way laflector-map --reference makes one (steady
  // surfaces of the scans learnt promoted), here from the first 60 scans.
  LAFLECTOR_REQUIRE_DATA(path, "ros1/stationary_populated_1.bag");
  const auto scans = readAll(path);
  ASSERT_GT(scans.size(), 60u);
  auto ref = std::make_shared<mapping::BackgroundModel>();
  for (std::size_t k = 0; k < 60; ++k) ref->update(scans[k]);
  EXPECT_GT(ref->promoteSteady(), 0);
  expectDigest("stationary_populated_1.bag (reference)", run(scans, false, ref), {0xe0064e37e03a53ccULL, 400, 684});
}

TEST(ExtractionDigest, TwoLasersNegativeIncrementWithAbsorbedShapes) {
  LAFLECTOR_REQUIRE_DATA(path, "ros1/two_lasers_walkers.bag");
  const auto scans = readAll(path);
  expectDigest("two_lasers_walkers.bag", run(scans, false), {0x4ca9722c5f5c31f2ULL, 1474, 1797});
  expectDigest("two_lasers_walkers.bag (absorbed shapes)", run(scans, true), {0x979a63d97a5909d9ULL, 1474, 1797});
}

TEST(ExtractionDigest, SimulatedCrowd) {
  const sim::SimOutput out = sim::simulate(sim::makeScenario("crowd", 1));
  expectDigest("sim crowd run 1", run(out.scans, false), {0xd01bced3a0e02a7bULL, 4800, 32072});
}

}  // namespace
}  // namespace laflector
