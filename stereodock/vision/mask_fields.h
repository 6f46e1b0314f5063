// The adaptive colour masks' parameters (vision::MaskOptions) as a field table
// (params/field_table.h): the scenario's `estimator.masks:` keys, their units, ranges and
// docs, declared once (`adaptive` is the estimator's `colour_masks` key). MaskOptions::IsValid
// checks these ranges; io/ reads and writes the map; docs/parameters.md's mask table is
// generated from it.
#pragma once

#include "stereodock/params/field_table.h"
#include "stereodock/vision/hue_masks.h"

namespace stereodock::vision {

const params::Table<MaskOptions>& MaskFields();

}  // namespace stereodock::vision
