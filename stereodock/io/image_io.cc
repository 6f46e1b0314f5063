// Image loading with structural truncation checks, and saving via cv::imencode.
#include "stereodock/io/image_io.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <utility>
#include <vector>

#include "stereodock/common/errors.h"
#include "stereodock/io/file_util.h"

namespace stereodock::io {

namespace {

const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

std::uint32_t BigEndian32(const std::string& b, std::size_t pos) {
  return (std::uint32_t(static_cast<unsigned char>(b[pos])) << 24) |
         (std::uint32_t(static_cast<unsigned char>(b[pos + 1])) << 16) |
         (std::uint32_t(static_cast<unsigned char>(b[pos + 2])) << 8) |
         std::uint32_t(static_cast<unsigned char>(b[pos + 3]));
}

bool IsPng(const std::string& b) {
  return b.size() >= 8 &&
         std::equal(kPngSignature, kPngSignature + 8, b.begin(),
                    [](unsigned char s, char c) { return s == static_cast<unsigned char>(c); });
}

bool IsJpeg(const std::string& b) {
  return b.size() >= 3 && static_cast<unsigned char>(b[0]) == 0xFF &&
         static_cast<unsigned char>(b[1]) == 0xD8 && static_cast<unsigned char>(b[2]) == 0xFF;
}

/// Walks the PNG chunk list (length, type, data, CRC) up to IEND. CRCs are left to libpng.
std::string PngProblem(const std::string& b) {
  std::size_t pos = 8;
  bool first = true;
  std::string last = "signature";
  while (true) {
    if (pos + 12 > b.size())
      return "truncated PNG: file ends at byte " + std::to_string(b.size()) + " after " + last +
             ", before the IEND chunk";
    const std::uint32_t len = BigEndian32(b, pos);
    const std::string type = b.substr(pos + 4, 4);
    if (!std::all_of(type.begin(), type.end(),
                     [](char c) { return std::isalpha(static_cast<unsigned char>(c)); }))
      return "corrupt PNG: invalid chunk type at byte " + std::to_string(pos + 4);
    if (first && type != "IHDR") return "corrupt PNG: first chunk is '" + type + "', not IHDR";
    first = false;
    if (len > 0x7FFFFFFFu || pos + 12 + std::size_t(len) > b.size())
      return "truncated PNG: chunk '" + type + "' at byte " + std::to_string(pos) + " needs " +
             std::to_string(len) + " data bytes, the file ends at byte " + std::to_string(b.size());
    if (type == "IEND") return "";
    last = "chunk '" + type + "' at byte " + std::to_string(pos);
    pos += 12 + std::size_t(len);
  }
}

/// A JPEG ends with the EOI marker FF D9; some writers pad a few bytes after it. FF D9 cannot
/// occur inside entropy-coded data (a data byte FF is always followed by 00 or RSTn).
std::string JpegProblem(const std::string& b) {
  const std::size_t from = b.size() > 32 ? b.size() - 32 : 0;
  const std::size_t eoi = b.rfind("\xFF\xD9");
  if (eoi != std::string::npos && eoi >= from) return "";
  return "truncated JPEG: no end-of-image marker (FF D9) at the end of the file";
}

/// Decoded images above this many pixels are refused before decoding: the header's size is
/// all an attacker needs to make cv::imdecode allocate up to 1 Gpx (OpenCV's own limit) for a
/// file of a few hundred bytes. 2^26 px is 8192x8192, far above any camera of the rig.
constexpr std::uint64_t kMaxImagePixels = std::uint64_t(1) << 26;

std::uint32_t BigEndian16(const std::string& b, std::size_t pos) {
  return (std::uint32_t(static_cast<unsigned char>(b[pos])) << 8) |
         std::uint32_t(static_cast<unsigned char>(b[pos + 1]));
}

/// Width and height from the header of a structurally intact PNG (IHDR) or JPEG (the first
/// SOFn segment before SOS); {0, 0} when the header does not give them (imdecode then fails).
std::pair<std::uint64_t, std::uint64_t> HeaderSize(const std::string& b) {
  if (IsPng(b)) {
    if (b.size() < 24 || BigEndian32(b, 8) < 8) return {0, 0};
    return {BigEndian32(b, 16), BigEndian32(b, 20)};
  }
  std::size_t pos = 2;  // after SOI
  while (pos + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[pos]) != 0xFF) return {0, 0};
    const unsigned m = static_cast<unsigned char>(b[pos + 1]);
    if (m == 0xFF) {  // fill byte
      ++pos;
      continue;
    }
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD7)) {  // segments without a length
      pos += 2;
      continue;
    }
    if (m == 0xD9 || m == 0xDA) return {0, 0};  // EOI or SOS before any SOF
    const std::size_t len = BigEndian16(b, pos + 2);
    if (len < 2) return {0, 0};
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      if (pos + 9 > b.size()) return {0, 0};
      return {BigEndian16(b, pos + 7), BigEndian16(b, pos + 5)};  // X, then Y
    }
    pos += 2 + len;
  }
  return {0, 0};
}

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

}  // namespace

