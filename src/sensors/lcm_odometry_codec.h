#pragma once
/// @file OdometrySample <-> laflector_lcm::odometry_t (ODOMETRY, PLATFORM_POSE).

#include <cstddef>
#include <string>

#include <laflector_lcm/odometry_t.hpp>

#include "sensors/odometry.h"

namespace laflector::sensors {

/// The LCM channel of a platform's odometry when the site names none.
inline constexpr const char* kOdometryChannel = "ODOMETRY";
/// The channel laflector-tracker publishes the platform's site pose on.
inline constexpr const char* kPlatformPoseChannel = "PLATFORM_POSE";

laflector_lcm::odometry_t toLcm(const OdometrySample& s);
/// False with `error` on a non-finite pose or an out-of-range utime.
/// stamp_ns = header_stamp_ns = utime * 1000.
bool fromLcm(const laflector_lcm::odometry_t& msg, OdometrySample& out, std::string& error);
/// Decodes encoded bytes (with fingerprint); false with `error` when they are
/// not a complete odometry_t.
bool decodeOdometryT(const void* data, std::size_t size, laflector_lcm::odometry_t& msg, std::string& error);

}  // namespace laflector::sensors
