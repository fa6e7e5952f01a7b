#include "site/site.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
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

/// A finite number (yaml-cpp reads `.nan`, `.inf` as doubles: a pose of NaN would give no tracks).
double finite(double v, const std::string& where, const std::string& key) {
  if (!std::isfinite(v)) throw ConfigError(where + ": key '" + key + "' must be a finite number, not " + std::to_string(v));
  return v;
}

Eigen::Vector2d readPoint(const YAML::Node& n, const std::string& where) {
  if (!n || !n.IsSequence() || n.size() != 2) throw ConfigError(where + ": expected a point [x, y]");
  Eigen::Vector2d p;
  try {
    p = {n[0].as<double>(), n[1].as<double>()};
  } catch (const YAML::Exception&) {
    throw ConfigError(where + ": point coordinates must be numbers");
  }
  if (!p.allFinite()) throw ConfigError(where + ": point coordinates must be finite numbers");
  return p;
}

/// `{x, y, yaw_deg}` or `{x, y, yaw}` (radians).
geometry::Pose2 readPose(StrictMap& p) {
  const double x = finite(p.get<double>("x"), p.where(), "x");
  const double y = finite(p.get<double>("y"), p.where(), "y");
  std::optional<double> yaw_deg = p.optional<double>("yaw_deg");
  std::optional<double> yaw_rad = p.optional<double>("yaw");
  if (yaw_deg && yaw_rad) throw ConfigError(p.where() + ": give yaw_deg or yaw, not both");
  if (yaw_deg) finite(*yaw_deg, p.where(), "yaw_deg");
  if (yaw_rad) finite(*yaw_rad, p.where(), "yaw");
  const double yaw = yaw_deg ? geometry::degToRad(*yaw_deg) : yaw_rad.value_or(0.0);
  p.finish();
  return geometry::Pose2(x, y, yaw);
}

PlatformConfig readPlatform(const YAML::Node& n, const std::string& where) {
  PlatformConfig pc;
  if (!n || n.IsNull()) return pc;  // `platform:` alone, as `platform: {}`
  if (!n.IsMap()) throw ConfigError(where + ": platform: must be a mapping (platform: {} for none of its keys)");
  StrictMap m(n, where + ": platform");
  pc.odometry = m.get<std::string>("odometry", "");
  pc.odom_frame = m.get<std::string>("odom_frame", "odom");
  pc.base_frame = m.get<std::string>("base_frame", "");
  if (pc.odom_frame.empty()) throw ConfigError(m.where() + ": key 'odom_frame' must not be empty");
  if (auto p = m.map("initial_pose")) pc.initial_pose = readPose(*p);
  const std::string em = m.get<std::string>("ego_motion", pc.odometry.empty() ? "parked" : "odometry");
  if (em == "parked") pc.ego_motion = EgoMotion::kParked;
  else if (em == "odometry") pc.ego_motion = EgoMotion::kOdometry;
  else if (em == "scan_matching") pc.ego_motion = EgoMotion::kScanMatching;
  else if (em == "map") pc.ego_motion = EgoMotion::kMap;
  else
    throw ConfigError(m.where() + ": ego_motion must be parked, odometry, scan_matching or map, not '" + em + "'");
  if (pc.ego_motion == EgoMotion::kOdometry && pc.odometry.empty())
    throw ConfigError(m.where() + ": ego_motion: odometry needs key 'odometry' (the odometry topic or channel)");
  m.finish();
  return pc;
}

