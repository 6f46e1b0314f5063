// The docking state machine's parameters as a field table (params/field_table.h): the
// scenario's `docking:` keys, their units, ranges and docs, declared once, with the members
// that are not scenario keys. DockingOptions::IsValid checks these ranges (and the relations
// between fields); io/ reads and writes the section from it; docs/parameters.md's docking
// table is generated from it.
#pragma once

#include "stereodock/docking/docking_state_machine.h"
#include "stereodock/params/field_table.h"

namespace stereodock::docking {

const params::Table<DockingOptions>& DockingFields();

}  // namespace stereodock::docking
