#include "mapping/background_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <utility>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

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
  cap_ = static_cast<std::size_t>(options_.modes_per_beam);
  store_.assign(beams_ * cap_, RangeMode{});
  tol_.assign(beams_ * cap_, 0.0);
  pending_.assign(beams_, {0u, 0u});
  pending_var_.assign(beams_, 0.0);
  dirty_.assign(beams_, 0u);
  count_.assign(beams_, 0);
  limit_m_.assign(beams_, kNaN);
  had_return_.assign(beams_, 1);
}

double BackgroundModel::tolerance(const RangeMode& m, double r) const {
  return std::max({options_.match_min_m, options_.match_rel * r,
                   options_.match_sigmas * static_cast<double>(m.sigma_m)});
}

/// What one scan's learning step needs per beam, computed once per scan.
struct BackgroundModel::Step {
  double dt_s, beta;
  float dt_f;    ///< static_cast<float>(dt_s)
  float keep_f;  ///< static_cast<float>(1 - beta): presence kept on a miss
};

inline double BackgroundModel::modeTolerance(const RangeMode& m) const {
  // tolerance(m, m.range_m): the max of three finite values (order-free).
  return std::max(std::max(options_.match_min_m, options_.match_rel * static_cast<double>(m.range_m)),
                  options_.match_sigmas * static_cast<double>(m.sigma_m));
}

void BackgroundModel::setMode(std::size_t i, std::size_t k, const RangeMode& m) {
  beamModes(i)[k] = m;
  tol_[i * cap_ + k] = modeTolerance(m);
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
  Step step;
  step.dt_s = dt_s;
  step.beta = 1.0 - std::exp(-dt_s / options_.presence_tau_s);
  step.dt_f = static_cast<float>(dt_s);
  step.keep_f = static_cast<float>(1.0 - step.beta);
  const float* ranges = scan.ranges_m.data();
  const float rmin = scan.range_min_m, rmax = scan.range_max_m;
  pending_n_ = 0;
  dirty_n_ = 0;
  const double a = options_.mean_alpha;
  for (std::size_t i = 0; i < beams_; ++i) {
    const float r = ranges[i];
    // classifyBeam(r, ...) == kReturn: finite, > 0 and in [range_min, range_max] (false for NaN).
    const bool has_return = (r > 0.0f) & (r < kInf) & (r >= rmin) & (r <= rmax);
    // Most beams, most of the time: one surface, background, and the return
    // on it. updateBeam does exactly this then (the hit; nothing to forget,
    // as miss_s is 0 after a hit; nothing to promote), without the call.
    RangeMode& m = beamModes(i)[0];
    if (count_[i] == 1 && has_return && m.background && !m.noReturn() &&
        std::abs(static_cast<double>(r) - static_cast<double>(m.range_m)) <= tol_[i * cap_]) {
      m.presence += static_cast<float>(step.beta * (1.0 - m.presence));
      m.seen_s += step.dt_f;
      m.miss_s = 0.0f;
      const double d = static_cast<double>(r) - m.range_m;
      m.range_m += static_cast<float>(a * d);
      pending_[pending_n_] = {static_cast<uint32_t>(i), 0u};
      pending_var_[pending_n_++] = (1.0 - a) * (m.sigma_m * m.sigma_m + a * d * d);
      had_return_[i] = 1;
      continue;
    }
    // Open space seen as open space: the hit alone (no range, no limit change).
    if (count_[i] == 1 && !has_return && m.background && m.noReturn()) {
      m.presence += static_cast<float>(step.beta * (1.0 - m.presence));
      m.seen_s += step.dt_f;
      m.miss_s = 0.0f;
      had_return_[i] = 0;
      continue;
    }
    updateBeam(i, r, has_return, step);
    had_return_[i] = has_return ? 1 : 0;
  }
  // The spreads of the background surfaces hit, all square roots at once
  // (they are independent), then the limits of the beams that changed.
  double* var = pending_var_.data();
  const std::size_t np = pending_n_;
  std::size_t p = 0;
#ifdef __SSE2__
  for (; p + 2 <= np; p += 2) _mm_storeu_pd(var + p, _mm_sqrt_pd(_mm_loadu_pd(var + p)));
#endif
  for (; p < np; ++p) var[p] = std::sqrt(var[p]);
  const double sigma_min = options_.sigma_min_m;
  for (p = 0; p < np; ++p) {
    const auto [i, k] = pending_[p];
    RangeMode& m = beamModes(i)[k];
    m.sigma_m = static_cast<float>(std::max(sigma_min, var[p]));
    const double t = modeTolerance(m);
    tol_[i * cap_ + k] = t;
    // beamLimit(i); for the one-surface beam, directly.
    limit_m_[i] = count_[i] == 1 ? static_cast<float>(m.range_m - t) : beamLimit(i);
  }
  for (std::size_t q = 0; q < dirty_n_; ++q) limit_m_[dirty_[q]] = beamLimit(dirty_[q]);
}

