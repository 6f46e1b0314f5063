// Field tables: an options struct's parameters declared once, beside the struct, as rows of
// (key, member, unit, range, doc), the default being the default-constructed struct's value.
// The YAML reader and the resolved-scenario writer (io/field_yaml.h), the range checks of
// IsValid (CheckFields) and the rows of docs/parameters.md (MarkdownRows) are all made from
// the one table, so that they cannot disagree. A key's value in a file may be in other units
// than the member (yaw_deg in the file, yaw_rad in the struct): the row holds both factors.
// Besides numbers, flags and choices a row may be a text, a fixed-size list of numbers
// ([x, y, z]), a nested map (its own rows, of the struct or of one of its members) or a list
// of records (maps described by a table of the record's type); any row may be required or
// written only under a condition (docs/parameters.md "How the tables are made").
#pragma once

#include <any>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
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
  /// File value = member / to_member (not member × to_file): the last bit as the scenario
  /// writer had it before its sections were tables (the resolved files stay byte-identical).
  bool divide_to_file = false;
  double ToFile(double member) const { return divide_to_file ? member / to_member : member * to_file; }
};
inline constexpr Scale kDegrees{M_PI / 180.0, 180.0 / M_PI};  ///< deg in the file, rad in the struct
/// deg in the file, rad in the struct, the file value rad / (π/180) (the poses, pushes, mismatch).
inline constexpr Scale kDegreesDivided{M_PI / 180.0, 180.0 / M_PI, true};
inline constexpr Scale kMillis{1e-3, 1e3};                    ///< ms in the file, s in the struct
inline constexpr Scale kPercent{1e-2, 1e2};                   ///< % in the file, a fraction in the struct

enum class Kind {
  kNumber,
  kInteger,
  kBool,
  kChoice,
  kText,     ///< a string
  kVector,   ///< a list of `size` numbers, each in `range`
  kMap,      ///< a nested map: the rows of `map`
  kRecords,  ///< a list of maps, each a record described by `records`
};

template <typename S>
struct Field;
template <typename S>
using Table = std::vector<Field<S>>;

/// The records of a kRecords row of S, of a type R erased into std::any (a std::any holds an R;
/// the record table's rows take it).
template <typename S>
struct RecordList {
  std::vector<Field<std::any>> fields;                  ///< the table of one record
  std::function<std::any()> make;                       ///< a record before its keys are read
  std::function<std::vector<std::any>(const S&)> get;  ///< the records of S, in order
  std::function<void(S&, std::vector<std::any>)> set;  ///< replaces them
  /// After a record's keys are read, before it is added: checks across its keys (and S), may
  /// complete it; false with the record's key (or "") and the reason.
  std::function<bool(const S&, std::any&, std::string* key, std::string* reason)> finish;
};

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
  bool required = false;     ///< a file must give the key (else `missing`)
  std::string missing = "missing";
  /// When set: the key is written only where it is true (e.g. an optional seed, the keys of
  /// one push axis).
  std::function<bool(const S&)> written_if;
  std::function<double(const S&)> get;
  std::function<void(S&, double)> set;
  // kText
  std::function<std::string(const S&)> get_text;
  std::function<void(S&, const std::string&)> set_text;
  // kVector: `size` numbers; `shape` names them in messages and docs, e.g. "[x, y, z]"
  std::size_t size = 0;
  std::string shape;
  std::function<std::vector<double>(const S&)> get_vector;
  std::function<void(S&, const std::vector<double>&)> set_vector;
  // kMap: the nested map's rows, on S (a member's rows lifted onto S by Map()); `reset`, when
  // set, runs before a present map's keys are read (a pose starts from the identity).
  std::shared_ptr<const std::vector<Field<S>>> map;
  std::function<void(S&)> reset;
  // kRecords
  std::shared_ptr<const RecordList<S>> records;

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
  /// `hint`: what the message of a missing key adds, e.g. "(vehicle start: position_m, yaw_deg)";
  /// without it the message names the map's line.
  Field Required(std::string hint = "") && {
    required = true;
    if (!hint.empty()) missing += " " + hint;
    return std::move(*this);
  }
  Field WrittenIf(std::function<bool(const S&)> when) && {
    written_if = std::move(when);
    return std::move(*this);
  }
  /// A kMap row: `fn` runs before a present map's keys are read.
  Field ResetBy(std::function<void(S&)> fn) && {
    reset = std::move(fn);
    return std::move(*this);
  }
  Field DefaultText(std::string text) && {
    default_text = std::move(text);
    return std::move(*this);
  }
};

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

