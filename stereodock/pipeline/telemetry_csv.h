// The telemetry CSV of a run (docs/scenarios.md "Outputs", docs/cameras.md "Outputs in DIR"):
// one writer of the columns of pipeline::FrameRow, which the simulator's telemetry.csv and
// the camera runtime's share, in groups, and a layout per row type that places the groups
// and its own columns (the simulator's truth and physics) in its order. SI units; numbers
// with 7 significant digits; "nan" where there is no value.
#pragma once

#include <functional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "stereodock/pipeline/frame_row.h"

namespace stereodock::pipeline {

/// The shared column groups, in the order the camera runtime writes them.
enum class SharedColumns {
  kIndex,          ///< frame_index
  kDecision,       ///< t_s, state, state_letter, frame, estimated ... generations, estimator_ms
  kAge,            ///< age_ms
  kEstimate,       ///< est_x_m ... est_yaw_rad (nan when not estimated)
  kSetpointError,  ///< xd_m ... yawd_rad, ex_m ... eyaw_rad (the error nan when no pose was used)
  kVoltages,       ///< v1_surge_v ... v4_heave_v, v_hl_v ... v_lat_v
  kProblem,        ///< problem ("none", or the reason quoted)
};
/// The group's column names, comma-separated.
const char* ColumnNames(SharedColumns group);
/// The group's values of `row`, each after a comma.
void WriteColumns(SharedColumns group, std::ostream& os, const FrameRow& row);
/// One pose as x, y, z (m) and roll, pitch, yaw (rad), each after a comma.
void WritePose(std::ostream& os, const geometry::Isometry3& T);

/// Some columns of a row type: their names ("a,b,c") and a writer of their values, each
/// after a comma.
template <typename Row>
struct CsvColumns {
  std::string names;
  std::function<void(std::ostream&, const Row&)> write;
};

/// A shared group for a row type derived from FrameRow (or FrameRow itself).
template <typename Row>
CsvColumns<Row> Shared(SharedColumns group) {
  return {ColumnNames(group), [group](std::ostream& os, const Row& r) { WriteColumns(group, os, r); }};
}

/// The columns of a CSV in order: its header and its lines.
template <typename Row>
class CsvLayout {
 public:
  explicit CsvLayout(std::vector<CsvColumns<Row>> columns) : columns_(std::move(columns)) {}

  std::string Header() const {
    std::string h;
    for (const auto& c : columns_) h += (h.empty() ? "" : ",") + c.names;
    return h;
  }
  /// One line (no newline).
  std::string Format(const Row& row) const {
    std::ostringstream os;
    os.precision(7);
    for (const auto& c : columns_) c.write(os, row);
    return os.str().substr(1);  // every value came after a comma
  }

 private:
  std::vector<CsvColumns<Row>> columns_;
};

/// The camera runtime's telemetry.csv: every shared group, in the order of SharedColumns.
const CsvLayout<FrameRow>& FrameCsv();

}  // namespace stereodock::pipeline
