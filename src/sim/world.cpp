#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "common/data_path.h"
#include "common/error.h"
#include "common/strict_yaml.h"
#include "geometry/polygon.h"
#include "geometry/pose2.h"
#include "sim/rng.h"

namespace laflector::sim {
namespace {

std::vector<Eigen::Vector2d> boxCorners(const Eigen::Vector2d& c, const Eigen::Vector2d& size, double yaw) {
  const geometry::Pose2 T(c.x(), c.y(), yaw);
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  return {T * Eigen::Vector2d(-hx, -hy), T * Eigen::Vector2d(hx, -hy), T * Eigen::Vector2d(hx, hy),
          T * Eigen::Vector2d(-hx, hy)};
}

std::vector<Segment> closedSegments(const std::vector<Eigen::Vector2d>& p) {
  std::vector<Segment> s;
  for (std::size_t i = 0; i < p.size(); ++i) s.push_back({p[i], p[(i + 1) % p.size()]});
  return s;
}

double pointSegmentDistance(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d ab = s.b - s.a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 0 ? (p - s.a).dot(ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (s.a + t * ab - p).norm();
}

Eigen::Vector2d readPoint(const YAML::Node& n, const std::string& where) {
  if (!n || !n.IsSequence() || n.size() != 2) throw ConfigError(where + ": expected a point [x, y]");
  try {
    return {n[0].as<double>(), n[1].as<double>()};
  } catch (const YAML::Exception&) {
    throw ConfigError(where + ": point coordinates must be numbers");
  }
}

std::vector<Eigen::Vector2d> readPoints(const YAML::Node& n, const std::string& where, std::size_t min_n) {
  if (!n || !n.IsSequence() || n.size() < min_n) {
    throw ConfigError(where + ": expected a list of at least " + std::to_string(min_n) + " points [x, y]");
  }
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(readPoint(n[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

double positive(StrictMap& m, const std::string& key) {
  const double v = m.get<double>(key);
  if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(m.where() + ": '" + key + "' must be > 0");
  return v;
}

Obstacle readObstacle(StrictMap m) {
  Obstacle o;
  o.name = m.get<std::string>("name");
  o.height_m = m.get<double>("height_m", 1.0);
  if (!(o.height_m > 0.0)) throw ConfigError(m.where() + ": 'height_m' must be > 0");
  int kinds = 0;
  if (auto c = m.map("circle")) {
    ++kinds;
    o.kind = Obstacle::Kind::kCircle;
    o.center = readPoint(c->node("center"), c->where() + ": center");
    o.radius_m = positive(*c, "radius");
    c->finish();
  }
  if (auto b = m.map("box")) {
    ++kinds;
    o.kind = Obstacle::Kind::kBox;
    o.center = readPoint(b->node("center"), b->where() + ": center");
    o.size_m = readPoint(b->node("size"), b->where() + ": size");
    o.yaw_rad = geometry::degToRad(b->get<double>("yaw_deg", 0.0));
    b->finish();
  }
  if (auto t = m.map("table")) {
    ++kinds;
    o.kind = Obstacle::Kind::kTable;
    o.center = readPoint(t->node("center"), t->where() + ": center");
    o.size_m = readPoint(t->node("size"), t->where() + ": size");
    o.yaw_rad = geometry::degToRad(t->get<double>("yaw_deg", 0.0));
    o.leg_radius_m = t->get<double>("leg_radius", 0.025);
    t->finish();
  }
  if (m.has("polygon")) {
    ++kinds;
    o.kind = Obstacle::Kind::kPolygon;
    o.polygon = readPoints(m.node("polygon"), m.where() + ": polygon", 3);
  }
  if (kinds != 1) throw ConfigError(m.where() + ": give exactly one of circle, box, table, polygon");
  if ((o.kind == Obstacle::Kind::kBox || o.kind == Obstacle::Kind::kTable) &&
      !(o.size_m.x() > 0 && o.size_m.y() > 0)) {
    throw ConfigError(m.where() + ": size must be positive");
  }
  m.finish();
  return o;
}

World parseNode(const YAML::Node& root, const std::string& where) {
  if (!root || !root.IsMap()) throw ConfigError(where + ": expected a mapping at the top level");
  StrictMap m(root, where);
  World w;
  w.name = m.get<std::string>("name", "world");
  const YAML::Node walls = m.node("walls");
  if (walls) {
    if (!walls.IsSequence()) throw ConfigError(where + ": 'walls' must be a list of polylines");
    for (std::size_t i = 0; i < walls.size(); ++i) {
      w.walls.push_back(readPoints(walls[i], where + ": walls[" + std::to_string(i) + "]", 2));
    }
  }
  if (w.walls.empty()) throw ConfigError(where + ": 'walls' must list at least one polyline");
  if (auto d = m.map("door")) {
    Door door;
    door.name = d->get<std::string>("name", "door");
    door.a = readPoint(d->node("a"), d->where() + ": a");
    door.b = readPoint(d->node("b"), d->where() + ": b");
    d->finish();
    w.doors.push_back(door);
  }
  for (auto& dm : m.mapList("doors")) {
    Door door;
    door.name = dm.get<std::string>("name");
    door.a = readPoint(dm.node("a"), dm.where() + ": a");
    door.b = readPoint(dm.node("b"), dm.where() + ": b");
    dm.finish();
    w.doors.push_back(door);
  }
  for (auto& om : m.mapList("obstacles")) w.obstacles.push_back(readObstacle(std::move(om)));
  for (auto& zm : m.mapList("zones")) {
    NamedPolygon z;
    z.name = zm.get<std::string>("name");
    z.polygon = readPoints(zm.node("polygon"), zm.where() + ": polygon", 3);
    zm.finish();
    w.zones.push_back(std::move(z));
  }
  if (m.has("seats")) w.seats = readPoints(m.node("seats"), where + ": seats", 0);
  m.finish();
  std::set<std::string> names;
  for (const auto& d : w.doors) {
    if ((d.b - d.a).norm() < 0.3) throw ConfigError(where + ": door '" + d.name + "' is narrower than 0.3 m");
    if (!names.insert(d.name).second) throw ConfigError(where + ": name '" + d.name + "' is used twice");
  }
  for (const auto& z : w.zones) {
    if (!names.insert(z.name).second) throw ConfigError(where + ": name '" + z.name + "' is used twice");
  }
  return w;
}

// Shortest round-trip decimal for doubles so that YAML written and read back is identical.
std::string num(double v) {
  char buf[40];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}
std::string pt(const Eigen::Vector2d& p) { return "[" + num(p.x()) + ", " + num(p.y()) + "]"; }
std::string pts(const std::vector<Eigen::Vector2d>& p) {
  std::string s = "[";
  for (std::size_t i = 0; i < p.size(); ++i) s += (i ? ", " : "") + pt(p[i]);
  return s + "]";
}

}  // namespace

std::vector<Segment> Obstacle::segments() const {
  switch (kind) {
    case Kind::kBox: return closedSegments(boxCorners(center, size_m, yaw_rad));
    case Kind::kPolygon: return closedSegments(polygon);
    default: return {};
  }
}

std::vector<Circle> Obstacle::circles() const {
  if (kind == Kind::kCircle) return {{center, radius_m}};
  if (kind == Kind::kTable) {
    // Legs inset by their radius from the table top's corners.
    const Eigen::Vector2d inner = size_m - Eigen::Vector2d::Constant(4.0 * leg_radius_m);
    std::vector<Circle> legs;
    for (const auto& c : boxCorners(center, inner.cwiseMax(0.0), yaw_rad)) legs.push_back({c, leg_radius_m});
    return legs;
  }
  return {};
}

std::vector<Eigen::Vector2d> Obstacle::outline() const {
  switch (kind) {
    case Kind::kBox:
    case Kind::kTable: return boxCorners(center, size_m, yaw_rad);
    case Kind::kPolygon: return polygon;
    case Kind::kCircle: {
      std::vector<Eigen::Vector2d> p;
      for (int i = 0; i < 16; ++i) {
        const double a = 2.0 * geometry::kPi * i / 16.0;
        p.push_back(center + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
      return p;
    }
  }
  return {};
}

Eigen::Vector2d Door::inward() const {
  const Eigen::Vector2d d = (b - a).normalized();
  return {-d.y(), d.x()};  // left of a->b
}

std::vector<Segment> World::staticSegments(double h) const {
  std::vector<Segment> s;
  for (const auto& w : walls) {
    for (std::size_t i = 0; i + 1 < w.size(); ++i) s.push_back({w[i], w[i + 1]});
  }
  for (const auto& o : obstacles) {
    if (!o.inPlane(h)) continue;
    for (const auto& seg : o.segments()) s.push_back(seg);
  }
  return s;
}

std::vector<Circle> World::staticCircles(double h) const {
  std::vector<Circle> c;
  for (const auto& o : obstacles) {
    // Table legs reach up to the top; the top itself is never in a plane below height_m.
    if (!o.inPlane(h)) continue;
    for (const auto& ci : o.circles()) c.push_back(ci);
  }
  return c;
}

Eigen::Vector2d World::boundsMin() const {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& w : walls) for (const auto& p : w) lo = lo.cwiseMin(p);
  return lo;
}
Eigen::Vector2d World::boundsMax() const {
  Eigen::Vector2d hi = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  for (const auto& w : walls) for (const auto& p : w) hi = hi.cwiseMax(p);
  return hi;
}

double World::clearance(const Eigen::Vector2d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& w : walls) {
    for (std::size_t i = 0; i + 1 < w.size(); ++i) d = std::min(d, pointSegmentDistance(p, {w[i], w[i + 1]}));
  }
  for (const auto& o : obstacles) {
    if (o.kind == Obstacle::Kind::kCircle) {
      d = std::min(d, (p - o.center).norm() - o.radius_m);
      continue;
    }
    const auto poly = o.outline();
    if (geometry::insidePolygon(poly, p)) return 0.0;
    for (const auto& s : closedSegments(poly)) d = std::min(d, pointSegmentDistance(p, s));
  }
  return std::max(d, 0.0);
}

World parseWorld(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(where + ": not valid YAML: " + e.what());
  }
  return parseNode(root, where);
}

World loadWorld(const std::string& path) { return parseNode(loadYamlFile(path), path); }

std::string worldToYaml(const World& w) {
  std::ostringstream o;
  o << "name: " << w.name << "\n";
  o << "walls:\n";
  for (const auto& wall : w.walls) o << "  - " << pts(wall) << "\n";
  if (!w.doors.empty()) {
    o << "doors:\n";
    for (const auto& d : w.doors) o << "  - {name: " << d.name << ", a: " << pt(d.a) << ", b: " << pt(d.b) << "}\n";
  }
  if (!w.obstacles.empty()) {
    o << "obstacles:\n";
    for (const auto& ob : w.obstacles) {
      o << "  - {name: " << ob.name << ", ";
      switch (ob.kind) {
        case Obstacle::Kind::kCircle:
          o << "circle: {center: " << pt(ob.center) << ", radius: " << num(ob.radius_m) << "}";
          break;
        case Obstacle::Kind::kBox:
          o << "box: {center: " << pt(ob.center) << ", size: " << pt(ob.size_m)
            << ", yaw_deg: " << num(geometry::radToDeg(ob.yaw_rad)) << "}";
          break;
        case Obstacle::Kind::kTable:
          o << "table: {center: " << pt(ob.center) << ", size: " << pt(ob.size_m)
            << ", yaw_deg: " << num(geometry::radToDeg(ob.yaw_rad)) << ", leg_radius: " << num(ob.leg_radius_m)
            << "}";
          break;
        case Obstacle::Kind::kPolygon: o << "polygon: " << pts(ob.polygon); break;
      }
      o << ", height_m: " << num(ob.height_m) << "}\n";
    }
  }
  if (!w.zones.empty()) {
    o << "zones:\n";
    for (const auto& z : w.zones) o << "  - {name: " << z.name << ", polygon: " << pts(z.polygon) << "}\n";
  }
  if (!w.seats.empty()) o << "seats: " << pts(w.seats) << "\n";
  return o.str();
}

void saveWorld(const World& world, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot write the world file");
  f << worldToYaml(world);
  if (!f) throw Error(path + ": write failed");
}

World makeProceduralWorld(uint64_t seed, double width, double depth) {
  Rng rng(seed ^ 0x9e3779b97f4a7c15ULL);
  World w;
  w.name = "procedural_" + std::to_string(seed);
  const double door_y = std::clamp(depth * 0.5 + rng.uniform(-1.0, 1.0), 1.0, depth - 1.9);
  // The outer wall leaves a 0.9 m gap on the west side for the door.
  w.walls.push_back({{0, door_y}, {0, 0}, {width, 0}, {width, depth}, {0, depth}, {0, door_y + 0.9}});
  w.doors.push_back({"door", {0, door_y + 0.9}, {0, door_y}});
  const int n = 2 + static_cast<int>(rng.uniformInt(5));
  for (int i = 0, tries = 0; i < n && tries < 200; ++tries) {
    Obstacle o;
    o.center = {rng.uniform(2.1, width - 2.1), rng.uniform(2.1, depth - 2.1)};
    const int kind = static_cast<int>(rng.uniformInt(3));
    if (kind == 0) {
      o.kind = Obstacle::Kind::kCircle;
      o.radius_m = rng.uniform(0.15, 0.3);
      o.height_m = 3.0;
      o.name = "pillar_" + std::to_string(i);
    } else if (kind == 1) {
      o.kind = Obstacle::Kind::kBox;
      o.size_m = {rng.uniform(0.4, 1.5), rng.uniform(0.4, 0.8)};
      o.yaw_rad = geometry::degToRad(90.0 * static_cast<double>(rng.uniformInt(2)));
      o.height_m = rng.uniform(0.9, 2.0);
      o.name = "box_" + std::to_string(i);
    } else {
      o.kind = Obstacle::Kind::kTable;
      o.size_m = {rng.uniform(0.8, 1.6), rng.uniform(0.6, 0.9)};
      o.height_m = 0.75;
      o.name = "table_" + std::to_string(i);
    }
    // Keep 0.8 m between furniture so people can walk between.
    bool ok = true;
    for (const auto& other : w.obstacles) {
      const double r1 = o.kind == Obstacle::Kind::kCircle ? o.radius_m : 0.5 * o.size_m.norm();
      const double r2 = other.kind == Obstacle::Kind::kCircle ? other.radius_m : 0.5 * other.size_m.norm();
      if ((o.center - other.center).norm() < r1 + r2 + 0.8) ok = false;
    }
    if (!ok) continue;
    w.obstacles.push_back(o);
    ++i;
  }
  w.zones.push_back({"room", {{0, 0}, {width, 0}, {width, depth}, {0, depth}}});
  return w;
}

std::string builtinWorldPath(const std::string& name) {
  const char* env = std::getenv("LAFLECTOR_MAPS_DIR");
  if (env && *env) return std::string(env) + "/" + name + "/world.yaml";
  return dataPath(name + "/world.yaml");
}

}  // namespace laflector::sim
