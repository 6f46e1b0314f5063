// The image disturbances' entries as field tables (params/field_table.h): the keys of one
// `disturbances.bubbles` entry besides its window (start_s, duration_s: the window table of
// every list, sim/scenario_fields.cc, which makes the entry's record table of both), with
// units, ranges and docs declared once; docs/parameters.md's rows are generated from it.
#pragma once

#include "stereodock/params/field_table.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::sim {

const params::Table<ImageDisturbanceParams::Bubbles>& BubblesFields();

}  // namespace stereodock::sim
