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