void BackgroundModel::resolvePending(std::size_t beam) {
  // Only the latest two entries can be the beam's (they are in beam order).
  for (std::size_t p = pending_n_; p-- > 0 && p + 2 >= pending_n_;) {
    if (pending_[p].first != beam) continue;
    RangeMode& m = beamModes(beam)[pending_[p].second];
    m.sigma_m = static_cast<float>(std::max(options_.sigma_min_m, std::sqrt(pending_var_[p])));
    tol_[beam * cap_ + pending_[p].second] = modeTolerance(m);
    // The entry stays: the batch computes the same value again.
  }
}

// Every value below is computed with the same operations in the same order
// as before the flat layout (issue 16), only at other times where nothing in
// between reads it (a background surface's spread is read again by its
// beam's limit and its neighbours' flicker test, both after it is set): the
// learnt model, and so every tracking figure, is bit for bit the same
// (extraction_digest_test).
void BackgroundModel::updateBeam(std::size_t i, float r, bool has_return, const Step& step) {
  RangeMode* const modes = beamModes(i);
  double* const tols = tol_.data() + i * cap_;
  std::size_t n = count_[i];
  const double rd = static_cast<double>(r);

  // The best matching mode.
  int match = -1;
  if (!has_return) {
    for (std::size_t k = 0; k < n; ++k)
      if (modes[k].noReturn()) match = static_cast<int>(k);
  } else {
    double best = 1e30;
    for (std::size_t k = 0; k < n; ++k) {
      const RangeMode& m = modes[k];
      if (m.noReturn()) continue;
      const double d = std::abs(rd - static_cast<double>(m.range_m));
      if (d <= tols[k] && d < best) {
        best = d;
        match = static_cast<int>(k);
      }
    }
  }

  const double forget_s = options_.forget_after_s, reset_s = options_.candidate_reset_s;
  bool forget = false;  // some background mode is due to be forgotten
  bool dirty = false;   // the set of background surfaces changed
  double hit_var = -1.0;  // >= 0: the background surface hit, its variance (spread set later)
  for (std::size_t k = 0; k < n; ++k) {
    RangeMode& m = modes[k];
    if (static_cast<int>(k) == match) {
      m.presence += static_cast<float>(step.beta * (1.0 - m.presence));
      m.seen_s += step.dt_f;
      m.miss_s = 0.0f;
      if (!m.noReturn()) {
        if (!m.background && !had_return_[i]) ++m.flips;  // only candidates count
        const double a = options_.mean_alpha;
        const double d = rd - m.range_m;
        m.range_m += static_cast<float>(a * d);
        const double var = (1.0 - a) * (m.sigma_m * m.sigma_m + a * d * d);
        if (m.background) {
          hit_var = var;
        } else {
          m.sigma_m = static_cast<float>(std::max(options_.sigma_min_m, std::sqrt(var)));
          tols[k] = modeTolerance(m);
        }
      }
    } else if (!m.noReturn() && (!has_return || rd > m.range_m + tols[k])) {
      // Contradicted: no return, or one seen behind it (a return in front of
      // a surface, or of open space, says nothing about it).
      m.presence *= step.keep_f;
      m.miss_s += step.dt_f;
      if (!m.background && m.miss_s >= reset_s) {
        m.seen_s = 0.0f;
        m.flips = 0;
      }
    }
    forget = forget || (m.background && m.miss_s >= forget_s);
  }

  if (match < 0) {
    RangeMode fresh;
    fresh.range_m = has_return ? r : kInf;
    fresh.sigma_m = static_cast<float>(options_.sigma_init_m);
    fresh.presence = static_cast<float>(step.beta);
    fresh.seen_s = step.dt_f;
    if (n < cap_) {
      setMode(i, n++, fresh);
    } else {
      // Replace the weakest candidate; a background surface only when it is
      // already contradicted (being occluded is no reason to forget it).
      int victim = -1;
      for (std::size_t k = 0; k < n; ++k) {
        const RangeMode& m = modes[k];
        if (m.background) continue;
        if (victim < 0 || m.presence < modes[static_cast<std::size_t>(victim)].presence) victim = static_cast<int>(k);
      }
      if (victim < 0) {
        float worst = 0.0f;
        for (std::size_t k = 0; k < n; ++k) {
          if (modes[k].miss_s > worst) {
            worst = modes[k].miss_s;
            victim = static_cast<int>(k);
          }
        }
      }
      if (victim >= 0) {
        dirty = dirty || modes[static_cast<std::size_t>(victim)].background;
        setMode(i, static_cast<std::size_t>(victim), fresh);
      }
    }
  }

  // Forget contradicted background (order kept); promote candidates.
  if (forget) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (modes[k].background && modes[k].miss_s >= forget_s) {
        dirty = true;
        continue;
      }
      if (static_cast<int>(k) == match) match = static_cast<int>(kept);
      modes[kept] = modes[k];
      tols[kept] = tols[k];
      ++kept;
    }
    n = kept;
  }
  count_[i] = static_cast<uint8_t>(n);
  const double absorb_s = options_.absorb_after_s, reveal = options_.reveal_presence;
  const int flicker_flips = options_.flicker_flips;
  for (std::size_t k = 0; k < n; ++k) {
    RangeMode& m = modes[k];
    if (m.background) continue;
    if (m.seen_s >= absorb_s) {
      m.background = true;
      dirty = true;
      continue;
    }
    if (m.presence >= reveal) {
      bool behind = false;  // any background surface behind this one?
      if (!m.noReturn()) {
        for (std::size_t j = 0; j < n; ++j) {
          const RangeMode& b = modes[j];
          if (!b.background || j == k) continue;
          if (b.noReturn() || b.range_m > m.range_m + tols[k]) behind = true;
        }
      }
      if (!behind) {
        m.background = true;
        dirty = true;
      }
    }
    if (!m.background && !m.noReturn() && flicker_flips > 0 && m.flips >= flicker_flips) {
      bool surface_behind = false;  // only open space behind it?
      for (std::size_t j = 0; j < n; ++j) {
        const RangeMode& b = modes[j];
        if (b.background && !b.noReturn() && b.range_m > m.range_m + tols[k]) surface_behind = true;
      }
      if (!surface_behind) {
        if (i > 0) resolvePending(i - 1);  // its neighbour's spread, as learnt this scan
        if (continuesBackground(i, m)) {
          m.background = true;
          dirty = true;
        }
      }
    }
  }
  if (hit_var >= 0.0) {
    pending_[pending_n_] = {static_cast<uint32_t>(i), static_cast<uint32_t>(match)};
    pending_var_[pending_n_++] = hit_var;
  } else if (dirty) {
    dirty_[dirty_n_++] = static_cast<uint32_t>(i);
  }
}

