// Ranges as messages and docs show them, and the Markdown of a field table's rows.
#include "stereodock/params/field_table.h"

#include <sstream>

namespace stereodock::params {

std::string FormatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

Range Range::Scaled(double k) const { return {min * k, max * k, min_open, max_open}; }

// Written through a stream: GCC 12 warns falsely (-Wrestrict) on short string assignments here.
std::string Range::Requirement() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  std::ostringstream os;
  if (!has_min && !has_max) return "";
  if (!has_max && min == 0.0) return min_open ? "must be positive" : "must not be negative";
  if (!has_max) os << (min_open ? "must be > " : "must be >= ") << min;
  else if (!has_min) os << (max_open ? "must be < " : "must be <= ") << max;
  else if (!min_open && !max_open) os << "must be in " << min << ".." << max;
  else os << "must be in " << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
  return os.str();
}

std::string Range::Notation() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  std::ostringstream os;
  if (!has_min && !has_max) os << "any";
  else if (!has_max) os << (min_open ? "> " : "≥ ") << min;
  else if (!has_min) os << (max_open ? "< " : "≤ ") << max;
  else os << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
  return os.str();
}

namespace internal {
std::string Indexed(std::size_t i, const std::string& rest) {
  std::ostringstream os;
  os << "[" << i << "]" << rest;
  return os.str();
}
std::string Dotted(const std::string& key) {
  std::ostringstream os;
  os << "." << key;
  return os.str();
}
}  // namespace internal

std::string MarkdownTable(const std::vector<DocRow>& rows) {
  std::string md = "| key | unit | default | valid | meaning |\n|---|---|---|---|---|\n";
  for (const DocRow& r : rows)
    md += "| " + r.key + " | " + r.unit + " | " + r.default_value + " | " + r.valid + " | " + r.doc + " |\n";
  return md;
}

}  // namespace stereodock::params
