// Pieces of text shared by the built-in reports' Markdown (paper_report.h, stress_report.h,
// mismatch_report.h): how a document was made (date, revision, machine, threads; filled in
// by the app, which knows them), a figure's cell, and the docking errors of one run.
#pragma once

#include <string>
#include <utility>

#include "stereodock/report/run_summary.h"

namespace stereodock::report {

/// What a built-in report says about where and when it was made.
struct ReportStamp {
  std::string date;      ///< "YYYY-MM-DD", UTC
  std::string revision;  ///< the code's revision (`git describe --always --dirty`)
  std::string cpu;       ///< the CPU's model name
  unsigned cores = 0;    ///< hardware threads of the machine
};

/// "DATE, code at `REV`, on CPU (N cores), THREADS runs in parallel".
std::string StampText(const ReportStamp& stamp, int threads);

/// `v` with `digits` decimals; "–" when it does not exist (NaN or infinite).
std::string FixedOrDash(double v, int digits = 1);

/// The run's RMS true e_y and e_z in the docking state, mm; NaN, NaN when it never was in that state.
std::pair<double, double> DockingRmsMm(const RunSummary& s);

}  // namespace stereodock::report
