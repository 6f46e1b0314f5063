// Reading a validation set's truth.json.
#include "stereodock/io/validation_truth.h"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"

namespace stereodock::io {

namespace {

using Json = nlohmann::json;

/// "line L, column C" of the 1-based byte offset `byte` in `text`.
std::string LineColumn(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

bool IsName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

/// Reads the members of one case; `at` is its field path ("cases[3]").
class CaseReader {
 public:
  CaseReader(const Json& j, std::string at, const std::string& source)
      : j_(j), at_(std::move(at)), source_(source) {}

  InputError Fail(const std::string& field, const std::string& reason) const {
    return InputError(source_, field.empty() ? at_ : at_ + "." + field, reason);
  }

  const Json& Member(const Json& object, const std::string& key, const std::string& path) const {
    if (!object.contains(key)) throw Fail(path, "missing");
    return object.at(key);
  }

  std::string Name(const std::string& key) const {
    const Json& v = Member(j_, key, key);
    if (!v.is_string() || !IsName(v.get<std::string>()))
      throw Fail(key, "must be a name of letters, digits, '_', '-' or '.'");
    return v.get<std::string>();
  }

  std::vector<std::string> Names(const std::string& key) const {
    const Json& v = Member(j_, key, key);
    if (!v.is_array()) throw Fail(key, "must be an array of names");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string() || !IsName(v[i].get<std::string>()))
        throw Fail(key + "[" + std::to_string(i) + "]", "must be a name of letters, digits, '_', '-' or '.'");
      out.push_back(v[i].get<std::string>());
    }
    return out;
  }

  /// `n` finite numbers at `v` (field path `path`).
  std::vector<double> Numbers(const Json& v, std::size_t n, const std::string& path) const {
    if (!v.is_array() || v.size() != n)
      throw Fail(path, "must be an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string at = path + "[" + std::to_string(i) + "]";
      if (!v[i].is_number()) throw Fail(at, "is not a number");
      out.push_back(v[i].get<double>());
      if (!std::isfinite(out.back())) throw Fail(at, "is not finite");
    }
    return out;
  }

  geometry::Isometry3 Pose() const {
    const Json& h = Member(j_, "H_T_M", "H_T_M");
    if (!h.is_object()) throw Fail("H_T_M", "must be an object with position_m and rotation_matrix");
    const std::vector<double> p = Numbers(Member(h, "position_m", "H_T_M.position_m"), 3, "H_T_M.position_m");
    const std::string rpath = "H_T_M.rotation_matrix";
    const Json& rj = Member(h, "rotation_matrix", rpath);
    if (!rj.is_array() || rj.size() != 3) throw Fail(rpath, "must be 3 rows of 3 numbers");
    geometry::Mat3 R;
    for (int r = 0; r < 3; ++r) {
      const std::vector<double> row = Numbers(rj[static_cast<std::size_t>(r)], 3, rpath + "[" + std::to_string(r) + "]");
      for (int c = 0; c < 3; ++c) R(r, c) = row[static_cast<std::size_t>(c)];
    }
    const double off = (R.transpose() * R - geometry::Mat3::Identity()).cwiseAbs().maxCoeff();
    if (!(off <= 1e-6)) throw Fail(rpath, "is not orthonormal (|R^T R - I| = " + FormatDouble(off) + ")");
    if (!(R.determinant() > 0.0)) throw Fail(rpath, "has determinant -1 (a reflection, not a rotation)");
    return geometry::MakeIsometry(R, geometry::Vec3(p[0], p[1], p[2]));
  }

 private:
  const Json& j_;
  std::string at_;
  const std::string& source_;
};

}  // namespace

std::vector<ValidationCase> ParseValidationTruth(const std::string& text, const std::string& source) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(source, LineColumn(text, e.byte), "not valid JSON");
  } catch (const Json::exception& e) {  // e.g. a number beyond a double's range
    throw InputError(source, "(JSON)", e.what());
  }
  if (!j.is_object()) throw InputError(source, "(top level)", "must be a JSON object with \"cases\"");
  if (!j.contains("cases")) throw InputError(source, "cases", "missing");
  const Json& cases = j.at("cases");
  if (!cases.is_array() || cases.empty()) throw InputError(source, "cases", "must be a non-empty array");
  std::vector<ValidationCase> out;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string at = "cases[" + std::to_string(i) + "]";
    if (!cases[i].is_object()) throw InputError(source, at, "must be an object");
    const CaseReader reader(cases[i], at, source);
    ValidationCase c;
    c.id = reader.Name("id");
    if (c.id == "." || c.id == "..") throw reader.Fail("id", "must name a folder below the set");
    if (!ids.insert(c.id).second) throw reader.Fail("id", "'" + c.id + "' is listed twice");
    c.condition = reader.Name("condition");
    c.tags = reader.Names("tags");
    c.H_T_M = reader.Pose();
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<ValidationCase> LoadValidationTruth(const std::string& path) {
  return ParseValidationTruth(ReadFileBytes(path), path);
}

}  // namespace stereodock::io
