// OpenCV FileStorage stereo calibration <-> geometry::StereoRig, with field-level checks.
#include "stereodock/io/calibration_io.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "stereodock/common/check.h"
#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"

namespace stereodock::io {

namespace {

using geometry::CameraIntrinsics;
using geometry::Mat3;
using geometry::Vec3;

constexpr double kRotationTol = 1e-6;
constexpr double kMaxBaselineM = 5.0;

const char* NodeTypeName(const cv::FileNode& n) {
  if (n.isInt()) return "an integer";
  if (n.isReal()) return "a real number";
  if (n.isString()) return "a string";
  if (n.isSeq()) return "a sequence";
  if (n.isMap()) return "a map";
  return "empty";
}

std::string Shape(int rows, int cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

/// An opencv-matrix node read element by element, so that every defect has its own message
/// (cv::FileNode >> cv::Mat would silently read strings as 0 or assert on the size).
struct Matrix {
  int rows = 0, cols = 0;
  std::vector<double> v;  // row-major
  double operator()(int r, int c) const { return v[static_cast<std::size_t>(r * cols + c)]; }
};

class Reader {
 public:
  Reader(const cv::FileStorage& fs, std::string source) : fs_(fs), source_(std::move(source)) {
    std::set<std::string> seen;
    for (const std::string& key : fs_.root().keys())
      if (!seen.insert(key).second) Fail(key, "duplicate node");
  }

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const {
    throw InputError(source_, field, reason);
  }

  cv::FileNode Node(const std::string& name) const {
    const cv::FileNode n = fs_[name];
    if (n.empty() || n.isNone()) Fail(name, "missing node");
    return n;
  }

  int PositiveInt(const std::string& name) const {
    const cv::FileNode n = Node(name);
    if (!n.isInt()) Fail(name, std::string("must be an integer, got ") + NodeTypeName(n));
    const int v = static_cast<int>(n);
    if (v <= 0) Fail(name, "must be positive, got " + std::to_string(v));
    return v;
  }

  Matrix ReadMatrix(const std::string& name) const {
    const cv::FileNode n = Node(name);
    if (!n.isMap())
      Fail(name,
           std::string("must be an opencv-matrix (rows, cols, dt, data), got ") + NodeTypeName(n));
    for (const char* key : {"rows", "cols", "dt", "data"})
      if (n[key].empty() || n[key].isNone())
        Fail(name, std::string("opencv-matrix has no '") + key + "'");
    if (!n["rows"].isInt() || !n["cols"].isInt())
      Fail(name, "opencv-matrix rows and cols must be integers");
    Matrix m;
    m.rows = static_cast<int>(n["rows"]);
    m.cols = static_cast<int>(n["cols"]);
    if (m.rows <= 0 || m.cols <= 0) Fail(name, "opencv-matrix has shape " + Shape(m.rows, m.cols));
    const std::string dt = n["dt"].isString() ? n["dt"].string() : std::string();
    if (dt != "d" && dt != "f")
      Fail(name, "opencv-matrix dt must be 'd' or 'f' (one channel), got '" + dt + "'");
    const cv::FileNode data = n["data"];
    if (!data.isSeq()) Fail(name, "opencv-matrix data must be a sequence");
    const std::size_t expected = static_cast<std::size_t>(m.rows) * m.cols;
    if (data.size() != expected)
      Fail(name, "opencv-matrix data has " + std::to_string(data.size()) + " elements, " +
                     Shape(m.rows, m.cols) + " needs " + std::to_string(expected));
    m.v.reserve(expected);
    int i = 0;
    for (auto it = data.begin(); it != data.end(); ++it, ++i) {
      const cv::FileNode e = *it;
      const std::string where = "data[" + std::to_string(i) + "]";
      if (!e.isInt() && !e.isReal())
        Fail(name, where + " is not a number" +
                       (e.isString() ? " ('" + e.string() + "')" : std::string()));
      const double x = e.isInt() ? static_cast<double>(static_cast<int>(e)) : e.real();
      if (!std::isfinite(x)) Fail(name, where + " is not finite (NaN or inf)");
      m.v.push_back(x);
    }
    return m;
  }

  Matrix ReadShaped(const std::string& name, int rows, int cols) const {
    Matrix m = ReadMatrix(name);
    if (m.rows != rows || m.cols != cols)
      Fail(name, "must be " + Shape(rows, cols) + ", got " + Shape(m.rows, m.cols));
    return m;
  }

  /// A vector given as 1xN or Nx1.
  std::vector<double> ReadVector(const std::string& name) const {
    Matrix m = ReadMatrix(name);
    if (m.rows != 1 && m.cols != 1)
      Fail(name, "must be a 1xN or Nx1 vector, got " + Shape(m.rows, m.cols));
    return m.v;
  }

  /// The optional top-level `distortion_model` (ROS names; "fisheye" is "equidistant").
  std::optional<geometry::DistortionModel> ReadModel() const {
    const cv::FileNode n = fs_["distortion_model"];
    if (n.empty() || n.isNone()) return std::nullopt;
    if (!n.isString())
      Fail("distortion_model", std::string("must be a model name, got ") + NodeTypeName(n));
    const auto m = geometry::ParseDistortionModel(n.string());
    if (!m)
      Fail("distortion_model", "'" + n.string() +
                                   "' is not a supported model (plumb_bob, rational_polynomial, "
                                   "equidistant or its synonym fisheye)");
    return m;
  }

  void ReadCamera(const std::string& k_name, const std::string& d_name,
                  std::optional<geometry::DistortionModel> model, CameraIntrinsics* k) const {
    const Matrix K = ReadShaped(k_name, 3, 3);
    const double tol = 1e-9 * std::max(1.0, std::abs(K(0, 0)));
    if (std::abs(K(1, 0)) > tol || std::abs(K(2, 0)) > tol || std::abs(K(2, 1)) > tol ||
        std::abs(K(2, 2) - 1.0) > 1e-9)
      Fail(k_name, "not of pinhole form [fx 0 cx; 0 fy cy; 0 0 1]");
    if (std::abs(K(0, 1)) > tol) Fail(k_name, "has skew K[0][1] != 0, which is not supported");
    if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0))
      Fail(k_name, "focal lengths fx = K[0][0] and fy = K[1][1] must be positive");
    k->fx = K(0, 0);
    k->fy = K(1, 1);
    k->cx = K(0, 2);
    k->cy = K(1, 2);
    const std::vector<double> D = ReadVector(d_name);
    k->model = model ? *model : ModelOfCount(d_name, D.size());
    const std::string count = "has " + std::to_string(D.size()) + " coefficients";
    switch (k->model) {
      case geometry::DistortionModel::kPlumbBob:
        if (D.size() != 4 && D.size() != 5)
          Fail(d_name, count + "; distortion_model plumb_bob takes 4 or 5 (k1, k2, p1, p2[, k3])");
        break;
      case geometry::DistortionModel::kRational:
        if (D.size() != 8)
          Fail(d_name, count + "; distortion_model rational_polynomial takes 8 (k1, k2, p1, p2, k3, k4, k5, k6)");
        break;
      case geometry::DistortionModel::kFisheye:
        if (D.size() != 4)
          Fail(d_name, count + "; distortion_model " + (fs_["distortion_model"].string()) +
                           " (cv::fisheye) takes 4 (k1, k2, k3, k4)");
        break;
    }
    k->distortion = {};
    for (std::size_t i = 0; i < D.size(); ++i) k->distortion[i] = D[i];
  }

