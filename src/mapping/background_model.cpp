#include "mapping/background_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/error.h"
#include "common/strict_yaml.h"

namespace laflector::mapping {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr const char* kFormat = "laflector-background-1";
}  // namespace

BackgroundOptions BackgroundOptions::fromYaml(const std::string& path) {
  StrictMap m(loadYamlFile(path), path);
  return fromMap(m);
}

BackgroundOptions BackgroundOptions::fromMap(StrictMap& m) {
  BackgroundOptions o;
  o.modes_per_beam = m.get<int>("modes_per_beam", o.modes_per_beam);
  o.match_min_m = m.get<double>("match_min_m", o.match_min_m);
  o.match_rel = m.get<double>("match_rel", o.match_rel);
  o.match_sigmas = m.get<double>("match_sigmas", o.match_sigmas);
  o.sigma_init_m = m.get<double>("sigma_init_m", o.sigma_init_m);
  o.sigma_min_m = m.get<double>("sigma_min_m", o.sigma_min_m);
  o.mean_alpha = m.get<double>("mean_alpha", o.mean_alpha);
  o.presence_tau_s = m.get<double>("presence_tau_s", o.presence_tau_s);
  o.reveal_presence = m.get<double>("reveal_presence", o.reveal_presence);
  o.absorb_after_s = m.get<double>("absorb_after_s", o.absorb_after_s);
  o.forget_after_s = m.get<double>("forget_after_s", o.forget_after_s);
  o.candidate_reset_s = m.get<double>("candidate_reset_s", o.candidate_reset_s);
  o.flicker_flips = m.get<int>("flicker_flips", o.flicker_flips);
  o.neighbour_beams = m.get<int>("neighbour_beams", o.neighbour_beams);
  o.max_dt_s = m.get<double>("max_dt_s", o.max_dt_s);
  m.finish();
  o.validate(m.where());
  return o;
}

void BackgroundOptions::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { throw ConfigError(where + ": " + what); };
  if (modes_per_beam < 2 || modes_per_beam > 16) fail("modes_per_beam must be in [2, 16]");
  if (!(match_min_m > 0)) fail("match_min_m must be > 0");
  if (!(match_rel >= 0)) fail("match_rel must be >= 0");
  if (!(match_sigmas >= 0)) fail("match_sigmas must be >= 0");
  if (!(sigma_init_m > 0) || !(sigma_min_m > 0)) fail("sigma_init_m and sigma_min_m must be > 0");
  if (!(mean_alpha > 0 && mean_alpha <= 1)) fail("mean_alpha must be in (0, 1]");
  if (!(presence_tau_s > 0)) fail("presence_tau_s must be > 0");
  if (!(reveal_presence > 0 && reveal_presence < 1)) fail("reveal_presence must be in (0, 1)");
  if (!(absorb_after_s > 0)) fail("absorb_after_s must be > 0");
  if (!(forget_after_s > 0)) fail("forget_after_s must be > 0");
  if (!(candidate_reset_s > 0)) fail("candidate_reset_s must be > 0");
  if (flicker_flips < 0) fail("flicker_flips must be >= 0");
  if (neighbour_beams < 0 || neighbour_beams > 8) fail("neighbour_beams must be in [0, 8]");
  if (!(max_dt_s > 0)) fail("max_dt_s must be > 0");
}

BackgroundModel::BackgroundModel(BackgroundOptions options) : options_(options) {
  options_.validate("BackgroundOptions");
}

void BackgroundModel::init(const sensors::Scan& scan) {
  sensor_ = scan.sensor;
  beams_ = scan.size();
  angle_min_rad_ = scan.angle_min_rad;
  angle_increment_rad_ = scan.angle_increment_rad;
  range_max_m_ = scan.range_max_m;
  modes_.assign(beams_, {});
  for (auto& m : modes_) m.reserve(static_cast<std::size_t>(options_.modes_per_beam));
  limit_m_.assign(beams_, kNaN);
  had_return_.assign(beams_, 1);
}

double BackgroundModel::tolerance(const RangeMode& m, double r) const {
  return std::max({options_.match_min_m, options_.match_rel * r,
                   options_.match_sigmas * static_cast<double>(m.sigma_m)});
}

