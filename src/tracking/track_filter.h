#pragma once
/// @file The motion-model interface every track carries, and the default
/// constant-velocity Kalman filter. State (x, y, vx, vy) in the site frame
/// [m, m/s]; measurements are positions (H = [I 0]) with their own covariance.

#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "tracking/tracker_options.h"

namespace laflector::tracking {

using Vector4d = Eigen::Matrix<double, 4, 1>;
using Matrix4d = Eigen::Matrix<double, 4, 4>;

class TrackFilter {
 public:
  virtual ~TrackFilter() = default;
  /// Propagates the state dt_s seconds ahead (dt_s >= 0).
  virtual void predict(double dt_s) = 0;
  /// Fuses one position measurement z (site frame [m]) with covariance R [m^2].
  virtual void update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) = 0;
  /// Gaussian summary of the state (for the PF: the particles' weighted moments).
  virtual Vector4d mean() const = 0;
  virtual Matrix4d covariance() const = 0;
  /// Multiplies the velocity by `factor` in [0, 1] (coasting tracks slow down).
  virtual void scaleVelocity(double factor) = 0;
  /// Caps the speed at max_mps.
  virtual void clampSpeed(double max_mps) = 0;
  /// Adds Q [m^2] to the position's uncertainty (the frame the measurements
  /// are placed in moved by an uncertain amount: a sensor on a platform).
  virtual void addPositionNoise(const Eigen::Matrix2d& Q) = 0;
  virtual std::unique_ptr<TrackFilter> clone() const = 0;

  /// Innovation covariance S = H P H' + R for a measurement of covariance R.
  Eigen::Matrix2d innovationCovariance(const Eigen::Matrix2d& R) const {
    return covariance().topLeftCorner<2, 2>() + R;
  }
  /// Squared Mahalanobis distance of z from the predicted position.
  double mahalanobis2(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) const;
};

/// Constant-velocity Kalman filter with the white-acceleration process noise
/// of MotionOptions (the LaFlector paper's F and Q):
///   F = [I dt*I; 0 I],  Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I].
class CvKalman final : public TrackFilter {
 public:
  /// Starts at position z (covariance R) with zero velocity of sigma
  /// options.init_speed_sigma_mps.
  CvKalman(const MotionOptions& options, const Eigen::Vector2d& z, const Eigen::Matrix2d& R);
  CvKalman(const MotionOptions& options, const Vector4d& x, const Matrix4d& P);

  static Matrix4d transition(double dt_s);
  static Matrix4d processNoise(double dt_s, double q_m2ps3);

  void predict(double dt_s) override;
  /// Joseph-form update (keeps P symmetric positive definite).
  void update(const Eigen::Vector2d& z, const Eigen::Matrix2d& R) override;
  Vector4d mean() const override { return x_; }
  Matrix4d covariance() const override { return P_; }
  void scaleVelocity(double factor) override;
  void clampSpeed(double max_mps) override;
  void addPositionNoise(const Eigen::Matrix2d& Q) override { P_.topLeftCorner<2, 2>() += Q; }
  std::unique_ptr<TrackFilter> clone() const override { return std::make_unique<CvKalman>(*this); }

 private:
  MotionOptions options_;
  Vector4d x_;
  Matrix4d P_;
};

/// Constant-velocity particle filter built on MRPT's CParticleFilterData /
/// CParticleFilterCapable (resampling by MRPT, systematic). Deterministic for a
/// given seed. MRPT stays inside the .cpp.
std::unique_ptr<TrackFilter> makeParticleFilter(const MotionOptions& motion, const ParticleOptions& options,
                                                const Eigen::Vector2d& z, const Eigen::Matrix2d& R,
                                                uint64_t seed);

/// The filter options.motion.model selects, started at z.
std::unique_ptr<TrackFilter> makeTrackFilter(const TrackerOptions& options, const Eigen::Vector2d& z,
                                             const Eigen::Matrix2d& R, uint64_t seed);

}  // namespace laflector::tracking