namespace internal {
// The row `f` of a T reached from S by `access` (S& -> T&, const S& -> const T&): the same key,
// kind and docs, its functions composed with `access`.
template <typename S, typename T, typename Access>
Field<S> Lift(const Field<T>& f, Access access) {
  Field<S> g;
  g.key = f.key;
  g.kind = f.kind;
  g.unit = f.unit;
  g.range = f.range;
  g.scale = f.scale;
  g.choices = f.choices;
  g.doc = f.doc;
  g.in_file = f.in_file;
  g.alternative = f.alternative;
  g.default_text = f.default_text;
  g.required = f.required;
  g.missing = f.missing;
  g.size = f.size;
  g.shape = f.shape;
  if (f.written_if) g.written_if = [h = f.written_if, access](const S& s) { return h(access(s)); };
  if (f.get) g.get = [h = f.get, access](const S& s) { return h(access(s)); };
  if (f.set) g.set = [h = f.set, access](S& s, double v) { h(access(s), v); };
  if (f.get_text) g.get_text = [h = f.get_text, access](const S& s) { return h(access(s)); };
  if (f.set_text) g.set_text = [h = f.set_text, access](S& s, const std::string& v) { h(access(s), v); };
  if (f.get_vector) g.get_vector = [h = f.get_vector, access](const S& s) { return h(access(s)); };
  if (f.set_vector) g.set_vector = [h = f.set_vector, access](S& s, const std::vector<double>& v) { h(access(s), v); };
  if (f.reset) g.reset = [h = f.reset, access](S& s) { h(access(s)); };
  if (f.map) {
    auto rows = std::make_shared<std::vector<Field<S>>>();
    for (const Field<T>& x : *f.map) rows->push_back(Lift<S>(x, access));
    g.map = std::move(rows);
  }
  if (f.records) {
    auto r = std::make_shared<RecordList<S>>();
    r->fields = f.records->fields;
    r->make = f.records->make;
    r->get = [h = f.records->get, access](const S& s) { return h(access(s)); };
    r->set = [h = f.records->set, access](S& s, std::vector<std::any> v) { h(access(s), std::move(v)); };
    if (f.records->finish)
      r->finish = [h = f.records->finish, access](const S& s, std::any& a, std::string* k, std::string* why) {
        return h(access(s), a, k, why);
      };
    g.records = std::move(r);
  }
  return g;
}
template <typename S, typename T, typename Access>
std::vector<Field<S>> LiftAll(const std::vector<Field<T>>& rows, Access access) {
  std::vector<Field<S>> out;
  for (const Field<T>& f : rows) out.push_back(Lift<S>(f, access));
  return out;
}
template <typename S, typename M>
auto Access(M member) {
  if constexpr (std::is_member_object_pointer_v<M>) return Member(member);
  else return member;
}
}  // namespace internal

/// A real number got and set through functions, in member units (a value that is no member,
/// e.g. the yaw of a pose).
template <typename S>
Field<S> Computed(std::string key, std::string unit, Range range, std::function<double(const S&)> get,
                  std::function<void(S&, double)> set, std::string doc) {
  Field<S> f;
  f.key = std::move(key);
  f.unit = std::move(unit);
  f.range = range;
  f.doc = std::move(doc);
  f.get = std::move(get);
  f.set = std::move(set);
  return f;
}

/// The rows of a member T of S (pointer to member or lambda) as rows of S, e.g. a record's
/// time window among the record's own rows.
template <typename S, typename M, typename T>
Table<S> Lifted(M member, const Table<T>& rows) {
  return internal::LiftAll<S>(rows, internal::Access<S>(member));
}

/// A text (std::string member).
template <typename S, typename M>
Field<S> Text(std::string key, M member, std::string doc) {
  Field<S> f;
  f.key = std::move(key);
  f.kind = Kind::kText;
  f.unit = "text";
  f.doc = std::move(doc);
  auto access = internal::Access<S>(member);
  f.get_text = [access](const S& s) { return std::string(access(s)); };
  f.set_text = [access](S& s, const std::string& v) { access(s) = v; };
  return f;
}