void BackgroundModel::update(const sensors::Scan& scan) {
  if (beams_ == 0) init(scan);
  if (scan.size() != beams_) {
    throw InputError("background model of sensor '" + sensor_ + "': scan with " +
                     std::to_string(scan.size()) + " beams, the model has " + std::to_string(beams_));
  }
  double dt_s;
  if (scans_ == 0) {
    dt_s = scan.scan_time_s > 0 ? scan.scan_time_s : 0.1;
  } else {
    dt_s = static_cast<double>(scan.stamp_ns - last_stamp_ns_) * 1e-9;
    if (!(dt_s > 0)) dt_s = 0.0;  // same or earlier stamp: no time passed
  }
  dt_s = std::min(dt_s, options_.max_dt_s);
  last_stamp_ns_ = std::max(last_stamp_ns_, scan.stamp_ns);
  ++scans_;
  learnt_s_ += dt_s;
  const double beta = 1.0 - std::exp(-dt_s / options_.presence_tau_s);
  for (std::size_t i = 0; i < beams_; ++i) {
    const float r = scan.ranges_m[i];
    const bool has_return = scan.isReturn(i);
    updateBeam(i, r, has_return, dt_s, beta);
    had_return_[i] = has_return ? 1 : 0;
  }
  refreshLimits();
}

void BackgroundModel::updateBeam(std::size_t i, float r, bool has_return, double dt_s, double beta) {
  auto& modes = modes_[i];

  // The best matching mode.
  int match = -1;
  double best = 1e30;
  for (std::size_t k = 0; k < modes.size(); ++k) {
    const RangeMode& m = modes[k];
    if (!has_return) {
      if (m.noReturn()) match = static_cast<int>(k);
      continue;
    }
    if (m.noReturn()) continue;
    const double d = std::abs(static_cast<double>(r) - m.range_m);
    if (d <= tolerance(m, m.range_m) && d < best) {
      best = d;
      match = static_cast<int>(k);
    }
  }

  for (std::size_t k = 0; k < modes.size(); ++k) {
    RangeMode& m = modes[k];
    bool hit = static_cast<int>(k) == match;
    bool miss = false;
    if (!hit) {
      if (m.noReturn()) {
        miss = false;  // a return in front of open space says nothing about it
      } else if (!has_return) {
        miss = true;
      } else {
        miss = static_cast<double>(r) > m.range_m + tolerance(m, m.range_m);  // seen behind it
      }
    }
    if (hit) {
      m.presence += static_cast<float>(beta * (1.0 - m.presence));
      m.seen_s += static_cast<float>(dt_s);
      m.miss_s = 0.0f;
      if (!m.noReturn() && !m.background && !had_return_[i]) ++m.flips;  // only candidates count
      if (!m.noReturn()) {
        const double a = options_.mean_alpha;
        const double d = static_cast<double>(r) - m.range_m;
        m.range_m += static_cast<float>(a * d);
        const double var = (1.0 - a) * (m.sigma_m * m.sigma_m + a * d * d);
        m.sigma_m = static_cast<float>(std::max(options_.sigma_min_m, std::sqrt(var)));
      }
    } else if (miss) {
      m.presence *= static_cast<float>(1.0 - beta);
      m.miss_s += static_cast<float>(dt_s);
      if (!m.background && m.miss_s >= options_.candidate_reset_s) {
        m.seen_s = 0.0f;
        m.flips = 0;
      }
    }
  }

  if (match < 0) {
    RangeMode fresh;
    fresh.range_m = has_return ? r : kInf;
    fresh.sigma_m = static_cast<float>(options_.sigma_init_m);
    fresh.presence = static_cast<float>(beta);
    fresh.seen_s = static_cast<float>(dt_s);
    if (modes.size() < static_cast<std::size_t>(options_.modes_per_beam)) {
      modes.push_back(fresh);
    } else {
      // Replace the weakest candidate; a background surface only when it is
      // already contradicted (being occluded is no reason to forget it).
      int victim = -1;
      for (std::size_t k = 0; k < modes.size(); ++k) {
        const RangeMode& m = modes[k];
        if (m.background) continue;
        if (victim < 0 || m.presence < modes[static_cast<std::size_t>(victim)].presence) victim = static_cast<int>(k);
      }
      if (victim < 0) {
        float worst = 0.0f;
        for (std::size_t k = 0; k < modes.size(); ++k) {
          if (modes[k].miss_s > worst) {
            worst = modes[k].miss_s;
            victim = static_cast<int>(k);
          }
        }
      }
      if (victim >= 0) modes[static_cast<std::size_t>(victim)] = fresh;
    }
  }

  // Forget contradicted background; promote candidates.
  modes.erase(std::remove_if(modes.begin(), modes.end(),
                             [&](const RangeMode& m) {
                               return m.background && m.miss_s >= options_.forget_after_s;
                             }),
              modes.end());
  for (RangeMode& m : modes) {
    if (m.background) continue;
    if (m.seen_s >= options_.absorb_after_s) {
      m.background = true;
      continue;
    }
    if (m.presence >= options_.reveal_presence) {
      bool behind = false;  // any background surface behind this one?
      for (const RangeMode& b : modes) {
        if (!b.background || &b == &m) continue;
        if (m.noReturn()) continue;
        if (b.noReturn() || b.range_m > m.range_m + tolerance(m, m.range_m)) behind = true;
      }
      if (!behind) m.background = true;
    }
    if (!m.background && !m.noReturn() && options_.flicker_flips > 0 && m.flips >= options_.flicker_flips) {
      bool surface_behind = false;  // only open space behind it?
      for (const RangeMode& b : modes)
        if (b.background && !b.noReturn() && b.range_m > m.range_m + tolerance(m, m.range_m)) surface_behind = true;
      if (!surface_behind && continuesBackground(i, m)) m.background = true;
    }
  }
}

