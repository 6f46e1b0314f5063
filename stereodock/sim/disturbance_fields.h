// The image disturbances' entries as field tables (params/field_table.h): the keys of one
// `disturbances.bubbles` entry besides its window (start_s, duration_s, read by hand as
// every list's window), with units, ranges and docs declared once; io/ reads and writes the
// entries from it and docs/parameters.md's table is generated from it.
#pragma once

#include "stereodock/params/field_table.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::sim {

const params::Table<ImageDisturbanceParams::Bubbles>& BubblesFields();

}  // namespace stereodock::sim
