#pragma once
/// @file The one rule every app uses to give a recording's scans to a site's sensors
/// (laflector-tracker, -view, -calibrate, -map, -import; new apps use it too).
///
///  1. A scan belongs to the site sensor whose `topic` is its topic (leading '/' optional),
///     else whose `name` is its sensor name (site::sensorNameFromTopic of the topic), else whose
///     `channel` is its topic (LCM logs: the topic is the channel).
///  2. A one-sensor site takes the recording's scan topic whatever it is called (outside tools
///     write minimal site files): when no topic of the recording matches the sensor by rule 1, the
///     topic with the most messages (the first listed on a tie), named in note() when there are
///     several. Scans of the other topics are not the sensor's.
///  3. `--topic T` (SourceOptions::topics, passed as `selected`) narrows the recording to those
///     topics first: a one-sensor site with `--topic T` takes T.

#include <string>
#include <vector>

#include "sensors/scan_source.h"
#include "site/site.h"

namespace laflector::sensors {

/// Rule 1 alone: the index of the site sensor of (topic, sensor name), -1 when none.
int matchSiteSensor(const site::Site& site, const std::string& topic, const std::string& sensor_name);

class SiteResolver {
 public:
  /// `topics`: the recording's scan topics (ScanSource::topics(); may be empty when not known
  /// before reading, e.g. live sources: then the first scan decides: when rule 1 does not give it
  /// to the sensor, rule 2 takes its topic).
  SiteResolver(const site::Site& site, const std::vector<TopicInfo>& topics,
               const std::vector<std::string>& selected = {});
  SiteResolver(const site::Site& site, const ScanSource& source, const std::vector<std::string>& selected = {})
      : SiteResolver(site, source.topics(), selected) {}

  /// The site sensor (index into site.sensors) this scan belongs to, -1 when none.
  int sensorFor(const Scan& scan);
  /// The topic a one-sensor site took by rule 2 (empty when rule 1 matched or nothing yet).
  const std::string& aliasTopic() const { return alias_; }
  /// What rule 2 chose among several topics ("sensor 'a' takes topic /x (of 3 scan topics)"), or "".
  const std::string& note() const { return note_; }
  /// "/a (120 scans), /b (7 scans)" or "none": for messages about scans that matched nothing.
  std::string describeTopics() const;

 private:
  const site::Site& site_;
  std::vector<TopicInfo> topics_;
  bool single_ = false;
  bool decided_ = false;  ///< rule 2's topic is known (from topics_, or the first unmatched scan)
  std::string alias_;
  std::string note_;
};

}  // namespace laflector::sensors