int BackgroundModel::promoteSteady(double min_fraction) {
  if (!(min_fraction > 0.0 && min_fraction <= 1.0)) throw ConfigError("promoteSteady: min_fraction must be in (0, 1]");
  if (!(learnt_s_ > 0.0)) return 0;
  int promoted = 0;
  const auto need = static_cast<float>(min_fraction * learnt_s_);
  for (auto& modes : modes_) {
    for (RangeMode& m : modes) {
      if (m.background || m.seen_s < need) continue;
      m.background = true;
      ++promoted;
    }
  }
  refreshLimits();
  return promoted;
}

std::string BackgroundModel::geometryMismatch(const sensors::Scan& scan) const {
  if (beams_ == 0) return {};
  auto num = [](double v) {
    std::ostringstream o;
    o << std::setprecision(6) << v;
    return o.str();
  };
  if (scan.size() != beams_)
    return "scans have " + std::to_string(scan.size()) + " beams, the model " + std::to_string(beams_);
  // Angles written with 9 digits: allow float round-off, not another layout.
  const double tol = 1e-5;
  if (std::abs(static_cast<double>(scan.angle_min_rad) - angle_min_rad_) > tol)
    return "scans start at " + num(scan.angle_min_rad) + " rad, the model at " + num(angle_min_rad_) + " rad";
  if (std::abs(static_cast<double>(scan.angle_increment_rad) - angle_increment_rad_) > 1e-7)
    return "scan beams are " + num(scan.angle_increment_rad) + " rad apart, the model's " +
           num(angle_increment_rad_) + " rad";
  return {};
}

bool BackgroundModel::continuesBackground(std::size_t i, const RangeMode& m) const {
  for (std::size_t j : {i - 1, i + 1}) {
    if (j >= beams_) continue;  // i - 1 wraps for i = 0
    for (const RangeMode& n : modes_[j])
      if (n.background && !n.noReturn() && std::abs(n.range_m - m.range_m) <= tolerance(n, n.range_m)) return true;
  }
  return false;
}

void BackgroundModel::refreshLimits() {
  for (std::size_t i = 0; i < beams_; ++i) {
    float lim = kNaN;
    for (const RangeMode& m : modes_[i]) {
      if (!m.background) continue;
      const float l = m.noReturn() ? kInf : static_cast<float>(m.range_m - tolerance(m, m.range_m));
      if (std::isnan(lim) || l < lim) lim = l;
    }
    limit_m_[i] = lim;
  }
}

void BackgroundModel::classify(const sensors::Scan& scan, std::vector<BeamState>& out) const {
  out.resize(scan.size());
  const bool usable = scan.size() == beams_;
  const int nb = options_.neighbour_beams;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!scan.isReturn(i)) {
      out[i] = BeamState::kNoReturn;
      continue;
    }
    if (!usable || std::isnan(limit_m_[i])) {
      out[i] = BeamState::kUnknown;
      continue;
    }
    float bound = limit_m_[i];
    const std::size_t lo = i >= static_cast<std::size_t>(nb) ? i - nb : 0;
    const std::size_t hi = std::min(beams_ - 1, i + static_cast<std::size_t>(nb));
    for (std::size_t j = lo; j <= hi; ++j) {
      if (!std::isnan(limit_m_[j])) bound = std::min(bound, limit_m_[j]);
    }
    out[i] = scan.ranges_m[i] < bound ? BeamState::kForeground : BeamState::kBackground;
  }
}

void BackgroundModel::classifyAndUpdate(const sensors::Scan& scan, std::vector<BeamState>& out) {
  if (beams_ == 0) init(scan);
  classify(scan, out);
  update(scan);
}

