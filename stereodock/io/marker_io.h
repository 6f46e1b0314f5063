// Marker files (docs/files.md): YAML with a `spheres` list (name, hue_deg, hue_tol_deg, center_m,
// radius_m) and the colour gates saturation_min, value_min. Read strictly with yaml-cpp:
// every field is required and unknown keys are errors, so a typo never goes unnoticed.
#pragma once

#include <string>

#include "stereodock/marker/marker_model.h"

namespace stereodock::io {

/// Loads a marker model. All fields are required; unknown or duplicate keys (at the top
/// level and inside a sphere) are errors. Numbers must be plain YAML numbers (a quoted
/// "0.02" is a string, an error). Units: hue_deg, hue_tol_deg in degrees; center_m (a list
/// of 3 numbers, in the marker frame M) and radius_m in metres; saturation_min and
/// value_min in 0..1. The semantic checks are MarkerModel::IsValid's (1..8 spheres,
/// unique non-empty names, hue in 0..360, tolerance in (0, 180], radius > 0, gates in 0..1).
///
/// Throws stereodock::InputError(path, field, reason). The field is a path into the file,
/// e.g. "spheres[1].hue_deg" or "spheres[0].center_m[2]"; it is empty for whole-file
/// problems (missing, unreadable, malformed YAML with the parser's line and column).
/// Reasons carry the line number where one is known.
marker::MarkerModel LoadMarker(const std::string& path);

/// As LoadMarker, from the text of a file; `source` names it in errors.
marker::MarkerModel ParseMarker(const std::string& text, const std::string& source);

/// Writes `marker` in the shape LoadMarker reads, with the shortest decimals that read
/// back exactly. Throws std::invalid_argument when `marker` is not valid, and
/// stereodock::InputError(path, "", reason) when the file cannot be written.
void SaveMarker(const std::string& path, const marker::MarkerModel& marker);

/// The text SaveMarker writes.
std::string FormatMarker(const marker::MarkerModel& marker);

}  // namespace stereodock::io