  /// Without `distortion_model`, the count decides: 4 or 5 plumb_bob, 8 rational_polynomial.
  geometry::DistortionModel ModelOfCount(const std::string& d_name, std::size_t n) const {
    if (n == 4 || n == 5) return geometry::DistortionModel::kPlumbBob;
    if (n == 8) return geometry::DistortionModel::kRational;
    const std::string supported =
        "; supported: 4 or 5 (plumb_bob: k1, k2, p1, p2[, k3]), 8 (rational_polynomial: k1, k2, p1, p2, "
        "k3, k4, k5, k6), or 4 with distortion_model: equidistant (fisheye)";
    if (n == 12)
      Fail(d_name, "has 12 coefficients, OpenCV's thin prism model (cv::CALIB_THIN_PRISM_MODEL), which is "
                   "not supported" + supported);
    if (n == 14)
      Fail(d_name, "has 14 coefficients, OpenCV's tilted model (cv::CALIB_TILTED_MODEL), which is not "
                   "supported" + supported);
    Fail(d_name, "has " + std::to_string(n) + " coefficients" + supported);
  }

 private:
  const cv::FileStorage& fs_;
  std::string source_;
};

/// In a YAML calibration, the first node after the %YAML directive (and `---`, blank and
/// comment lines) must start in column 1, as cv::FileStorage writes it. OpenCV 4.6's YAML
/// parser loops forever on some documents whose first top-level key is indented, e.g.
/// "%YAML:1.0\n r: L\n-:--\nm" (found by fuzz/fuzz_calibration); they are refused first.
///
/// Base64 data (`!!binary`) is refused too: the format's matrices are text (`data: [...]`),
/// and OpenCV 4.6 loops forever decoding some malformed base64, e.g.
/// "%YAML:1.\nK:!!binary 0.,950000000000000e+02, 0., 040.,\n" (also found by the fuzzer).
void CheckTopLevelIndent(const std::string& text, const std::string& source) {
  if (text.rfind("%YAML", 0) != 0) return;
  const std::size_t binary = text.find("!!binary");
  if (binary != std::string::npos)
    throw InputError(source, "",
                     "base64 data (!!binary) at line " +
                         std::to_string(1 + std::count(text.begin(), text.begin() + binary, '\n')) +
                         " is not supported; write matrices as text (dt: d, data: [...])");
  std::size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string l = text.substr(pos, end - pos);
    ++line;
    pos = end + 1;
    const std::size_t first = l.find_first_not_of(" \t\r");
    if (first == std::string::npos || l[first] == '#' || l.rfind("%YAML", 0) == 0 ||
        l.rfind("---", 0) == 0)
      continue;
    if (first != 0)
      throw InputError(source, "",
                       "malformed YAML at line " + std::to_string(line) +
                           ": the top-level nodes (image_width, K1, ...) must start in column 1");
    return;
  }
}

