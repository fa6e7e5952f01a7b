// Constant-velocity particle filter on MRPT's particle-filter classes. MRPT
// headers stay in this file (see STACK-NOTES: heavy headers out of headers).
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/bayes/CParticleFilterCapable.h>
#include <mrpt/bayes/CParticleFilterData.h>
#include <mrpt/random/RandomGenerators.h>

#include "tracking/track_filter.h"

namespace laflector::tracking {
namespace {

struct PfState {
  double x = 0, y = 0, vx = 0, vy = 0;
};

using PfData = mrpt::bayes::CParticleFilterData<PfState, mrpt::bayes::particle_storage_mode::VALUE>;

/// Particles of one track. Weights are logarithmic (MRPT convention);
/// resampling (systematic) is MRPT's CParticleFilterCapable::performResampling.
class ParticleSet : public PfData, public mrpt::bayes::CParticleFilterDataImpl<ParticleSet, PfData::CParticleList> {
 public:
  ParticleSet() = default;
  ParticleSet(const ParticleSet& o) : PfData(o), CParticleFilterDataImpl(o) {}
  ParticleSet& operator=(const ParticleSet& o) {
    m_particles = o.m_particles;
    return *this;
  }
};

class ParticleFilter final : public TrackFilter {
 public:
  ParticleFilter(const MotionOptions& motion, const ParticleOptions& options, const Eigen::Vector2d& z,
                 const Eigen::Matrix2d& R, uint64_t seed)
      : motion_(motion), options_(options), rng_(seed ^ (0x9E3779B97F4A7C15ull * (options.seed + 1))) {
    pf_options_.resamplingMethod = mrpt::bayes::CParticleFilter::prSystematic;
    const Eigen::Matrix2d L = R.llt().matrixL();
    std::normal_distribution<double> n01(0.0, 1.0);
    set_.m_particles.resize(static_cast<std::size_t>(options.particles));
    for (auto& p : set_.m_particles) {
      const Eigen::Vector2d e(n01(rng_), n01(rng_));
      const Eigen::Vector2d pos = z + L * e;
      p.d.x = pos.x();
      p.d.y = pos.y();
      p.d.vx = motion.init_speed_sigma_mps * n01(rng_);
      p.d.vy = motion.init_speed_sigma_mps * n01(rng_);
      p.log_w = 0.0;
    }
    refresh();
  }

  void predict(double dt) override {
    if (dt <= 0.0) return;
    // Exact sampling of the continuous white-acceleration model per axis:
    // (dp, dv) ~ N(0, q [dt^3/3 dt^2/2; dt^2/2 dt]).
    const double q = motion_.accel_psd_m2ps3;
    Eigen::Matrix2d C;
    C << q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt * dt / 2.0, q * dt;
    const Eigen::Matrix2d L = C.llt().matrixL();
    std::normal_distribution<double> n01(0.0, 1.0);
    for (auto& p : set_.m_particles) {
      const Eigen::Vector2d ex = L * Eigen::Vector2d(n01(rng_), n01(rng_));
      const Eigen::Vector2d ey = L * Eigen::Vector2d(n01(rng_), n01(rng_));
      p.d.x += p.d.vx * dt + ex(0);
      p.d.vx += ex(1);
      p.d.y += p.d.vy * dt + ey(0);
      p.d.vy += ey(1);
    }
    refresh();
  }

  void update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) override {
    const Eigen::Matrix2d Rinv = R.inverse();
    for (auto& p : set_.m_particles) {
      const Eigen::Vector2d nu(z.x() - p.d.x, z.y() - p.d.y);
      p.log_w += -0.5 * nu.dot(Rinv * nu);
    }
    set_.normalizeWeights();
    if (set_.ESS() < options_.resample_ess) {
      // MRPT draws the systematic offset from its global generator: seed it
      // from our own stream so that runs are deterministic.
      mrpt::random::getRandomGenerator().randomize(static_cast<uint32_t>(rng_()));
      set_.performResampling(pf_options_);
      for (auto& p : set_.m_particles) p.log_w = 0.0;
    }
    refresh();
  }

  Vector4d mean() const override { return mean_; }
  Matrix4d covariance() const override { return cov_; }

  void scaleVelocity(double f) override {
    for (auto& p : set_.m_particles) {
      p.d.vx *= f;
      p.d.vy *= f;
    }
    refresh();
  }

  void addPositionNoise(const Eigen::Matrix2d& Q) override {
    Eigen::LLT<Eigen::Matrix2d> llt(Q);
    if (llt.info() != Eigen::Success) return;
    const Eigen::Matrix2d L = llt.matrixL();
    std::normal_distribution<double> n01(0.0, 1.0);
    for (auto& p : set_.m_particles) {
      const Eigen::Vector2d e = L * Eigen::Vector2d(n01(rng_), n01(rng_));
      p.d.x += e(0);
      p.d.y += e(1);
    }
    refresh();
  }

  void clampSpeed(double max_mps) override {
    for (auto& p : set_.m_particles) {
      const double s = std::hypot(p.d.vx, p.d.vy);
      if (s > max_mps) {
        p.d.vx *= max_mps / s;
        p.d.vy *= max_mps / s;
      }
    }
    refresh();
  }

  std::unique_ptr<TrackFilter> clone() const override { return std::make_unique<ParticleFilter>(*this); }

 private:
  void refresh() {
    double wsum = 0.0;
    double max_lw = -std::numeric_limits<double>::infinity();
    for (const auto& p : set_.m_particles) max_lw = std::max(max_lw, p.log_w);
    mean_.setZero();
    weights_.resize(set_.m_particles.size());
    for (std::size_t i = 0; i < set_.m_particles.size(); ++i) {
      const auto& p = set_.m_particles[i];
      weights_[i] = std::exp(p.log_w - max_lw);
      wsum += weights_[i];
      mean_ += weights_[i] * Vector4d(p.d.x, p.d.y, p.d.vx, p.d.vy);
    }
    mean_ /= wsum;
    cov_.setZero();
    for (std::size_t i = 0; i < set_.m_particles.size(); ++i) {
      const auto& p = set_.m_particles[i];
      const Vector4d d = Vector4d(p.d.x, p.d.y, p.d.vx, p.d.vy) - mean_;
      cov_ += (weights_[i] / wsum) * d * d.transpose();
    }
    cov_ += Matrix4d::Identity() * 1e-9;
  }

  MotionOptions motion_;
  ParticleOptions options_;
  std::mt19937_64 rng_;
  mrpt::bayes::CParticleFilter::TParticleFilterOptions pf_options_;
  ParticleSet set_;
  std::vector<double> weights_;
  Vector4d mean_ = Vector4d::Zero();
  Matrix4d cov_ = Matrix4d::Identity();
};

}  // namespace

std::unique_ptr<TrackFilter> makeParticleFilter(const MotionOptions& motion, const ParticleOptions& options,
                                                const Eigen::Vector2d& z, const Eigen::Matrix2d& R,
                                                uint64_t seed) {
  return std::make_unique<ParticleFilter>(motion, options, z, R, seed);
}

}  // namespace laflector::tracking
