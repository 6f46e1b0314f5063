// Field tables: an options struct's parameters declared once, beside the struct, as rows of
// (key, member, unit, range, doc), the default being the default-constructed struct's value.
// The YAML reader and the resolved-scenario writer (io/field_yaml.h), the range checks of
// IsValid (CheckFields) and the rows of docs/parameters.md (MarkdownRows) are all made from
// the one table, so that they cannot disagree. A key's value in a file may be in other units
// than the member (yaw_deg in the file, yaw_rad in the struct): the row holds both factors.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace stereodock::params {

/// An interval of allowed values, in a key's file units; each end closed, open or absent.
/// Values are always finite.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  static Range Any() { return {}; }
  static Range AtLeast(double lo) { return {lo, Range{}.max, false, false}; }   ///< [lo, ∞)
  static Range Above(double lo) { return {lo, Range{}.max, true, false}; }      ///< (lo, ∞)
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }  ///< [lo, hi]
  static Range OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }  ///< (lo, hi]
  static Range ClosedOpen(double lo, double hi) { return {lo, hi, false, true}; }  ///< [lo, hi)

  /// False for NaN and infinities.
  bool Contains(double v) const;
  /// The same interval with both ends multiplied by k > 0 (file units to member units).
  Range Scaled(double k) const;
  /// What a value out of it is told, e.g. "must be in 0..2.5", "must not be negative",
  /// "must be in (0, 2.5]"; empty for Any.
  std::string Requirement() const;
  /// For the docs: "any", "≥ 0", "> 0", "[0, 2.5)".
  std::string Notation() const;
};

/// Unit conversions of a key whose file value is not in the member's units:
/// member = file value × to_member, file value = member × to_file.
struct Scale {
  double to_member = 1.0;
  double to_file = 1.0;
};
inline constexpr Scale kDegrees{M_PI / 180.0, 180.0 / M_PI};  ///< deg in the file, rad in the struct
inline constexpr Scale kMillis{1e-3, 1e3};                    ///< ms in the file, s in the struct
inline constexpr Scale kPercent{1e-2, 1e2};                   ///< % in the file, a fraction in the struct

enum class Kind { kNumber, kInteger, kBool, kChoice };

/// One parameter of the options struct S. The member is reached through get/set, in the
/// member's own units, as a double (an integer as itself, a bool as 0/1, a choice as the
/// index of its name).
template <typename S>
struct Field {
  std::string key;   ///< the key in files (scenario YAML) and the docs
  Kind kind = Kind::kNumber;
  std::string unit;  ///< of the file value ("" for none)
  Range range;       ///< in file units (kNumber, kInteger)
  Scale scale;
  std::vector<std::string> choices;  ///< kChoice: the names, in the order of the values
  std::string doc;                   ///< one line for docs/parameters.md (Markdown)
  bool in_file = true;               ///< false: checked and documented, but not a file key
  /// One of two keys setting the same member (the estimator's `generations` | `budget_ms`):
  /// read from the table, but written and checked by the section's own code.
  bool alternative = false;
  std::string default_text;  ///< the docs' default, when the member's value does not say it
  std::function<double(const S&)> get;
  std::function<void(S&, double)> set;

  /// The range in the member's units (what the reader and CheckFields test).
  Range MemberRange() const { return range.Scaled(scale.to_member); }
  /// The same row, not a key of files (a member set by the code, e.g. from another key).
  Field NotInFile() && {
    in_file = false;
    return std::move(*this);
  }
  Field Scaled(Scale s) && {
    scale = s;
    return std::move(*this);
  }
  Field Alternative(std::string default_for_docs) && {
    alternative = true;
    default_text = std::move(default_for_docs);
    return std::move(*this);
  }
};

template <typename S>
using Table = std::vector<Field<S>>;

namespace internal {
// get/set of a member reached by `access` (a generic lambda: S& -> T&, also const S& -> const T&).
template <typename S, typename Access>
void Bind(Field<S>& f, Access access) {
  using T = std::remove_cvref_t<decltype(access(std::declval<S&>()))>;
  f.get = [access](const S& s) {
    if constexpr (std::is_enum_v<T>) return static_cast<double>(static_cast<int>(access(s)));
    else return static_cast<double>(access(s));
  };
  f.set = [access](S& s, double v) {
    if constexpr (std::is_same_v<T, bool>) {
      access(s) = v != 0.0;
    } else if constexpr (std::is_enum_v<T>) {
      access(s) = static_cast<T>(static_cast<int>(v));
    } else {
      access(s) = static_cast<T>(v);
    }
  };
}
template <typename S, typename T>
auto Member(T S::*m) {
  return [m](auto& s) -> auto& { return s.*m; };
}
}  // namespace internal

