// The simulated thrusters' parameters as a field table (params/field_table.h): the
// scenario's `thruster:` keys and the members that are not keys, with units, ranges and
// docs, declared once. ThrusterParams::IsValid checks these ranges (and saturation above the
// dead band); io/ reads and writes the section; docs/parameters.md's table is generated.
#pragma once

#include "stereodock/params/field_table.h"
#include "stereodock/sim/thruster.h"

namespace stereodock::sim {

const params::Table<ThrusterParams>& ThrusterFields();

}  // namespace stereodock::sim
