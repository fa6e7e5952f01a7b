#pragma once
/// @file The site's evidence grid: an MRPT COccupancyGridMap2D (site frame,
/// log-odds) of free and occupied space accumulated from every sensor's
/// scans over time (the DATMO idea: what is always there is static, what
/// moves through space seen free is not), beside the per-beam background
/// model. MRPT stays inside the .cpp.
///
/// Evidence from one scan:
///  - a return: free evidence along its ray up to free_margin_m short of the
///    return, occupied evidence in the cell of the return;
///  - a no-return beam: free evidence only as far as is safe, free_margin_m
///    short of the nearest surface its beam is known to have (the
///    background model's modes, candidates included, hit for at least
///    no_return_min_seen_s), else up to no_return_margin_m short of the
///    range limit. A dark wall that returns in half the scans is therefore
///    never cleared by the scans in which it does not return: it gets only
///    occupied evidence and comes out static however dark or flickering it is.
///
/// Beside the log-odds (recent evidence, MRPT's clamped Bayesian update) each
/// cell counts its occupied and free observations (long-term evidence). A
/// cell is static structure when it is occupied now (log-odds), was hit in
/// at least static_min_hits scans and was seen free in at most
/// static_max_free_fraction of its observations: a wall, a pillar, a dark
/// patch; not the floor people walk over, nor a spot where someone stood
/// for a while after it had been seen free many times.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"
#include "mapping/background_model.h"
#include "sensors/scan.h"

namespace laflector {
class StrictMap;
}

namespace laflector::mapping {

struct EvidenceGridOptions {
  /// false: no evidence grid (the per-beam background model alone).
  bool enabled = true;
  double resolution_m = 0.1;  ///< cell size [m]
  /// Every beam_step-th beam of a scan is inserted (1 = all), starting one
  /// beam further at each insertion, so that every beam takes its turn.
  int beam_step = 8;
  /// A sensor's scans are inserted at most once per this period [s]
  /// (0 = every scan); evidence builds over seconds, not per scan.
  double update_period_s = 1.0;
  /// Rays are clipped at this range [m] (bounds the grid and the cost).
  double max_ray_m = 20.0;
  /// Likelihood of "occupied" given a return in the cell, and given a ray
  /// through it (MRPT's log-odds update; 0.5 < p_hit < 1, 0 < p_pass < 0.5).
  double p_hit = 0.75;
  double p_pass = 0.4;
  /// Free evidence stops this short of a return or a known surface [m]
  /// (range noise and mixed pixels never clear the surface itself).
  double free_margin_m = 0.15;
  /// A no-return beam with no known surface clears up to this short of the
  /// sensor's range limit [m].
  double no_return_margin_m = 0.3;
  /// A surface (background mode or candidate) bounds a no-return beam's free
  /// evidence once it has been hit for this long in total [s].
  double no_return_min_seen_s = 0.5;
  /// Static structure: p(occupied) at least this now ...
  double static_occupied_p = 0.7;
  /// ... hit in at least this many inserted scans ...
  int static_min_hits = 4;
  /// ... and seen free in at most this fraction of its observations.
  double static_max_free_fraction = 0.2;
  /// isStatic(p): a static cell within this distance of p [m].
  double static_radius_m = 0.05;
  /// seenFree(p): the cell of p was seen free in at least this many scans.
  int seen_free_min = 2;
  /// neverSeenFree(p) is a verdict only where the grid has looked: the cells
  /// within observed_radius_m of p hold at least observed_min observations
  /// (rays through them or ending in them; the cells of a surface and just
  /// in front of it get few rays of their own). Where the grid has hardly
  /// looked (a live start, a viewer without the warm-up pass, sensors that
  /// send only detections) space was not "never seen free", it was not seen.
  int observed_min = 10;
  double observed_radius_m = 0.5;  ///< [m]

  static EvidenceGridOptions fromMap(StrictMap& m);
  /// Throws ConfigError when a value is out of range; `where` names the source.
  void validate(const std::string& where) const;
};

class EvidenceGrid {
 public:
  explicit EvidenceGrid(EvidenceGridOptions options = {});
  ~EvidenceGrid();
  EvidenceGrid(EvidenceGrid&&) noexcept;
  EvidenceGrid& operator=(EvidenceGrid&&) noexcept;

  const EvidenceGridOptions& options() const { return options_; }

  /// Inserts one scan of sensor `sensor` (index >= 0) seen from
  /// T_site_sensor, unless that sensor's previous insertion is less than
  /// update_period_s old (scan stamps). `background` (may be null) bounds the
  /// free evidence of no-return beams. Returns true when inserted. The grid
  /// grows to cover the rays' ends (returns, and no-return beams' free limits).
  /// Whether insertScan(sensor, scan, ...) would insert now (its period
  /// rule alone: the scan stamps). The grid changes only at such scans, so
  /// the scans between two of them read the same grid (parallel extraction).
  bool wouldInsert(int sensor, const sensors::Scan& scan) const;
  bool insertScan(int sensor, const sensors::Scan& scan, const geometry::Pose2& T_site_sensor,
                  const BackgroundModel* background);

  /// A static cell within static_radius_m of p (site frame).
  bool isStatic(const Eigen::Vector2d& p_site) const;
  /// The cell of p was seen free (a ray passed through it) at least
  /// seen_free_min times.
  bool seenFree(const Eigen::Vector2d& p_site) const;
  /// The cells within observed_radius_m of p hold at least observed_min
  /// observations (rays through them or ending in them).
  bool observedEnough(const Eigen::Vector2d& p_site) const;
  /// The verdict "space never seen free": observedEnough(p) and not
  /// seenFree(p). False for a cell not observed enough to tell.
  bool neverSeenFree(const Eigen::Vector2d& p_site) const;
  /// MRPT's p(occupied) of p's cell; 0.5 unknown or outside.
  double occupancy(const Eigen::Vector2d& p_site) const;
  /// Occupied and free observations of p's cell (0 outside).
  int occupiedHits(const Eigen::Vector2d& p_site) const;
  int freeHits(const Eigen::Vector2d& p_site) const;

  int64_t scansInserted() const { return inserted_; }
  bool empty() const;
  int sizeX() const;
  int sizeY() const;
  int64_t staticCells() const;

  /// MRPT `.gridmap.gz` of the log-odds grid (laflector-map can read it).
  void saveGridmap(const std::string& path) const;
  /// Grey image, row 0 = top (max y): static 0, occupied 100, free 254,
  /// unknown 205.
  std::vector<uint8_t> toGrey() const;

 private:
  struct Impl;
  EvidenceGridOptions options_;
  std::unique_ptr<Impl> impl_;
  std::vector<int64_t> last_insert_ns_;  ///< per sensor
  std::vector<int64_t> turn_;            ///< per sensor: insertions so far (which beams take their turn)
  struct Ray {
    Eigen::Vector2d end;
    double stop_m;
    bool hit;
  };
  std::vector<Ray> rays_;                ///< scratch of insertScan
  int64_t inserted_ = 0;
};

}  // namespace laflector::mapping