/// A real number. `member` is a pointer to member or a generic lambda reaching a nested one.
template <typename S, typename M>
Field<S> Number(std::string key, M member, std::string unit, Range range, std::string doc) {
  Field<S> f;
  f.key = std::move(key);
  f.unit = std::move(unit);
  f.range = range;
  f.doc = std::move(doc);
  if constexpr (std::is_member_object_pointer_v<M>) internal::Bind(f, internal::Member(member));
  else internal::Bind(f, member);
  return f;
}
/// An integer (int, std::uint64_t, ...).
template <typename S, typename M>
Field<S> Integer(std::string key, M member, std::string unit, Range range, std::string doc) {
  Field<S> f = Number<S>(std::move(key), member, std::move(unit), range, std::move(doc));
  f.kind = Kind::kInteger;
  return f;
}
/// true or false.
template <typename S, typename M>
Field<S> Flag(std::string key, M member, std::string doc) {
  Field<S> f = Number<S>(std::move(key), member, "bool", Range::Any(), std::move(doc));
  f.kind = Kind::kBool;
  return f;
}
/// One of `names`; the member is an enum (or int) whose value is the name's index.
template <typename S, typename M>
Field<S> Choice(std::string key, M member, std::vector<std::string> names, std::string doc) {
  Field<S> f = Number<S>(std::move(key), member, "", Range::Any(), std::move(doc));
  f.kind = Kind::kChoice;
  f.choices = std::move(names);
  return f;
}

/// One of `names`, through functions giving and taking the name's index (a member that is
/// not an enum in the names' order, e.g. a bool or an enum of other values).
template <typename S>
Field<S> Choice(std::string key, std::vector<std::string> names, std::function<int(const S&)> index,
                std::function<void(S&, int)> set_index, std::string doc) {
  Field<S> f;
  f.key = std::move(key);
  f.kind = Kind::kChoice;
  f.choices = std::move(names);
  f.doc = std::move(doc);
  f.get = [index](const S& s) { return static_cast<double>(index(s)); };
  f.set = [set_index](S& s, double v) { set_index(s, static_cast<int>(v)); };
  return f;
}

/// The range check of an IsValid: false for the first field whose value is out of its range
/// (or not finite, or none of its choices), with its key in *key and e.g. "must be in 0..90,
/// got 120" (in file units) in *reason.
template <typename S>
bool CheckFields(const Table<S>& table, const S& s, std::string* key, std::string* reason);
/// The same with "key must be in 0..90, got 120" in *why.
template <typename S>
bool CheckFields(const Table<S>& table, const S& s, std::string* why) {
  std::string key, reason;
  if (CheckFields(table, s, &key, &reason)) return true;
  if (why) *why = key + " " + reason;
  return false;
}

/// One row of docs/parameters.md: the key, its unit, the default, the valid values, the doc.
struct DocRow {
  std::string key, unit, default_value, valid, doc;
};
template <typename S>
std::vector<DocRow> DocRows(const Table<S>& table);
/// The rows as a Markdown table (header included, "\n" after each line).
std::string MarkdownTable(const std::vector<DocRow>& rows);
/// A number as the docs and messages show it (ostream's default: 6 significant digits).
std::string FormatNumber(double v);

// ---- implementation of the templates ----

template <typename S>
bool CheckFields(const Table<S>& table, const S& s, std::string* key, std::string* reason) {
  for (const Field<S>& f : table) {
    if (f.alternative) continue;
    const double v = f.get(s);
    std::string problem;
    if (f.kind == Kind::kChoice) {
      if (!(v >= 0.0 && v < static_cast<double>(f.choices.size()))) problem = "is not one of its choices";
    } else if (f.kind != Kind::kBool && !f.MemberRange().Contains(v)) {
      problem = std::isfinite(v) ? f.range.Requirement() + ", got " + FormatNumber(v * f.scale.to_file)
                                 : "must be finite";
    }
    if (!problem.empty()) {
      if (key) *key = f.key;
      if (reason) *reason = problem;
      return false;
    }
  }
  return true;
}

template <typename S>
std::vector<DocRow> DocRows(const Table<S>& table) {
  const S defaults{};
  std::vector<DocRow> rows;
  for (const Field<S>& f : table) {
    DocRow r;
    r.key = "`" + f.key + "`";
    r.unit = f.unit.empty() ? "–" : f.unit;
    r.doc = f.in_file ? f.doc : f.doc + " (not a scenario key)";
    const double v = f.get(defaults);
    switch (f.kind) {
      case Kind::kBool:
        r.default_value = v != 0.0 ? "true" : "false";
        r.valid = "true, false";
        break;
      case Kind::kChoice: {
        r.default_value = "`" + f.choices.at(static_cast<std::size_t>(v)) + "`";
        for (const auto& c : f.choices) r.valid += (r.valid.empty() ? "`" : ", `") + c + "`";
        break;
      }
      default:
        r.default_value = FormatNumber(v * f.scale.to_file);
        r.valid = f.range.Notation();
        if (f.kind == Kind::kInteger) r.valid += " (integer)";
    }
    if (!f.default_text.empty()) r.default_value = f.default_text;
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace stereodock::params
