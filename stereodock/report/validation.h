// Scoring an estimator on a validation set with known truth (`stereodock validate`,
// docs/validation.md): per case the error of the pose the estimator gave against the true
// H_T_M; per condition and over all cases the detection rate, false locks, median / p95 /
// max position error, median rotation error and median fitness; the per-case CSV and the
// per-condition tables (Markdown, plain text). Pure functions: running the estimator is
// the caller's (apps/cmd_validate.cc).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "stereodock/estimation/pose_estimator.h"
#include "stereodock/io/validation_truth.h"
#include "stereodock/marker/marker_model.h"

namespace stereodock::report {

struct ValidationOptions {
  /// A detection farther than this from the true position is a false lock, mm (> 0).
  double false_lock_mm = 20.0;

  bool IsValid(std::string* why) const;
};

/// One case: the estimator's result against the truth.
struct ValidationCaseResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string id, condition;
  std::vector<std::string> tags;
  bool detected = false;
  double fitness = kNaN;
  /// |p_est - p_true| of the H_T_M positions, mm (for every case, detected or not; the
  /// statistics use the detected ones only).
  double error_mm = kNaN;
  /// (p_est - p_true) · u with u = p_true / |p_true| (the viewing direction from H's origin
  /// to the true marker position), mm; > 0: the estimate lies farther away than the truth.
  double along_mm = kNaN;
  /// |(p_est - p_true) - along · u|, the error across the viewing direction, mm (>= 0).
  double across_mm = kNaN;
  /// Angle of R_est^T R_true, deg.
  double rotation_error_deg = kNaN;
  int generations = 0;       ///< GA generations of the last frame (0: no GA, the blob baseline)
  std::string spheres_used;  ///< names of the spheres the refined pose rests on, '+'-joined; "" if not reported
  std::string note;          ///< the estimator's message (why not refined, partial pose, ...)
};

/// The result of `estimate` (the last frame's) on `truth`'s pair. `marker` names the
/// spheres of FrameEstimate::spheres_used.
ValidationCaseResult EvaluateCase(const io::ValidationCase& truth, const estimation::FrameEstimate& estimate,
                                  const marker::MarkerModel& marker);

/// The p-th percentile (p in [0, 100]) by linear interpolation between closest ranks, the
/// definition of numpy's default and of the set's score.py: with x sorted ascending and
/// k = (n - 1) p / 100, x[floor k] + (x[floor k + 1] - x[floor k]) (k - floor k). NaN for
/// an empty `values`.
double Percentile(std::vector<double> values, double p);

/// One row of the table: a condition, or all cases.
struct ValidationRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string condition;   ///< the condition; "all" in the overall row
  bool overall = false;    ///< the row over every case
  int cases = 0;
  int detected = 0;
  int false_locks = 0;     ///< detected with error_mm > false_lock_mm
  double detection_rate = kNaN;  ///< detected / cases (NaN without cases)
  /// Position error over the detected cases (false locks included), mm; NaN without any.
  double error_median_mm = kNaN, error_p95_mm = kNaN, error_max_mm = kNaN;
  double rotation_median_deg = kNaN;  ///< over the detected cases
  double fitness_median = kNaN;       ///< over all cases of the row, detected or not
};

/// One row per condition of `conditions` in that order (a condition without any case gets
/// cases = 0 and NaN figures), then one per further condition found in `results` in order
/// of first appearance, then the overall row. Throws std::invalid_argument on invalid
/// options.
std::vector<ValidationRow> SummarizeValidation(const std::vector<ValidationCaseResult>& results,
                                               const std::vector<std::string>& conditions,
                                               const ValidationOptions& options);

/// The per-case CSV (RFC 4180; fields with a comma, quote or line break quoted), header
/// first: id,condition,tags,detected,fitness,error_mm,along_mm,across_mm,
/// rotation_error_deg,generations,spheres_used,note. Tags ';'-joined; NaN as an empty field.
std::string ValidationCsv(const std::vector<ValidationCaseResult>& results);

/// The rows as a Markdown table (NaN as "—").
std::string ValidationMarkdownTable(const std::vector<ValidationRow>& rows);
/// The rows as a fixed-width text table for a terminal (NaN as "—").
std::string ValidationTextTable(const std::vector<ValidationRow>& rows);

}  // namespace stereodock::report
