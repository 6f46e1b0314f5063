// The refinement's parameters (estimation::RefineOptions) as a field table
// (params/field_table.h): the scenario's `estimator.refinement:` keys, their units, ranges and
// docs, declared once. RefineOptions::IsValid checks these ranges (and, by hand, that
// colour_edge_min_px <= colour_edge_max_px); io/ reads and writes the map; docs/parameters.md's
// refinement table is generated from it.
#pragma once

#include "stereodock/estimation/refine.h"
#include "stereodock/params/field_table.h"

namespace stereodock::estimation {

const params::Table<RefineOptions>& RefineFields();

}  // namespace stereodock::estimation
