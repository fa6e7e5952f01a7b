#pragma once
/// @file After a sensor was recalibrated in place, the site as the tracker
/// now sees it, written so that a restart picks it up: DIR/site.yaml (the new
/// poses, `map: map.yaml`), DIR/map.* (the fused map of the references at the
/// new poses) and DIR/background_<sensor>.yaml (the recalibrated sensor's
/// relearnt background; the others' references copied).

#include <string>

#include "tracker_app/tracker_pipeline.h"

namespace laflector::tracker_app {

/// Returns DIR/site.yaml. Throws Error when it cannot write.
std::string saveRecalibratedSite(const TrackerPipeline& pipe, const std::string& dir);

/// The tracker's handling of one bump event (pipe.on_bump): logs it to
/// stderr unless `quiet` and, on kRecalibrated with a non-empty
/// `recalibrated_out`, saves the site there (saveRecalibratedSite).
void onBumpEvent(const TrackerPipeline& pipe, const calibration::BumpEvent& e, const std::string& recalibrated_out,
                 bool quiet);

}  // namespace laflector::tracker_app