/// A scalar that cv::FileStorage may see: a number as OpenCV writes it (digits, sign, point,
/// exponent; .Nan, .Inf), or a name ([A-Za-z_][A-Za-z0-9_]*, e.g. the matrix type `d`).
bool IsName(const std::string& s) {
  static const std::regex name(R"([A-Za-z_][A-Za-z0-9_]*)");
  return !s.empty() && s.size() <= 64 && std::regex_match(s, name);
}

bool IsPlainToken(const std::string& s) {
  static const std::regex number(R"([-+]?(\.[Nn][Aa][Nn]|\.[Ii][Nn][Ff]|[0-9]*\.?[0-9]*([eE][-+]?[0-9]+)?))");
  if (s.empty() || s.size() > 64) return false;
  if (IsName(s)) return true;
  return s.find_first_of("0123456789Nn") != std::string::npos && std::regex_match(s, number);
}

/// Checks the document with yaml-cpp and writes it again in the exact layout that
/// cv::FileStorage itself writes, which is what OpenCV then parses.
///
/// Why: OpenCV 4.6's YAML parser is not robust to malformed text. The fuzzer found it
/// throwing std::length_error and, three times, never returning (an indented top level,
/// base64 data, and a mutated file with a second %YAML line; the last hung a CI run after
/// 17 k inputs). Each was refused by a check of its own; this closes the class instead:
/// OpenCV only ever sees text of the form
///   %YAML:1.0 / --- / name: token / name: [ token, ... ] /
///   name: !!opencv-matrix + 3-space-indented `name: token` and `name: [ token, ... ]` lines,
/// with every token a number or a name (IsPlainToken). Anything else is an InputError that
/// names the line (yaml-cpp's marks) or the node. The OpenCV reader then gives the
/// field-level checks and messages of `Reader`.
std::string CanonicalYaml(const std::string& text, const std::string& source) {
  // yaml-cpp knows `%YAML 1.2`, not OpenCV's `%YAML:1.0`: blank the directive, keeping the
  // line numbering.
  std::string doc = text;
  doc.replace(0, doc.find('\n') == std::string::npos ? doc.size() : doc.find('\n'), "#");
  YAML::Node root;
  try {
    root = YAML::Load(doc);
  } catch (const YAML::Exception& e) {
    throw InputError(source, "",
                     "malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(source, "", "top level must be a map of nodes (image_width, K1, ...)");
  auto line_of = [](const YAML::Node& n) {
    return n.Mark().line >= 0 ? " (line " + std::to_string(n.Mark().line + 1) + ")" : std::string();
  };
  auto key_of = [&](const YAML::Node& k, const std::string& field) {
    if (!k.IsScalar() || !IsName(k.Scalar()))
      throw InputError(source, field, "node names must be plain names (letters, digits, _)" + line_of(k));
    return k.Scalar();
  };
  // A scalar: a plain token, or a quoted one (kept quoted, so "640" stays a string).
  auto scalar = [&](const YAML::Node& v, const std::string& field) -> std::string {
    const std::string& tag = v.Tag();
    if (tag != "?" && tag != "!")
      throw InputError(source, field,
                       (tag.find("binary") != std::string::npos ? std::string("base64 data (!!binary)")
                                                                : "the tag " + tag) +
                           line_of(v) + " is not supported; write matrices as text (dt: d, data: [...])");
    if (!IsPlainToken(v.Scalar()))
      throw InputError(source, field, "'" + v.Scalar().substr(0, 40) + "'" + line_of(v) +
                                          " is neither a number nor a name");
    return tag == "!" ? "\"" + v.Scalar() + "\"" : v.Scalar();
  };
  auto sequence = [&](const YAML::Node& v, const std::string& field) {
    if (v.Tag() != "?" && v.Tag() != "!")
      throw InputError(source, field, "the tag " + v.Tag() + line_of(v) + " is not supported");
    std::string out = "[";
    int i = 0;
    for (auto it = v.begin(); it != v.end(); ++it) {
      const YAML::Node e = *it;
      if (!e.IsScalar())
        throw InputError(source, field, "sequences hold numbers only" + line_of(e));
      out += (i++ > 0 ? ", " : " ") + scalar(e, field);
    }
    return out + " ]";
  };
  // value: a scalar or a sequence (nested lines of a matrix, or a top-level node).
  auto value = [&](const YAML::Node& v, const std::string& field) -> std::string {
    if (v.IsScalar()) return " " + scalar(v, field);
    if (v.IsSequence()) return " " + sequence(v, field);
    throw InputError(source, field, "nested too deep: an opencv-matrix holds rows, cols, dt and data" +
                                        line_of(v));
  };
  std::string out = "%YAML:1.0\n---\n";
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = key_of(it->first, "");
    const YAML::Node v = it->second;
    if (v.IsNull()) continue;  // `key:` with no value reads as a missing node
    if (!v.IsMap()) {
      out += key + ":" + value(v, key) + "\n";
      continue;
    }
    if (v.Tag() == "tag:yaml.org,2002:opencv-matrix") {
      out += key + ": !!opencv-matrix\n";
    } else if (v.Tag() == "?") {
      out += key + ":\n";
    } else {
      throw InputError(source, key, "the tag " + v.Tag() + line_of(v) +
                                        " is not supported (matrices are !!opencv-matrix)");
    }
    for (auto m = v.begin(); m != v.end(); ++m) {
      const std::string sub = key_of(m->first, key);
      if (m->second.IsNull()) continue;
      out += "   " + sub + ":" + value(m->second, key) + "\n";
    }
  }
  return out;
}

cv::FileStorage OpenStorage(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(source, "", "file is empty");
  if (text.rfind("%YAML", 0) != 0)
    throw InputError(source, "",
                     "not an OpenCV FileStorage file in YAML form (the first line must be "
                     "%YAML:1.0; XML and JSON calibrations are not read, docs/fuzzing.md)");
  CheckTopLevelIndent(text, source);
  const std::string canonical = CanonicalYaml(text, source);
  try {
    return cv::FileStorage(canonical, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    // The YAML parser reports "(line): message" in e.func; "Unsupported file storage
    // format" means the content sniffing found neither %YAML, XML nor JSON.
    std::smatch m;
    const std::string func = e.func;
    if (std::regex_match(func, m, std::regex(R"(\((\d+)\): (.*))")))
      throw InputError(source, "", "malformed YAML at line " + m[1].str() + ": " + m[2].str());
    if (e.msg.find("Unsupported file storage format") != std::string::npos)
      throw InputError(source, "",
                       "not an OpenCV FileStorage file (the first line must be %YAML:1.0)");
    throw InputError(source, "", "cannot parse: " + (e.err.empty() ? e.msg : e.err));
  } catch (const std::logic_error& e) {
    // OpenCV 4.6's YAML parser lets some malformed text escape as a standard-library error,
    // e.g. an empty key inside a nested map ("a:\n  b: 1\n  :x") makes it build a string of
    // negative length (std::length_error). Found by fuzz/fuzz_calibration.
    throw InputError(source, "", std::string("malformed YAML (the OpenCV parser failed: ") +
                                     e.what() + ")");
  }
}

}  // namespace

geometry::StereoRig ParseStereoCalibration(const std::string& text, const std::string& source) {
  const cv::FileStorage fs = OpenStorage(text, source);
  if (!fs.isOpened()) throw InputError(source, "", "cannot parse as OpenCV FileStorage");
  if (!fs.root().isMap())
    throw InputError(source, "", "top level must be a map of nodes (image_width, K1, ...)");
  const Reader r(fs, source);
  CameraIntrinsics left, right;
  left.width = right.width = r.PositiveInt("image_width");
  left.height = right.height = r.PositiveInt("image_height");
  const std::optional<geometry::DistortionModel> model = r.ReadModel();
  r.ReadCamera("K1", "D1", model, &left);
  r.ReadCamera("K2", "D2", model, &right);

  const Matrix Rm = r.ReadShaped("R", 3, 3);
  Mat3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = Rm(i, j);
  const double orth = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (orth > kRotationTol) {
    std::ostringstream os;
    os << "not a rotation: |R^T R - I| = " << orth << " exceeds " << kRotationTol;
    r.Fail("R", os.str());
  }
  const double det = R.determinant();
  if (std::abs(det - 1.0) > kRotationTol) {
    std::ostringstream os;
    os << "not a rotation: det(R) = " << det << ", expected +1";
    r.Fail("R", os.str());
  }

  const std::vector<double> Tv = r.ReadVector("T");
  if (Tv.size() != 3) r.Fail("T", "must have 3 elements, got " + std::to_string(Tv.size()));
  const Vec3 T(Tv[0], Tv[1], Tv[2]);
  if (!(T.norm() > 0.0)) r.Fail("T", "is zero: the two cameras coincide");
  if (T.norm() > kMaxBaselineM) {
    std::ostringstream os;
    os << "baseline |T| = " << T.norm() << " m is implausible; T must be in metres "
       << "(was the calibration target measured in millimetres?)";
    r.Fail("T", os.str());
  }
  std::string why;
  if (!left.IsValid(&why)) r.Fail("K1", why);
  if (!right.IsValid(&why)) r.Fail("K2", why);
  return geometry::StereoRig(left, right, R, T);
}

geometry::StereoRig LoadStereoCalibration(const std::string& path) {
  return ParseStereoCalibration(ReadFileBytes(path), path);
}

std::string FormatStereoCalibration(const geometry::StereoRig& rig) {
  const auto& kl = rig.camera(geometry::Side::kLeft).intrinsics();
  const auto& kr = rig.camera(geometry::Side::kRight).intrinsics();
  STEREODOCK_CHECK_MSG(kl.width == kr.width && kl.height == kr.height,
                       "the calibration format has one image size for both cameras");
  // One distortion_model for both cameras: a plumb_bob camera beside a rational one is
  // written as rational_polynomial (the same lens with k4 = k5 = k6 = 0); a fisheye beside a
  // radial-tangential camera has no common model.
  using geometry::DistortionModel;
  DistortionModel model = kl.model;
  if (kl.model != kr.model) {
    STEREODOCK_CHECK_MSG(kl.model != DistortionModel::kFisheye && kr.model != DistortionModel::kFisheye,
                         "the calibration format has one distortion model for both cameras");
    model = DistortionModel::kRational;
  }
  const int n = geometry::DistortionCoefficientCount(model);
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  auto K = [](const CameraIntrinsics& k) -> cv::Mat {
    return (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
  };
  auto D = [n](const CameraIntrinsics& k) {
    cv::Mat d(1, n, CV_64F);
    for (int i = 0; i < n; ++i) d.at<double>(0, i) = k.distortion[static_cast<std::size_t>(i)];
    return d;
  };
  cv::Mat R(3, 3, CV_64F), T(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R.at<double>(i, j) = rig.R_R_L()(i, j);
    T.at<double>(i, 0) = rig.t_R_L()(i);
  }
  fs << "image_width" << kl.width << "image_height" << kl.height;
  fs << "distortion_model" << geometry::DistortionModelName(model);
  fs << "K1" << K(kl) << "D1" << D(kl) << "K2" << K(kr) << "D2" << D(kr);
  fs << "R" << R << "T" << T;
  return fs.releaseAndGetString();
}

void SaveStereoCalibration(const std::string& path, const geometry::StereoRig& rig) {
  WriteFileBytes(path, FormatStereoCalibration(rig));
}

}  // namespace stereodock::io
