// Every field table of the scenario's options structs in one list, with where its keys sit
// in a scenario file: what `stereodock params` prints and what docs/parameters.md's generated
// tables hold (the test ParameterDocs.* compares them).
#pragma once

#include <string>
#include <vector>

#include "stereodock/params/field_table.h"

namespace stereodock::sim {

/// One options struct's field table as the docs show it.
struct ParameterTable {
  std::string name;    ///< in docs/parameters.md's markers: <!-- fields NAME: begin ... -->
  std::string source;  ///< the function giving the table, e.g. "estimation::RefineFields()"
  /// The scenario map holding its keys, e.g. "estimator.refinement" ("" for the top level);
  /// for a struct that is no scenario section (rows "not a scenario key") the C++ path of
  /// its members, e.g. "EstimatorOptions.fitness".
  std::string path;
  std::string of;      ///< the struct and its header, e.g. "RefineOptions (estimation/refine.h)"
  std::vector<params::DocRow> rows;
};

/// The tables in docs/parameters.md's order.
std::vector<ParameterTable> ParameterTables();

/// Where the table's keys sit: its path, or "(top level)".
std::string PlaceOf(const ParameterTable& t);
/// A row's key as a scenario's dotted key: `key` (Markdown-quoted or not) after the table's path.
std::string DottedKey(const ParameterTable& t, const std::string& key);

/// The table's Markdown as docs/parameters.md holds it between its markers (BeginMarker, the
/// rows, EndMarker).
std::string BeginMarker(const ParameterTable& t);
std::string EndMarker(const ParameterTable& t);

}  // namespace stereodock::sim
