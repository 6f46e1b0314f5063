// The frame guard's parameters (estimation::FrameGuardOptions) as a field table
// (params/field_table.h): the scenario's `estimator.frame_guard:` keys, their units, ranges
// and docs, declared once. FrameGuardOptions::IsValid checks these ranges; io/ reads and
// writes the map; docs/parameters.md's frame-guard table is generated from it.
#pragma once

#include "stereodock/estimation/frame_guard.h"
#include "stereodock/params/field_table.h"

namespace stereodock::estimation {

const params::Table<FrameGuardOptions>& FrameGuardFields();

}  // namespace stereodock::estimation