float BackgroundModel::nearestBackground(std::size_t i) const {
  float best = kNaN;
  for (const RangeMode& m : modes_[i]) {
    if (m.background && (std::isnan(best) || m.range_m < best)) best = m.range_m;
  }
  return best;
}

std::vector<float> BackgroundModel::backgroundRanges(std::size_t i) const {
  std::vector<float> out;
  for (const RangeMode& m : modes_[i]) {
    if (m.background) out.push_back(m.range_m);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double BackgroundModel::learntFraction() const {
  if (beams_ == 0) return 0.0;
  std::size_t n = 0;
  for (float l : limit_m_) n += std::isnan(l) ? 0 : 1;
  return static_cast<double>(n) / static_cast<double>(beams_);
}

void BackgroundModel::save(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw Error("cannot write background model " + path);
  f << std::setprecision(9);
  f << "# LaFlector per-beam background model: per beam the background surfaces\n"
       "# [range_m, sigma_m], nearest first; .inf = open space (no return).\n";
  f << "format: " << kFormat << "\n";
  f << "sensor: \"" << sensor_ << "\"\n";
  f << "beams: " << beams_ << "\n";
  f << "angle_min_rad: " << angle_min_rad_ << "\n";
  f << "angle_increment_rad: " << angle_increment_rad_ << "\n";
  f << "range_max_m: " << range_max_m_ << "\n";
  f << "scans_learnt: " << scans_ << "\n";
  f << "modes:\n";
  f << std::setprecision(5);
  for (std::size_t i = 0; i < beams_; ++i) {
    std::vector<const RangeMode*> bg;
    for (const RangeMode& m : modes_[i]) {
      if (m.background) bg.push_back(&m);
    }
    std::sort(bg.begin(), bg.end(), [](const RangeMode* a, const RangeMode* b) { return a->range_m < b->range_m; });
    f << "  - [";
    for (std::size_t k = 0; k < bg.size(); ++k) {
      if (k) f << ", ";
      f << "[";
      if (bg[k]->noReturn()) f << ".inf"; else f << bg[k]->range_m;
      f << ", " << bg[k]->sigma_m << "]";
    }
    f << "]\n";
  }
  if (!f) throw Error("cannot write background model " + path);
}

BackgroundModel BackgroundModel::load(const std::string& path, BackgroundOptions options) {
  StrictMap m(loadYamlFile(path), path);
  const std::string format = m.get<std::string>("format");
  if (format != kFormat) throw ConfigError(path + ": format '" + format + "', expected '" + kFormat + "'");
  BackgroundModel bm(options);
  bm.sensor_ = m.get<std::string>("sensor");
  const int beams = m.get<int>("beams");
  if (beams <= 0) throw ConfigError(path + ": beams must be > 0");
  sensors::Scan geometry;
  geometry.sensor = bm.sensor_;
  geometry.ranges_m.assign(static_cast<std::size_t>(beams), 0.0f);
  geometry.angle_min_rad = m.get<float>("angle_min_rad");
  geometry.angle_increment_rad = m.get<float>("angle_increment_rad");
  geometry.range_max_m = m.get<float>("range_max_m");
  bm.init(geometry);
  bm.scans_ = m.get<int64_t>("scans_learnt", 0);
  const YAML::Node modes = m.node("modes");
  m.finish();
  if (!modes || !modes.IsSequence() || modes.size() != static_cast<std::size_t>(beams)) {
    throw ConfigError(path + ": 'modes' must be a list of " + std::to_string(beams) + " entries");
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(beams); ++i) {
    const YAML::Node beam = modes[i];
    if (!beam.IsSequence()) throw ConfigError(path + ": modes[" + std::to_string(i) + "] must be a list");
    for (std::size_t k = 0; k < beam.size(); ++k) {
      try {
        RangeMode rm;
        rm.range_m = beam[k][0].as<float>();
        rm.sigma_m = beam[k][1].as<float>();
        if (!(rm.range_m > 0) || !(rm.sigma_m > 0)) throw ConfigError("");
        rm.background = true;
        rm.presence = 1.0f;
        if (bm.modes_[i].size() < static_cast<std::size_t>(options.modes_per_beam)) bm.modes_[i].push_back(rm);
      } catch (const std::exception&) {
        throw ConfigError(path + ": modes[" + std::to_string(i) + "][" + std::to_string(k) +
                          "] must be [range_m > 0, sigma_m > 0]");
      }
    }
  }
  bm.refreshLimits();
  return bm;
}

}  // namespace laflector::mapping
