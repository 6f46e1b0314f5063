// The estimator section's parameters (pipeline::EstimatorConfig) as a field table
// (params/field_table.h): the scenario's `estimator:` keys, their units, ranges and docs,
// declared once. `generations` and `budget_ms` are alternatives (either gives the frame
// budget): the table reads them, the section's code checks that only one is given and
// writes the one in force. PipelineOptions::IsValid checks the other ranges; io/ reads and
// writes the section; docs/parameters.md's estimator table is generated from it.
#pragma once

#include "stereodock/params/field_table.h"
#include "stereodock/pipeline/docking_step.h"

namespace stereodock::pipeline {

const params::Table<EstimatorConfig>& EstimatorFields();

}  // namespace stereodock::pipeline