/// A fixed-size list of numbers (an Eigen vector member, e.g. geometry::Vec3), each in `range`;
/// `shape` names the elements, e.g. "[x, y, z]".
template <typename S, typename M>
Field<S> Vector(std::string key, M member, std::string unit, Range range, std::string shape, std::string doc) {
  Field<S> f;
  f.key = std::move(key);
  f.kind = Kind::kVector;
  f.unit = std::move(unit);
  f.range = range;
  f.shape = std::move(shape);
  f.doc = std::move(doc);
  auto access = internal::Access<S>(member);
  using V = std::remove_cvref_t<decltype(access(std::declval<S&>()))>;
  f.size = static_cast<std::size_t>(V::RowsAtCompileTime);
  f.get_vector = [access](const S& s) {
    const V& v = access(s);
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  f.set_vector = [access](S& s, const std::vector<double>& v) {
    for (std::size_t k = 0; k < v.size(); ++k) access(s)[static_cast<std::ptrdiff_t>(k)] = v[k];
  };
  return f;
}

/// A nested map whose rows are S's own (a file's grouping of members, e.g. `faults:`).
template <typename S>
Field<S> Group(std::string key, Table<S> rows, std::string doc) {
  Field<S> f;
  f.key = std::move(key);
  f.kind = Kind::kMap;
  f.doc = std::move(doc);
  f.map = std::make_shared<const Table<S>>(std::move(rows));
  return f;
}

/// A nested map of the member T of S (pointer to member or lambda), with T's table `rows`.
template <typename S, typename M, typename T>
Field<S> Map(std::string key, M member, const Table<T>& rows, std::string doc) {
  return Group<S>(std::move(key), internal::LiftAll<S>(rows, internal::Access<S>(member)), std::move(doc));
}

/// A list of records R with the table `rows`, got and set through functions (a list stored in
/// another form than std::vector<R>); `make` gives a record before its keys are read (default:
/// R{}), `finish` checks and completes it after (see RecordList).
template <typename S, typename R>
Field<S> Records(std::string key, const Table<R>& rows, std::function<std::vector<R>(const S&)> get,
                 std::function<void(S&, std::vector<R>)> set, std::string doc,
                 std::function<bool(const S&, R&, std::string*, std::string*)> finish = {},
                 std::function<R()> make = {}) {
  Field<S> f;
  f.key = std::move(key);
  f.kind = Kind::kRecords;
  f.doc = std::move(doc);
  auto list = std::make_shared<RecordList<S>>();
  list->fields = internal::LiftAll<std::any>(rows, [](auto& a) -> auto& { return *std::any_cast<R>(&a); });
  list->make = [make]() { return make ? std::any(make()) : std::any(R{}); };
  list->get = [get](const S& s) {
    std::vector<std::any> out;
    for (R& r : get(s)) out.emplace_back(std::move(r));
    return out;
  };
  list->set = [set](S& s, std::vector<std::any> v) {
    std::vector<R> rs;
    for (std::any& a : v) rs.push_back(std::any_cast<R>(std::move(a)));
    set(s, std::move(rs));
  };
  if (finish)
    list->finish = [finish](const S& s, std::any& a, std::string* k, std::string* why) {
      return finish(s, *std::any_cast<R>(&a), k, why);
    };
  f.records = std::move(list);
  return f;
}

/// A list of records: the member std::vector<R> of S.
template <typename S, typename R, typename M>
Field<S> Records(std::string key, M member, const Table<R>& rows, std::string doc,
                 std::function<bool(const S&, R&, std::string*, std::string*)> finish = {},
                 std::function<R()> make = {}) {
  auto access = internal::Access<S>(member);
  return Records<S, R>(
      std::move(key), rows, [access](const S& s) { return std::vector<R>(access(s)); },
      [access](S& s, std::vector<R> v) { access(s) = std::move(v); }, std::move(doc), std::move(finish),
      std::move(make));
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

namespace internal {
// "[i]" + rest and "." + key, out of line: GCC 12 warns falsely (-Wrestrict) on these inlined.
std::string Indexed(std::size_t i, const std::string& rest);
std::string Dotted(const std::string& key);
}  // namespace internal

// ---- implementation of the templates ----

template <typename S>
bool CheckFields(const Table<S>& table, const S& s, std::string* key, std::string* reason) {
  auto fail = [&](const std::string& k, const std::string& problem) {
    if (key) *key = k;
    if (reason) *reason = problem;
    return false;
  };
  auto out_of_range = [](const Field<S>& f, double v) -> std::string {
    if (f.MemberRange().Contains(v)) return "";
    return std::isfinite(v) ? f.range.Requirement() + ", got " + FormatNumber(f.scale.ToFile(v)) : "must be finite";
  };
  for (const Field<S>& f : table) {
    if (f.alternative || (f.written_if && !f.written_if(s))) continue;
    std::string problem, sub_key;
    switch (f.kind) {
      case Kind::kBool:
      case Kind::kText: break;
      case Kind::kChoice: {
        const double v = f.get(s);
        if (!(v >= 0.0 && v < static_cast<double>(f.choices.size()))) problem = "is not one of its choices";
        break;
      }
      case Kind::kVector: {
        const std::vector<double> v = f.get_vector(s);
        for (std::size_t k = 0; k < v.size() && problem.empty(); ++k)
          if (problem = out_of_range(f, v[k]); !problem.empty()) sub_key = internal::Indexed(k, "");
        break;
      }
      case Kind::kMap:
        if (!CheckFields(*f.map, s, &sub_key, &problem)) sub_key = internal::Dotted(sub_key);
        break;
      case Kind::kRecords: {
        const std::vector<std::any> rs = f.records->get(s);
        for (std::size_t i = 0; i < rs.size() && problem.empty(); ++i)
          if (!CheckFields(f.records->fields, rs[i], &sub_key, &problem))
            sub_key = internal::Indexed(i, internal::Dotted(sub_key));
        break;
      }
      default: problem = out_of_range(f, f.get(s));
    }
    if (!problem.empty()) return fail(f.key + sub_key, problem);
  }
  return true;
}

namespace internal {
// The docs' rows of `table` at `defaults`, their keys after `prefix` (a nested map's rows are
// `map.key`, a record's `list[].key`).
template <typename S>
void AppendDocRows(const Table<S>& table, const S& defaults, const std::string& prefix, std::vector<DocRow>* rows) {
  for (const Field<S>& f : table) {
    DocRow r;
    r.key = "`" + prefix + f.key + "`";
    r.unit = f.unit.empty() ? "–" : f.unit;
    r.doc = f.in_file ? f.doc : f.doc + " (not a scenario key)";
    switch (f.kind) {
      case Kind::kBool:
        r.default_value = f.get(defaults) != 0.0 ? "true" : "false";
        r.valid = "true, false";
        break;
      case Kind::kChoice: {
        r.default_value = "`" + f.choices.at(static_cast<std::size_t>(f.get(defaults))) + "`";
        for (const auto& c : f.choices) r.valid += (r.valid.empty() ? "`" : ", `") + c + "`";
        break;
      }
      case Kind::kText: {
        const std::string t = f.get_text(defaults);
        r.default_value = t.empty() ? "\"\"" : "`" + t + "`";
        r.valid = "text";
        break;
      }
      case Kind::kVector: {
        for (double v : f.get_vector(defaults))
          r.default_value += (r.default_value.empty() ? "[" : ", ") + FormatNumber(f.scale.ToFile(v));
        r.default_value += "]";
        r.valid = std::to_string(f.size) + " numbers " + f.shape + ", each " + f.range.Notation();
        break;
      }
      case Kind::kMap:
      case Kind::kRecords:
        r.unit = "–";
        r.default_value = f.kind == Kind::kMap ? "" : "[]";
        r.valid = f.kind == Kind::kMap ? "a map: the `" + prefix + f.key + ".` rows" : "a list of maps: the `" + prefix +
                                                                                         f.key + "[].` rows";
        break;
      default:
        r.default_value = FormatNumber(f.scale.ToFile(f.get(defaults)));
        r.valid = f.range.Notation();
        if (f.kind == Kind::kInteger) r.valid += " (integer)";
    }
    if (f.required) r.default_value = "required";
    if (!f.default_text.empty()) r.default_value = f.default_text;
    rows->push_back(std::move(r));
    if (f.kind == Kind::kMap) AppendDocRows(*f.map, defaults, prefix + f.key + ".", rows);
    if (f.kind == Kind::kRecords)
      AppendDocRows(f.records->fields, f.records->make(), prefix + f.key + "[].", rows);
  }
}
}  // namespace internal

template <typename S>
std::vector<DocRow> DocRows(const Table<S>& table) {
  std::vector<DocRow> rows;
  internal::AppendDocRows(table, S{}, "", &rows);
  return rows;
}

}  // namespace stereodock::params
