#include "sensors/site_resolver.h"

#include <algorithm>

#include "sensors/scan_hygiene.h"

namespace laflector::sensors {
namespace {

bool isSelected(const std::vector<std::string>& selected, const std::string& topic) {
  if (selected.empty()) return true;
  for (const auto& s : selected)
    if (normalizeTopic(s) == normalizeTopic(topic)) return true;  // as SourceOptions::topics selects
  return false;
}

}  // namespace

int matchSiteSensor(const site::Site& site, const std::string& topic, const std::string& sensor_name) {
  auto index = [&](const site::SensorConfig* s) { return static_cast<int>(s - site.sensors.data()); };
  if (!topic.empty())
    if (const auto* s = site.findByTopic(topic)) return index(s);
  if (!sensor_name.empty())
    if (const auto* s = site.findByName(sensor_name)) return index(s);
  if (!topic.empty())
    if (const auto* s = site.findByChannel(topic)) return index(s);
  return -1;
}

SiteResolver::SiteResolver(const site::Site& site, const std::vector<TopicInfo>& topics,
                           const std::vector<std::string>& selected)
    : site_(site), single_(site.sensors.size() == 1) {
  for (const auto& t : topics)
    if (isSelected(selected, t.topic)) topics_.push_back(t);
  if (!single_ || topics_.empty()) return;
  decided_ = true;
  for (const auto& t : topics_)
    if (matchSiteSensor(site_, t.topic, site::sensorNameFromTopic(t.topic)) == 0) return;  // rule 1 feeds it
  const auto best = std::max_element(topics_.begin(), topics_.end(),
                                     [](const TopicInfo& a, const TopicInfo& b) { return a.messages < b.messages; });
  alias_ = best->topic;
  if (topics_.size() > 1)
    note_ = "sensor '" + site_.sensors[0].name + "' takes topic " + alias_ + " (of " + std::to_string(topics_.size()) +
            " scan topics)";
}

int SiteResolver::sensorFor(const Scan& scan) {
  const int k = matchSiteSensor(site_, scan.topic, scan.sensor);
  if (!single_) return k;
  if (!decided_) {  // topics unknown before reading: the first scan decides
    decided_ = true;
    if (k < 0) alias_ = scan.topic;
  }
  if (k >= 0) return k;
  return !alias_.empty() && scan.topic == alias_ ? 0 : -1;
}

std::string SiteResolver::describeTopics() const {
  std::string out;
  for (const auto& t : topics_) {
    out += (out.empty() ? "" : ", ") + t.topic;
    if (t.messages >= 0) out += " (" + std::to_string(t.messages) + " scans)";
  }
  return out.empty() ? "none" : out;
}

}  // namespace laflector::sensors
