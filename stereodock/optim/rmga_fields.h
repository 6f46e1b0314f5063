// The RM-GA's parameters (optim::RmgaOptions, the paper's Table 2) as a field table
// (params/field_table.h): the scenario's `estimator.rmga:` keys, their units, ranges and docs,
// declared once. RmgaOptions::IsValid checks these ranges; io/ reads and writes the map;
// docs/parameters.md's RM-GA table is generated from it.
#pragma once

#include "stereodock/optim/rmga.h"
#include "stereodock/params/field_table.h"

namespace stereodock::optim {

const params::Table<RmgaOptions>& RmgaFields();

}  // namespace stereodock::optim