std::string ImageStructureProblem(const std::string& bytes) {
  if (IsPng(bytes)) return PngProblem(bytes);
  if (IsJpeg(bytes)) return JpegProblem(bytes);
  return "not a PNG or JPEG image (unrecognised file signature)";
}

cv::Mat LoadColorImage(const std::string& path) {
  return DecodeColorImage(ReadFileBytes(path), path);
}

cv::Mat DecodeColorImage(const std::string& bytes, const std::string& path) {
  if (bytes.empty()) throw InputError(path, "format", "file is empty");
  const std::string problem = ImageStructureProblem(bytes);
  if (!problem.empty()) throw InputError(path, "format", problem);
  const auto [w, h] = HeaderSize(bytes);
  if (w * h > kMaxImagePixels)
    throw InputError(path, "image size",
                     std::to_string(w) + "x" + std::to_string(h) + " in the file header exceeds " +
                         std::to_string(kMaxImagePixels) + " pixels (8192x8192); refused before "
                         "decoding");
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                         const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path, "format", "cannot decode: " + e.err);
  }
  if (image.empty()) throw InputError(path, "format", "cannot decode (corrupt image data)");
  if (image.depth() != CV_8U)
    throw InputError(path, "depth",
                     "image is not 8 bits per channel; an 8-bit colour image is required");
  if (image.channels() != 3) {
    const int c = image.channels();
    const std::string what = c == 1 ? " (greyscale)" : c == 4 ? " (with alpha)" : "";
    throw InputError(path, "channels",
                     "image has " + std::to_string(c) + " channel" + (c == 1 ? "" : "s") + what +
                         "; a 3-channel colour image is required (the hue masks need colour)");
  }
  return image;
}

namespace {

/// LoadStereoPair's size checks on two decoded images.
StereoPair CheckPair(StereoPair p, const std::string& left_path, const std::string& right_path,
                     const geometry::StereoRig& rig) {
  if (p.left.size() != p.right.size())
    throw InputError(right_path, "image size",
                     SizeText(p.right) + " differs from the left image " + left_path + " (" +
                         SizeText(p.left) + ")");
  if (p.left.cols != rig.width() || p.left.rows != rig.height())
    throw InputError(left_path, "image size",
                     SizeText(p.left) + ", but the calibration expects " +
                         std::to_string(rig.width()) + "x" + std::to_string(rig.height()) +
                         " (image_width x image_height)");
  return p;
}

}  // namespace

StereoPair LoadStereoPair(const std::string& left_path, const std::string& right_path,
                          const geometry::StereoRig& rig) {
  StereoPair p;
  p.left = LoadColorImage(left_path);
  p.right = LoadColorImage(right_path);
  return CheckPair(std::move(p), left_path, right_path, rig);
}

StereoPair DecodeStereoPair(const std::string& left_bytes, const std::string& right_bytes,
                            const std::string& left_name, const std::string& right_name,
                            const geometry::StereoRig& rig) {
  StereoPair p;
  p.left = DecodeColorImage(left_bytes, left_name);
  p.right = DecodeColorImage(right_bytes, right_name);
  return CheckPair(std::move(p), left_name, right_name, rig);
}

void SaveImage(const std::string& path, const cv::Mat& image, const std::string& field) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext.empty()) throw InputError(path, field, "no file extension (use .png)");
  std::vector<unsigned char> buf;
  try {
    if (!cv::imencode(ext, image, buf))
      throw InputError(path, field, "cannot encode the image as " + ext);
  } catch (const cv::Exception&) {
    throw InputError(path, field, "unsupported image format '" + ext + "' (use .png)");
  }
  WriteFileBytes(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()),
                 field);
}

}  // namespace stereodock::io
