// The truth file of a validation set (`truth.json`; layout and conventions in docs/validation.md): per case
// its id (the folder holding left.png and right.png), condition, tags and the true marker
// pose H_T_M. Only what `stereodock validate` uses is read and checked; everything else in
// the file (image-level truth, scene parameters, conventions) is left alone.
#pragma once

#include <string>
#include <vector>

#include "stereodock/geometry/pose.h"

namespace stereodock::io {

/// One stereo pair of a validation set and the truth it was rendered with.
struct ValidationCase {
  std::string id;         ///< folder of the pair below the set: <set>/<id>/left.png, right.png
  std::string condition;  ///< e.g. "clean", "turbid"
  std::vector<std::string> tags;
  /// True pose of M in H (maps p_M to p_H), from H_T_M.position_m (m) and
  /// H_T_M.rotation_matrix.
  geometry::Isometry3 H_T_M = geometry::Isometry3::Identity();
};

/// Parses the text of a truth.json: a JSON object with a non-empty array "cases", each an
/// object with
///   id         a name of letters, digits, '_', '-', '.' (not "." or ".."), unique;
///   condition  a name (same characters);
///   tags       an array of names (may be empty);
///   H_T_M      an object with position_m (3 finite numbers, m) and rotation_matrix
///              (3 rows of 3 finite numbers, orthonormal within 1e-6, determinant +1).
/// Other keys are ignored. Throws stereodock::InputError(source, field, reason) with the
/// field as a path, e.g. "cases[3].H_T_M.position_m[1]"; a JSON syntax error names its
/// "line L, column C".
std::vector<ValidationCase> ParseValidationTruth(const std::string& text, const std::string& source);

/// Reads and parses `path` (ParseValidationTruth). Throws InputError(path, ...), with an
/// empty field when the file itself cannot be read (io::ReadFileBytes).
std::vector<ValidationCase> LoadValidationTruth(const std::string& path);

}  // namespace stereodock::io
