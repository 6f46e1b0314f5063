// Pieces of text shared by the built-in reports (report_text.h).
#include "stereodock/report/report_text.h"

#include <cmath>

#include "stereodock/report/number_format.h"

namespace stereodock::report {

std::string StampText(const ReportStamp& stamp, int threads) {
  return stamp.date + ", code at `" + stamp.revision + "`, on " + stamp.cpu + " (" + std::to_string(stamp.cores) +
         " cores), " + std::to_string(threads) + " runs in parallel";
}

std::string FixedOrDash(double v, int digits) { return FixedOr(v, digits, "–"); }

std::pair<double, double> DockingRmsMm(const RunSummary& s) {
  for (const auto& p : s.phases)
    if (p.phase == "docking") return {1000 * p.rms[1], 1000 * p.rms[2]};
  return {NAN, NAN};
}

}  // namespace stereodock::report
