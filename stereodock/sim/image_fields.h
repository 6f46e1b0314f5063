// The scenario's `image:` section (sim::ImageParams, the rendered image formation) as a
// field table (params/field_table.h): keys, units, ranges and docs declared once; the
// scenario's IsValid checks these ranges, io/ reads and writes the section, and
// docs/parameters.md's table is generated from it.
#pragma once

#include "stereodock/params/field_table.h"
#include "stereodock/sim/scenario.h"

namespace stereodock::sim {

const params::Table<ImageParams>& ImageFields();

}  // namespace stereodock::sim
