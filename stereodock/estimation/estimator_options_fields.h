// The RM-GA estimator's own options (estimation::EstimatorOptions' thresholds and switches,
// MotionPredictionOptions, IdealViewOptions) as field tables (params/field_table.h): names,
// units, ranges and docs declared once. Their scenario keys are the estimator section's
// (`estimator.refine`, `estimator.threads`, `estimator.motion_prediction`,
// pipeline/estimator_fields.h); the rest are no scenario keys. Each IsValid checks these
// ranges and docs/parameters.md's estimator tables are generated from them.
#pragma once

#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/params/field_table.h"

namespace stereodock::estimation {

/// EstimatorOptions' own members (not its nested option structs).
const params::Table<EstimatorOptions>& EstimatorOptionsFields();
const params::Table<MotionPredictionOptions>& MotionPredictionFields();
const params::Table<IdealViewOptions>& IdealViewFields();

}  // namespace stereodock::estimation
