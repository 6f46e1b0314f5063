// The scenario's own keys as field tables (params/field_table.h): the top-level keys, the
// poses, the vehicle, the disturbances' and faults' lists, the current and the model
// mismatch, declared once; sim/scenario_io reads and writes the scenario from them (the
// `estimator:` section, with its alternative budget keys, by its own code) and
// docs/parameters.md's tables of these keys are generated from them.
#pragma once

#include <cstddef>

#include "stereodock/params/field_table.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::sim {

/// The vehicle of a preset name of VehiclePresetNames() (docs/vehicle.md).
VehicleParams VehiclePreset(const std::string& name);
const std::vector<std::string>& VehiclePresetNames();

/// The top-level keys, `start`, `marker_pose` and `vehicle`.
const params::Table<Scenario>& ScenarioKeyFields();
/// The keys of `disturbances:` (pushes, current, bubbles, occluders, distractors, light steps).
const params::Table<Scenario>& DisturbanceFields();
/// The keys of `faults:` (camera faults, thruster failures, NaN poses).
const params::Table<Scenario>& FaultFields();
/// The keys of `mismatch:` (calibration, marker).
const params::Table<ModelMismatch>& MismatchFields();

/// Every key of a scenario but `estimator:`, in the order the resolved scenario writes them:
/// the top-level keys, the poses, then (after `estimator:`, at ScenarioEstimatorPosition())
/// controller, docking, image, thruster, vehicle, disturbances, faults, mismatch.
const params::Table<Scenario>& ScenarioFields();
/// The index in ScenarioFields() before which `estimator:` is written.
std::size_t ScenarioEstimatorPosition();

}  // namespace stereodock::sim
