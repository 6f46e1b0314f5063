// Validation-set statistics and their CSV / Markdown / text tables.
#include "stereodock/report/validation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "stereodock/geometry/pose.h"
#include "stereodock/report/number_format.h"

namespace stereodock::report {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

std::string Num(double v, int digits) { return FixedOrEmpty(v, digits); }
/// A table cell: "—" for a figure that does not exist.
std::string Cell(double v, int digits) { return FixedOr(v, digits, "—"); }

/// One CSV field (RFC 4180): quoted, with quotes doubled, when it holds a comma, a quote or
/// a line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? sep : "") + parts[i];
  return s;
}

ValidationRow Summarize(const std::string& condition, bool overall,
                        const std::vector<const ValidationCaseResult*>& cases, const ValidationOptions& o) {
  ValidationRow row;
  row.condition = condition;
  row.overall = overall;
  row.cases = static_cast<int>(cases.size());
  std::vector<double> error_mm, rotation_deg, fitness;
  for (const ValidationCaseResult* c : cases) {
    fitness.push_back(c->fitness);
    if (!c->detected) continue;
    ++row.detected;
    if (c->error_mm > o.false_lock_mm) ++row.false_locks;
    error_mm.push_back(c->error_mm);
    rotation_deg.push_back(c->rotation_error_deg);
  }
  if (row.cases > 0) row.detection_rate = static_cast<double>(row.detected) / row.cases;
  row.error_median_mm = Percentile(error_mm, 50.0);
  row.error_p95_mm = Percentile(error_mm, 95.0);
  row.error_max_mm = Percentile(error_mm, 100.0);
  row.rotation_median_deg = Percentile(rotation_deg, 50.0);
  row.fitness_median = Percentile(fitness, 50.0);
  return row;
}

/// The cells of a row, in the column order of both tables.
std::vector<std::string> RowCells(const ValidationRow& r) {
  return {r.condition,
          std::to_string(r.cases),
          std::to_string(r.detected),
          r.cases > 0 ? Num(100.0 * r.detection_rate, 0) + " %" : "—",
          std::to_string(r.false_locks),
          Cell(r.error_median_mm, 2),
          Cell(r.error_p95_mm, 2),
          Cell(r.error_max_mm, 2),
          Cell(r.rotation_median_deg, 2),
          Cell(r.fitness_median, 3)};
}

const std::vector<std::string> kColumns = {
    "condition", "cases", "detected", "rate", "false locks", "median (mm)", "p95 (mm)", "max (mm)",
    "rotation median (°)", "median F"};

/// Characters (UTF-8 code points) in `s`, for padding "—" and "°" like one column each.
std::size_t Width(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

}  // namespace

bool ValidationOptions::IsValid(std::string* why) const {
  if (!(false_lock_mm > 0.0) || !std::isfinite(false_lock_mm)) {
    if (why) *why = "false_lock_mm must be a finite number > 0";
    return false;
  }
  return true;
}

ValidationCaseResult EvaluateCase(const io::ValidationCase& truth, const estimation::FrameEstimate& estimate,
                                  const marker::MarkerModel& marker) {
  ValidationCaseResult r;
  r.id = truth.id;
  r.condition = truth.condition;
  r.tags = truth.tags;
  r.detected = estimate.detected;
  r.fitness = estimate.fitness;
  const geometry::Vec3 p_true_m = truth.H_T_M.translation();
  const geometry::Vec3 d_mm = (estimate.H_T_M.translation() - p_true_m) * 1e3;
  r.error_mm = d_mm.norm();
  const geometry::Vec3 u = p_true_m.normalized();
  r.along_mm = d_mm.dot(u);
  r.across_mm = (d_mm - r.along_mm * u).norm();
  r.rotation_error_deg =
      geometry::RotationAngleBetween(estimate.H_T_M.rotation(), truth.H_T_M.rotation()) * kDegPerRad;
  r.generations = estimate.generations;
  std::vector<std::string> used;
  for (int i = 0; i < marker.size(); ++i)
    if (estimate.spheres_used & (1u << i)) used.push_back(marker.spheres[static_cast<std::size_t>(i)].name);
  r.spheres_used = Join(used, "+");
  r.note = estimate.message;
  return r;
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double k = static_cast<double>(values.size() - 1) * std::clamp(p, 0.0, 100.0) / 100.0;
  const auto f = static_cast<std::size_t>(std::floor(k));
  const std::size_t c = std::min(f + 1, values.size() - 1);
  return values[f] + (values[c] - values[f]) * (k - static_cast<double>(f));
}

std::vector<ValidationRow> SummarizeValidation(const std::vector<ValidationCaseResult>& results,
                                               const std::vector<std::string>& conditions,
                                               const ValidationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("ValidationOptions: " + why);
  std::vector<std::string> order = conditions;
  for (const auto& r : results)
    if (std::find(order.begin(), order.end(), r.condition) == order.end()) order.push_back(r.condition);
  std::vector<ValidationRow> rows;
  std::vector<const ValidationCaseResult*> all;
  for (const auto& r : results) all.push_back(&r);
  for (const auto& condition : order) {
    std::vector<const ValidationCaseResult*> of;
    for (const auto* r : all)
      if (r->condition == condition) of.push_back(r);
    rows.push_back(Summarize(condition, false, of, options));
  }
  rows.push_back(Summarize("all", true, all, options));
  return rows;
}

std::string ValidationCsv(const std::vector<ValidationCaseResult>& results) {
  std::ostringstream os;
  os << "id,condition,tags,detected,fitness,error_mm,along_mm,across_mm,rotation_error_deg,generations,"
        "spheres_used,note\n";
  for (const auto& r : results) {
    os << CsvField(r.id) << ',' << CsvField(r.condition) << ',' << CsvField(Join(r.tags, ";")) << ','
       << (r.detected ? 1 : 0) << ',' << Num(r.fitness, 4) << ',' << Num(r.error_mm, 3) << ','
       << Num(r.along_mm, 3) << ',' << Num(r.across_mm, 3) << ',' << Num(r.rotation_error_deg, 3) << ','
       << r.generations << ',' << CsvField(r.spheres_used) << ',' << CsvField(r.note) << '\n';
  }
  return os.str();
}

std::string ValidationMarkdownTable(const std::vector<ValidationRow>& rows) {
  std::ostringstream md;
  md << "| " << Join(kColumns, " | ") << " |\n|---|";
  for (std::size_t i = 1; i < kColumns.size(); ++i) md << "---:|";
  md << "\n";
  for (const auto& r : rows) {
    std::vector<std::string> cells = RowCells(r);
    if (r.overall) cells[0] = "**" + cells[0] + "**";
    md << "| " << Join(cells, " | ") << " |\n";
  }
  return md.str();
}

std::string ValidationTextTable(const std::vector<ValidationRow>& rows) {
  std::vector<std::vector<std::string>> table{kColumns};
  for (const auto& r : rows) table.push_back(RowCells(r));
  std::vector<std::size_t> width(kColumns.size(), 0);
  for (const auto& line : table)
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], Width(line[i]));
  std::ostringstream os;
  for (const auto& line : table) {
    std::string text;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const std::string pad(width[i] - Width(line[i]), ' ');
      // The condition left-aligned, the figures right-aligned.
      text += (i == 0 ? line[i] + pad : "  " + pad + line[i]);
    }
    os << text << "\n";
  }
  return os.str();
}

}  // namespace stereodock::report
