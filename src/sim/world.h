#pragma once
/// @file The static world of a simulated site: walls, furniture, a door and
/// named zones, in the site frame [m]. Loaded from maps/<site>/world.yaml
/// (strict: unknown keys are errors naming the key and file) or generated
/// procedurally from a seed.
///
/// world.yaml:
///   name: sim_room
///   walls:                                 # polylines, infinitely tall
///     - [[0, 0], [8, 0], [8, 6], [0, 6]]
///   door: {name: door, a: [0, 2.5], b: [0, 3.4]}   # the room lies LEFT of a->b
///   obstacles:                             # furniture; `height_m` is its top
///     - {name: pillar, circle: {center: [4, 3], radius: 0.2}, height_m: 3.0}
///     - {name: shelf, box: {center: [4, 3.8], size: [4, 0.4], yaw_deg: 0}, height_m: 1.8}
///     - {name: counter, polygon: [[1, 1], [2, 1], [2, 2]], height_m: 1.15}
///     - {name: table, table: {center: [2, 4], size: [1.2, 0.8], yaw_deg: 0, leg_radius: 0.03}, height_m: 0.75}
///   zones:                                 # for analytics (copied into site.yaml)
///     - {name: stand_a, polygon: [[1, 1], [3, 1], [3, 2], [1, 2]]}
///   seats: [[2.0, 3.4], [2.6, 3.4]]        # where people may sit down (optional)
/// An obstacle is in a scan plane at height h when h < height_m; a table shows
/// only its legs (its top is never in a scan plane below height_m).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace laflector::sim {

struct Segment {
  Eigen::Vector2d a{0, 0}, b{0, 0};
};

struct Circle {
  Eigen::Vector2d center{0, 0};
  double radius_m = 0.0;
};

/// Ellipse with semi-axes `a_m` along its own x axis (at `yaw_rad`) and `b_m` along y.
struct Ellipse {
  Eigen::Vector2d center{0, 0};
  double a_m = 0.0;
  double b_m = 0.0;
  double yaw_rad = 0.0;
};

/// One piece of furniture (or a pillar), reduced to what a ray can hit.
struct Obstacle {
  enum class Kind { kCircle, kBox, kPolygon, kTable };
  std::string name;
  Kind kind = Kind::kBox;
  double height_m = 1.0;                 ///< top of the object [m]
  // Parameters as given (kept for saving the world back).
  Eigen::Vector2d center{0, 0};          ///< circle/box/table centre
  double radius_m = 0.0;                 ///< circle
  Eigen::Vector2d size_m{0, 0};          ///< box/table full size (x, y before yaw)
  double yaw_rad = 0.0;                  ///< box/table
  double leg_radius_m = 0.025;           ///< table legs
  std::vector<Eigen::Vector2d> polygon;  ///< polygon (closed implicitly)

  /// Hit geometry in the site frame.
  std::vector<Segment> segments() const;
  std::vector<Circle> circles() const;
  /// Outline polygon (box/table/polygon corners; a 16-gon for a circle).
  std::vector<Eigen::Vector2d> outline() const;
  bool inPlane(double height_m_of_plane) const { return height_m_of_plane < height_m; }
};

struct NamedPolygon {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;
};

struct Door {
  std::string name = "door";
  Eigen::Vector2d a{0, 0}, b{0, 0};  ///< the room is on the LEFT of a->b
  Eigen::Vector2d mid() const { return 0.5 * (a + b); }
  /// Unit normal pointing into the room.
  Eigen::Vector2d inward() const;
};

struct World {
  std::string name;
  std::vector<std::vector<Eigen::Vector2d>> walls;  ///< polylines
  std::vector<Obstacle> obstacles;
  std::vector<Door> doors;          ///< at least one for people to enter/leave
  std::vector<NamedPolygon> zones;
  std::vector<Eigen::Vector2d> seats;

  /// Wall segments plus the segments of obstacles in the plane at `plane_height_m`.
  std::vector<Segment> staticSegments(double plane_height_m) const;
  std::vector<Circle> staticCircles(double plane_height_m) const;
  /// Axis-aligned bounds of all walls [min, max].
  Eigen::Vector2d boundsMin() const;
  Eigen::Vector2d boundsMax() const;
  /// Distance from p to the nearest wall or obstacle outline (any height).
  double clearance(const Eigen::Vector2d& p) const;
};

/// Loads and validates maps/<site>/world.yaml; throws ConfigError naming the file and key.
World loadWorld(const std::string& path);
/// Parses from text (tests); `where` names it in messages.
World parseWorld(const std::string& yaml_text, const std::string& where);
/// Writes YAML that loadWorld() reads back to the same world (fixed formatting: deterministic).
std::string worldToYaml(const World& world);
void saveWorld(const World& world, const std::string& path);

/// A rectangular room `width_m` x `depth_m` with a door on the west wall and
/// 2-6 random pieces of furniture (pillars, boxes, tables) that keep a 1 m
/// free corridor around the walls; deterministic given `seed`.
World makeProceduralWorld(uint64_t seed, double width_m = 8.0, double depth_m = 6.0);

/// <name>/world.yaml under LAFLECTOR_MAPS_DIR when set, else the shipped
/// dataPath(name + "/world.yaml") (maps/ from the build tree, share/laflector/
/// installed).
std::string builtinWorldPath(const std::string& name);

}  // namespace laflector::sim
