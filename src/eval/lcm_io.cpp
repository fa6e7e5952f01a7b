#include "eval/lcm_io.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <lcm/lcm-cpp.hpp>

#include "common/error.h"
#include "laflector_lcm/ground_truth_t.hpp"
#include "laflector_lcm/tracks_t.hpp"

namespace laflector::eval {

bool isLcmLog(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char b[4] = {0, 0, 0, 0};
  if (!f.read(reinterpret_cast<char*>(b), 4)) return false;
  return b[0] == 0xED && b[1] == 0xA1 && b[2] == 0xDA && b[3] == 0x01;
}

std::set<int> parseTrackStates(const std::string& list) {
  std::set<int> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "tentative" || item == "0") out.insert(0);
    else if (item == "confirmed" || item == "1") out.insert(1);
    else if (item == "coasting" || item == "2") out.insert(2);
    else if (item == "deleted" || item == "3") out.insert(3);
    else if (item == "occluded" || item == "4") out.insert(4);
    else if (item == "all") out.insert({0, 1, 2, 3, 4});
    else
      throw ConfigError("track states: unknown state '" + item +
                        "' (expected tentative, confirmed, coasting, deleted, occluded, all)");
  }
  if (out.empty()) throw ConfigError("track states: empty list");
  return out;
}

ReadResult<TrackSample> readTracksLcmLog(const std::string& path, const LcmTracksOptions& options) {
  if (!isLcmLog(path)) throw InputError(path + ": not an LCM log (no event magic at the start)");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path + ": cannot open the LCM log");
  ReadResult<TrackSample> r{{}, SkipCounter(path + " " + options.channel)};
  int64_t messages = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel != options.channel) continue;
    laflector_lcm::tracks_t msg;
    msg.ntracks = 0;
    if (msg.decode(ev->data, 0, ev->datalen) < 0) {
      r.skips.skip("undecodable tracks_t", "event " + std::to_string(ev->eventnum));
      continue;
    }
    ++messages;
    const double t = static_cast<double>(msg.utime) * 1e-6;
    for (const auto& tr : msg.tracks) {
      if (!options.states.count(tr.state)) continue;
      if (!std::isfinite(tr.x) || !std::isfinite(tr.y)) {
        r.skips.skip("non-finite position", "event " + std::to_string(ev->eventnum));
        continue;
      }
      TrackSample s;
      s.t_s = t;
      s.track_id = std::to_string(tr.id);
      s.p = {tr.x, tr.y};
      s.vx_mps = tr.vx;
      s.vy_mps = tr.vy;
      r.samples.push_back(std::move(s));
    }
  }
  if (messages == 0) throw InputError(path + ": no decodable message on channel " + options.channel);
  return r;
}

ReadResult<GtSample> readGroundTruthLcmLog(const std::string& path, const std::string& channel) {
  if (!isLcmLog(path)) throw InputError(path + ": not an LCM log (no event magic at the start)");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path + ": cannot open the LCM log");
  ReadResult<GtSample> r{{}, SkipCounter(path + " " + channel)};
  int64_t messages = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel != channel) continue;
    laflector_lcm::ground_truth_t msg;
    msg.npeople = 0;
    if (msg.decode(ev->data, 0, ev->datalen) < 0) {
      r.skips.skip("undecodable ground_truth_t", "event " + std::to_string(ev->eventnum));
      continue;
    }
    ++messages;
    const double t = static_cast<double>(msg.utime) * 1e-6;
    for (int i = 0; i < msg.npeople; ++i) {
      if (!std::isfinite(msg.x[i]) || !std::isfinite(msg.y[i])) {
        r.skips.skip("non-finite position", "event " + std::to_string(ev->eventnum));
        continue;
      }
      GtSample s{t, std::to_string(msg.person_id[i]), {msg.x[i], msg.y[i]}};
      s.in_scan_plane = msg.visible_plane[i] != 0;
      r.samples.push_back(std::move(s));
    }
  }
  if (messages == 0) throw InputError(path + ": no decodable message on channel " + channel);
  return r;
}

}  // namespace laflector::eval
