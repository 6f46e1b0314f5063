// The controller's parameters as a field table (params/field_table.h): the scenario's
// `controller:` keys, their units, ranges and docs, declared once. ControllerOptions::IsValid
// checks these ranges; io/ reads and writes the section from it; docs/parameters.md's
// controller table is generated from it.
#pragma once

#include "stereodock/control/p_controller.h"
#include "stereodock/params/field_table.h"

namespace stereodock::control {

const params::Table<ControllerOptions>& ControllerFields();

}  // namespace stereodock::control