int BackgroundModel::promoteSteady(double min_fraction) {
  if (!(min_fraction > 0.0 && min_fraction <= 1.0)) throw ConfigError("promoteSteady: min_fraction must be in (0, 1]");
  if (!(learnt_s_ > 0.0)) return 0;
  int promoted = 0;
  const auto need = static_cast<float>(min_fraction * learnt_s_);
  for (std::size_t i = 0; i < beams_; ++i) {
    RangeMode* modes = beamModes(i);
    for (std::size_t k = 0; k < count_[i]; ++k) {
      RangeMode& m = modes[k];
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
    for (const RangeMode& n : modes(j))
      if (n.background && !n.noReturn() && std::abs(n.range_m - m.range_m) <= tolerance(n, n.range_m)) return true;
  }
  return false;
}

float BackgroundModel::beamLimit(std::size_t i) const {
  const RangeMode* modes = beamModes(i);
  const double* tols = tol_.data() + i * cap_;
  float lim = kNaN;
  for (std::size_t k = 0; k < count_[i]; ++k) {
    const RangeMode& m = modes[k];
    if (!m.background) continue;
    // tols[k] == tolerance(m, m.range_m)
    const float l = m.noReturn() ? kInf : static_cast<float>(m.range_m - tols[k]);
    if (!(l >= lim)) lim = l;  // std::isnan(lim) || l < lim, as l is never NaN
  }
  return lim;
}

void BackgroundModel::refreshLimits() {
  for (std::size_t i = 0; i < beams_; ++i) limit_m_[i] = beamLimit(i);
}

void BackgroundModel::classify(const sensors::Scan& scan, std::vector<BeamState>& out) const {
  const std::size_t n = scan.size();
  out.resize(n);
  const float* ranges = scan.ranges_m.data();
  const float rmin = scan.range_min_m, rmax = scan.range_max_m;
  BeamState* o = out.data();
  if (n != beams_) {
    for (std::size_t i = 0; i < n; ++i)
      o[i] = sensors::classifyBeam(ranges[i], rmin, rmax) == sensors::BeamClass::kReturn ? BeamState::kUnknown
                                                                                         : BeamState::kNoReturn;
    return;
  }
  const float* limit = limit_m_.data();
  const std::size_t nb = static_cast<std::size_t>(options_.neighbour_beams);
  // Branch-free (returns, background and foreground interleave along a
  // scan): the nearest background of the beam and of its neighbours that
  // have one, a min, so the order of the comparisons does not matter.
  auto state = [&](std::size_t i, float bound) {
    const float r = ranges[i];
    // classifyBeam(r, ...) == kReturn: finite, > 0 and in [range_min, range_max] (false for NaN).
    const bool ret = (r > 0.0f) & (r < kInf) & (r >= rmin) & (r <= rmax);
    const bool known = limit[i] == limit[i];  // the beam has a background
    const int fg = r < bound;
    return static_cast<BeamState>(ret ? (known ? static_cast<int>(BeamState::kBackground) + fg
                                               : static_cast<int>(BeamState::kUnknown))
                                      : static_cast<int>(BeamState::kNoReturn));
  };
  static_assert(static_cast<int>(BeamState::kForeground) == static_cast<int>(BeamState::kBackground) + 1);
  auto lower = [](float bound, float l) { return l < bound ? l : bound; };  // false for NaN l
  std::size_t i = 0;
  if (nb == 1 && n >= 3) {
    o[0] = state(0, lower(limit[0], limit[1]));
    for (i = 1; i + 1 < n; ++i) o[i] = state(i, lower(lower(limit[i], limit[i - 1]), limit[i + 1]));
    o[n - 1] = state(n - 1, lower(limit[n - 1], limit[n - 2]));
    return;
  }
  for (; i < n; ++i) {
    float bound = limit[i];
    const std::size_t lo = i >= nb ? i - nb : 0;
    const std::size_t hi = std::min(n - 1, i + nb);
    for (std::size_t j = lo; j <= hi; ++j) bound = lower(bound, limit[j]);
    o[i] = state(i, bound);
  }
}

void BackgroundModel::classifyAndUpdate(const sensors::Scan& scan, std::vector<BeamState>& out) {
  if (beams_ == 0) init(scan);
  classify(scan, out);
  update(scan);
}

float BackgroundModel::nearestBackground(std::size_t i) const {
  float best = kNaN;
  for (const RangeMode& m : modes(i)) {
    if (m.background && (std::isnan(best) || m.range_m < best)) best = m.range_m;
  }
  return best;
}

std::vector<float> BackgroundModel::backgroundRanges(std::size_t i) const {
  std::vector<float> out;
  for (const RangeMode& m : modes(i)) {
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
    for (const RangeMode& m : modes(i)) {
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
        if (bm.count_[i] < bm.cap_) bm.setMode(i, bm.count_[i]++, rm);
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
