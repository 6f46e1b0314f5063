// The RM-GA's search space (estimation::SearchSpace) as a field table (params/field_table.h):
// the scenario's `estimator.search_space:` keys, their units, ranges and docs, declared once
// (`dof` is the estimator's own `dof` key). SearchSpace::IsValid checks these ranges (and, by
// hand, that each lower bound is below its upper one); io/ reads and writes the map;
// docs/parameters.md's search-space table is generated from it.
#pragma once

#include "stereodock/estimation/search_space.h"
#include "stereodock/params/field_table.h"

namespace stereodock::estimation {

const params::Table<SearchSpace>& SearchSpaceFields();

}  // namespace stereodock::estimation