SensorConfig readSensor(StrictMap m) {
  SensorConfig s;
  s.name = m.get<std::string>("name");
  if (!isValidSensorName(s.name)) {
    throw ConfigError(m.where() + ": sensor name '" + s.name + "' must match [a-z0-9_]+");
  }
  s.topic = m.get<std::string>("topic", "/" + s.name + "/scan");
  s.channel = m.get<std::string>("channel", "SCAN_" + s.name);
  if (auto p = m.map("pose")) s.pose = readPose(*p);
  const std::string mount = m.get<std::string>("mount", "leg");
  if (mount == "leg") {
    s.mount = MountHeight::kLeg;
  } else if (mount == "torso") {
    s.mount = MountHeight::kTorso;
  } else {
    throw ConfigError(m.where() + ": mount must be 'leg' or 'torso', not '" + mount + "'");
  }
  s.mount_height_m = finite(m.get<double>("mount_height_m", 0.0), m.where(), "mount_height_m");
  if (s.mount_height_m < 0) throw ConfigError(m.where() + ": key 'mount_height_m' must not be negative");
  if (s.topic.empty()) throw ConfigError(m.where() + ": key 'topic' must not be empty");
  if (s.channel.empty()) throw ConfigError(m.where() + ": key 'channel' must not be empty");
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
  site.reference = m.get<std::string>("reference", "");
  if (m.has("platform")) site.platform = readPlatform(m.node("platform"), where);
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

  // Unique keys: two sensors on one topic or channel would silently share (or steal) scans.
  auto unique = [&](const std::string& list, const std::string& key, auto value_of, std::size_t n) {
    std::map<std::string, std::size_t> first;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string v = value_of(i);
      auto [it, fresh] = first.emplace(v, i);
      if (!fresh) {
        throw ConfigError(where + ": " + list + "[" + std::to_string(i) + "]: key '" + key + "' ('" + v +
                          "') is used twice (also " + list + "[" + std::to_string(it->second) + "])");
      }
    }
  };
  const auto& ss = site.sensors;
  unique("sensors", "name", [&](std::size_t i) { return ss[i].name; }, ss.size());
  unique("sensors", "topic", [&](std::size_t i) { return stripSlash(ss[i].topic); }, ss.size());
  unique("sensors", "channel", [&](std::size_t i) { return ss[i].channel; }, ss.size());
  unique("zones", "name", [&](std::size_t i) { return site.zones[i].name; }, site.zones.size());
  unique("lines", "name", [&](std::size_t i) { return site.lines[i].name; }, site.lines.size());
  for (std::size_t i = 0; i < site.lines.size(); ++i) {
    if (site.lines[i].a == site.lines[i].b)
      throw ConfigError(where + ": lines[" + std::to_string(i) + "]: 'a' and 'b' are the same point");
  }
  return site;
}

}  // namespace

std::string egoMotionName(EgoMotion m) {
  switch (m) {
    case EgoMotion::kParked: return "parked";
    case EgoMotion::kOdometry: return "odometry";
    case EgoMotion::kScanMatching: return "scan_matching";
    case EgoMotion::kMap: return "map";
  }
  return "parked";
}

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
  if (!site.reference.empty()) o << "reference: " << site.reference << "\n";
  if (site.platform) {
    const PlatformConfig& pc = *site.platform;
    std::vector<std::string> kv;
    if (!pc.odometry.empty()) kv.push_back("odometry: " + pc.odometry);
    if (pc.odom_frame != "odom") kv.push_back("odom_frame: " + pc.odom_frame);
    if (!pc.base_frame.empty()) kv.push_back("base_frame: " + pc.base_frame);
    if (pc.ego_motion != (pc.odometry.empty() ? EgoMotion::kParked : EgoMotion::kOdometry))
      kv.push_back("ego_motion: " + egoMotionName(pc.ego_motion));
    if (pc.initial_pose) {
      std::ostringstream p;
      p << std::setprecision(10) << "initial_pose: {x: " << pc.initial_pose->x << ", y: " << pc.initial_pose->y
        << ", yaw_deg: " << geometry::radToDeg(pc.initial_pose->yaw) << "}";
      kv.push_back(p.str());
    }
    if (kv.empty()) o << "platform: {}\n";
    else {
      o << "platform:\n";
      for (const auto& line : kv) o << "  " << line << "\n";
    }
  }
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

std::string referenceDir(const Site& site) {
  namespace fs = std::filesystem;
  if (site.reference.empty()) return {};
  fs::path p(site.reference);
  if (p.is_relative() && !site.source_path.empty()) p = fs::path(site.source_path).parent_path() / p;
  return p.lexically_normal().string();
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
