// The fitness's options (estimation::FitnessOptions) as a field table (params/field_table.h):
// names, units, ranges and docs declared once. No scenario keys (the scenario keeps the
// defaults); FitnessOptions::IsValid checks these ranges and docs/parameters.md's fitness
// table is generated from it.
#pragma once

#include "stereodock/estimation/fitness.h"
#include "stereodock/params/field_table.h"

namespace stereodock::estimation {

const params::Table<FitnessOptions>& FitnessFields();

}  // namespace stereodock::estimation
