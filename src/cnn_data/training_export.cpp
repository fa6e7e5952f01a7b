#include "cnn_data/training_export.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "cnn_data/labelled_data.h"
#include "common/error.h"
#include "detection/cnn_detector.h"
#include "detection/clustering.h"
#include "detection/occupancy_image.h"
#include "geometry/pose2.h"
#include "sim/scenario.h"
#include "sim/simulate.h"

namespace laflector::cnn_data {

namespace {

class Writer {
 public:
  Writer(const std::string& dir, const detection::OccupancyImageOptions& image) : dir_(dir) {
    std::filesystem::create_directories(dir);
    inputs_.open(dir + "/inputs.bits", std::ios::binary);
    targets_.open(dir + "/targets.bits", std::ios::binary);
    index_.open(dir + "/index.csv");
    if (!inputs_ || !targets_ || !index_) throw InputError("cnn training data: cannot write into '" + dir + "'");
    index_ << "i,source,sensor,stamp_ns,split,legs,window\n";
    std::ofstream(dir + "/size.txt") << image.height_px << " " << image.width_px << " " << image.resolution_m << "\n";
  }
  void add(const cv::Mat& input, const cv::Mat& target, const std::string& source, const std::string& sensor,
           int64_t stamp_ns, bool train, std::size_t legs, const detection::ImageGeometry& g) {
    pack(input, inputs_);
    pack(target, targets_);
    const bool forward = g.x0_m > -0.25 * g.width_px * g.resolution_m;
    index_ << n_ << "," << source << "," << sensor << "," << stamp_ns << "," << (train ? "train" : "test") << ","
           << legs << "," << (forward ? "forward" : "centred") << "\n";
    ++n_;
    ++counts_[source + (train ? " train" : " test")];
    train ? ++train_ : ++test_;
  }
  void close() {
    inputs_.close(), targets_.close(), index_.close();
    if (!inputs_ || !targets_ || !index_) throw InputError("cnn training data: write error in '" + dir_ + "'");
  }
  int64_t n_ = 0, train_ = 0, test_ = 0;
  std::map<std::string, int64_t> counts_;

 private:
  static void pack(const cv::Mat& img, std::ofstream& out) {
    std::vector<uint8_t> bytes((img.total() + 7) / 8, 0);
    std::size_t k = 0;
    for (int r = 0; r < img.rows; ++r) {
      const uint8_t* p = img.ptr<uint8_t>(r);
      for (int c = 0; c < img.cols; ++c, ++k) {
        if (p[c]) bytes[k / 8] |= static_cast<uint8_t>(0x80u >> (k % 8));
      }
    }
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  std::string dir_;
  std::ofstream inputs_, targets_, index_;
};

void exportRecording(const LabelledRecording& rec, const ExportOptions& o, Writer& w, ExportSummary& sum) {
  const auto scans = readScans(rec.recording);
  for (const auto& s : scans) {
    const auto* labels = rec.labelsOf(s);
    if (!labels) continue;
    const auto clusters = detection::clusterAllReturns(s);
    std::vector<Eigen::Vector2d> legs;
    if (rec.person_labels) {
      for (const auto& person : *labels) {
        for (const auto& c : clusters) {
          if ((c.centroid - person).norm() > o.person_leg_search_m) continue;
          const double r = c.centroid.norm();
          legs.push_back(r > 1e-9 ? Eigen::Vector2d(c.centroid * ((r + o.leg_center_offset_m) / r)) : c.centroid);
        }
      }
      if (legs.empty()) {
        ++sum.skipped_no_legs;
        continue;
      }
    } else {
      legs = *labels;
    }
    detection::DetectorContext ctx;
    ctx.scan = &s;
    detection::ImageGeometry g;
    const cv::Mat input = detection::cnnInputImage(clusters, ctx, o.cnn, g);
    const cv::Mat target = detection::renderDiscs(legs, o.leg_radius_m, g);
    w.add(input, target, rec.name, s.sensor, s.header_stamp_ns, rec.isTrain(s), legs.size(), g);
  }
}

void exportSim(const ExportOptions& o, Writer& w) {
  for (const std::string& name : o.sim_scenarios) {
    for (int run = 1; run <= o.sim_runs; ++run) {
      const sim::Scenario sc = sim::makeScenario(name, run, 7);
      const sim::SimOutput out = sim::simulate(sc);
      std::map<std::string, std::size_t> sensor_index;
      for (std::size_t k = 0; k < sc.sensors.size(); ++k) sensor_index[sc.sensors[k].name] = k;
      std::map<std::string, int> seen;
      for (const auto& s : out.scans) {
        const auto si = sensor_index.find(s.sensor);
        if (si == sensor_index.end() || sc.sensors[si->second].isTorso()) continue;
        if (seen[s.sensor]++ % o.sim_stride != 0) continue;
        const geometry::Pose2 T_sensor_site = sc.sensors[si->second].pose.inverse();
        const double t_s = static_cast<double>(s.record_stamp_ns - sc.epoch_ns) * 1e-9;
        const auto points = sensors::returnPoints(s);
        std::vector<Eigen::Vector2d> legs;
        for (const auto& person : sc.people) {
          const sim::BodyParts b = person.at(t_s);
          if (!b.present || b.sitting) continue;
          for (const auto& leg : b.legs) {
            const Eigen::Vector2d c = T_sensor_site * leg.center;
            bool hit = false;
            for (const auto& p : points) hit = hit || (p - c).norm() <= leg.radius_m + 0.03;
            if (hit) legs.push_back(c);
          }
        }
        detection::DetectorContext ctx;
        ctx.scan = &s;
        detection::ImageGeometry g;
        const cv::Mat input = detection::cnnInputImage(detection::clusterAllReturns(s), ctx, o.cnn, g);
        const cv::Mat target = detection::renderDiscs(legs, o.leg_radius_m, g);
        w.add(input, target, "sim_" + name, s.sensor, s.stamp_ns, true, legs.size(), g);
      }
    }
  }
}

}  // namespace

ExportSummary exportTrainingData(const ExportOptions& o) {
  o.cnn.validate("ExportOptions: cnn");
  if (o.sim_stride < 1 || o.sim_runs < 0) throw ConfigError("ExportOptions: sim_stride must be >= 1, sim_runs >= 0");
  Writer w(o.out_dir, o.cnn.image);
  ExportSummary sum;
  for (const auto& rec : {twoLasersWalkers(o.data_dir), personFollowingOutdoor(o.data_dir)}) {
    if (!o.quiet) std::cerr << "cnn data: " << rec.recording << "\n";
    exportRecording(rec, o, w, sum);
  }
  if (!o.quiet && !o.sim_scenarios.empty()) std::cerr << "cnn data: simulated scenes\n";
  exportSim(o, w);
  w.close();
  sum.images = w.n_;
  sum.train = w.train_;
  sum.test = w.test_;
  std::ostringstream text;
  for (const auto& [k, n] : w.counts_) text << k << ": " << n << " images\n";
  text << "total " << sum.images << " (" << sum.train << " train, " << sum.test << " test); " << sum.skipped_no_legs
       << " person labels without a cluster skipped\n";
  sum.text = text.str();
  std::ofstream(o.out_dir + "/listing.txt") << sum.text;
  return sum;
}

}  // namespace laflector::cnn_data
