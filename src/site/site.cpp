#include "site/site.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/strict_yaml.h"

namespace laflector::site {
namespace {

std::string stripSlash(const std::string& t) {
  std::size_t b = 0;
  while (b < t.size() && t[b] == '/') ++b;
  return t.substr(b);
}

Eigen::Vector2d readPoint(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != 2) throw ConfigError(where + ": expected a point [x, y]");
  try {
    return {n[0].as<double>(), n[1].as<double>()};
  } catch (const YAML::Exception&) {
    throw ConfigError(where + ": point coordinates must be numbers");
  }
}

SensorConfig readSensor(StrictMap m) {
  SensorConfig s;
  s.name = m.get<std::string>("name");
  if (!isValidSensorName(s.name)) {
    throw ConfigError(m.where() + ": sensor name '" + s.name + "' must match [a-z0-9_]+");
  }
  s.topic = m.get<std::string>("topic", "/" + s.name + "/scan");
  s.channel = m.get<std::string>("channel", "SCAN_" + s.name);
  if (auto p = m.map("pose")) {
    const double x = p->get<double>("x");
    const double y = p->get<double>("y");
    std::optional<double> yaw_deg = p->optional<double>("yaw_deg");
    std::optional<double> yaw_rad = p->optional<double>("yaw");
    if (yaw_deg && yaw_rad) throw ConfigError(p->where() + ": give yaw_deg or yaw, not both");
    const double yaw = yaw_deg ? geometry::degToRad(*yaw_deg) : yaw_rad.value_or(0.0);
    p->finish();
    s.pose = geometry::Pose2(x, y, yaw);
  }
  const std::string mount = m.get<std::string>("mount", "leg");
  if (mount == "leg") {
    s.mount = MountHeight::kLeg;
  } else if (mount == "torso") {
    s.mount = MountHeight::kTorso;
  } else {
    throw ConfigError(m.where() + ": mount must be 'leg' or 'torso', not '" + mount + "'");
  }
  s.mount_height_m = m.get<double>("mount_height_m", 0.0);
  s.driver_ini = m.get<std::string>("driver_ini", "");
  s.driver_section = m.get<std::string>("driver_section", "");
  m.finish();
  return s;
}

Site parseNode(const YAML::Node& root, const std::string& where) {
  StrictMap m(root, where);
  Site site;
  site.name = m.get<std::string>("name", std::filesystem::path(where).stem().string());
  site.map = m.get<std::string>("map", "");
  for (auto& sm : m.mapList("sensors")) site.sensors.push_back(readSensor(std::move(sm)));
  if (site.sensors.empty()) throw ConfigError(where + ": 'sensors' must list at least one sensor");
  for (auto& zm : m.mapList("zones")) {
    Zone z;
    z.name = zm.get<std::string>("name");
    const YAML::Node poly = zm.node("polygon");
    if (!poly || !poly.IsSequence() || poly.size() < 3) {
      throw ConfigError(zm.where() + ": 'polygon' must list at least 3 points [x, y]");
    }
    for (std::size_t i = 0; i < poly.size(); ++i) z.polygon.push_back(readPoint(poly[i], zm.where()));
    zm.finish();
    site.zones.push_back(std::move(z));
  }
  for (auto& lm : m.mapList("lines")) {
    CountingLine l;
    l.name = lm.get<std::string>("name");
    l.a = readPoint(lm.node("a"), lm.where() + ": a");
    l.b = readPoint(lm.node("b"), lm.where() + ": b");
    lm.finish();
    site.lines.push_back(std::move(l));
  }
  m.finish();

  std::set<std::string> names, channels;
  for (const auto& s : site.sensors) {
    if (!names.insert(s.name).second) throw ConfigError(where + ": sensor name '" + s.name + "' is used twice");
    if (!channels.insert(s.channel).second) throw ConfigError(where + ": channel '" + s.channel + "' is used twice");
  }
  return site;
}

}  // namespace

bool isValidSensorName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_')) {
      return false;
    }
  }
  return true;
}

std::string sensorNameFromTopic(const std::string& topic) {
  std::string out;
  for (char c : topic) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) {
      out += static_cast<char>(std::tolower(u));
    } else {
      out += '_';
    }
  }
  const auto b = out.find_first_not_of('_');
  if (b == std::string::npos) return "scan";
  const auto e = out.find_last_not_of('_');
  return out.substr(b, e - b + 1);
}

const SensorConfig* Site::findByName(const std::string& n) const {
  for (const auto& s : sensors) if (s.name == n) return &s;
  return nullptr;
}
const SensorConfig* Site::findByTopic(const std::string& topic) const {
  const std::string t = stripSlash(topic);
  for (const auto& s : sensors) if (stripSlash(s.topic) == t) return &s;
  return nullptr;
}
const SensorConfig* Site::findByChannel(const std::string& channel) const {
  for (const auto& s : sensors) if (s.channel == channel) return &s;
  return nullptr;
}
bool Site::allPosesKnown() const {
  for (const auto& s : sensors) if (!s.pose) return false;
  return true;
}

Site parseSite(const std::string& yaml_text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(where + ": not valid YAML: " + e.what());
  }
  return parseNode(root, where);
}

Site loadSite(const std::string& path) {
  Site s = parseNode(loadYamlFile(path), path);
  s.source_path = path;
  return s;
}

std::string siteToYaml(const Site& site) {
  std::ostringstream o;
  o << std::setprecision(10);
  o << "name: " << site.name << "\n";
  if (!site.map.empty()) o << "map: " << site.map << "\n";
  o << "sensors:\n";
  for (const auto& s : site.sensors) {
    o << "  - name: " << s.name << "\n";
    o << "    topic: " << s.topic << "\n";
    if (s.channel != "SCAN_" + s.name) o << "    channel: " << s.channel << "\n";
    if (s.pose) {
      o << "    pose: {x: " << s.pose->x << ", y: " << s.pose->y
        << ", yaw_deg: " << geometry::radToDeg(s.pose->yaw) << "}\n";
    }
    if (s.mount == MountHeight::kTorso) o << "    mount: torso\n";
    if (s.mount_height_m > 0) o << "    mount_height_m: " << s.mount_height_m << "\n";
    if (!s.driver_ini.empty()) o << "    driver_ini: " << s.driver_ini << "\n";
    if (!s.driver_section.empty()) o << "    driver_section: " << s.driver_section << "\n";
  }
  if (!site.zones.empty()) {
    o << "zones:\n";
    for (const auto& z : site.zones) {
      o << "  - name: " << z.name << "\n    polygon: [";
      for (std::size_t i = 0; i < z.polygon.size(); ++i) {
        o << (i ? ", " : "") << "[" << z.polygon[i].x() << ", " << z.polygon[i].y() << "]";
      }
      o << "]\n";
    }
  }
  if (!site.lines.empty()) {
    o << "lines:\n";
    for (const auto& l : site.lines) {
      o << "  - name: " << l.name << "\n    a: [" << l.a.x() << ", " << l.a.y() << "]\n    b: ["
        << l.b.x() << ", " << l.b.y() << "]\n";
    }
  }
  return o.str();
}

std::vector<geometry::Pose2> sensorPoses(const Site& site) {
  std::vector<geometry::Pose2> poses;
  poses.reserve(site.sensors.size());
  for (const auto& s : site.sensors) poses.push_back(s.poseOrIdentity());
  return poses;
}

void saveSite(const Site& site, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw Error(path + ": cannot write the site file");
  f << siteToYaml(site);
  if (!f) throw Error(path + ": write failed");
}

}  // namespace laflector::site
