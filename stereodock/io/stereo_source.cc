// Stereo frames from recordings (video files, image sequences) and live cameras.
#include "stereodock/io/stereo_source.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "stereodock/common/errors.h"

namespace stereodock::io {

namespace {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One stream: an image sequence, a video (file or URL) or a camera.
struct Stream {
  enum class Kind { kSequence, kVideo, kCamera } kind = Kind::kVideo;
  std::string name;    // as given
  std::string option;  // --left, --right or --sbs
  cv::VideoCapture cap;
  bool ended = false;

  std::string PathAt(long i) const {
    // The pattern was checked by IsSequencePattern: one integer conversion, so the
    // argument list matches. -Wformat-nonliteral does not apply to a checked pattern.
    std::vector<char> buf(name.size() + 32);
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    std::snprintf(buf.data(), buf.size(), name.c_str(), static_cast<int>(i));
#pragma GCC diagnostic pop
    return buf.data();
  }
};

void Open(Stream* s, const std::string& name, const std::string& option, long first_index) {
  s->name = name;
  s->option = option;
  const int cam = CameraIndex(name);
  if (cam >= 0) {
    s->kind = Stream::Kind::kCamera;
    // V4L2 where the build has it: CAP_ANY would also probe other camera APIs (USB
    // enumeration that leaks, per LeakSanitizer).
    const int api = cv::videoio_registry::hasBackend(cv::CAP_V4L2) ? cv::CAP_V4L2 : cv::CAP_ANY;
    if (!s->cap.open(cam, api)) throw InputError(name, option, "cannot open camera " + std::to_string(cam));
    s->cap.set(cv::CAP_PROP_BUFFERSIZE, 1);  // the newest frame, not a queue of old ones (where supported)
    return;
  }
  if (IsSequencePattern(name)) {
    s->kind = Stream::Kind::kSequence;
    const std::string first = s->PathAt(first_index);
    if (!std::filesystem::exists(first))
      throw InputError(name, option, "image sequence: its first image " + first + " does not exist");
    return;
  }
  if (name.find('%') != std::string::npos)
    throw InputError(name, option, "a '%' but not one integer conversion: an image sequence is a pattern like dir/left_%04d.png");
  s->kind = Stream::Kind::kVideo;
  if (name.find("://") == std::string::npos && !std::filesystem::exists(name))
    throw InputError(name, option, "file not found");
  // FFmpeg where the build has it (Debian's does): CAP_ANY would hand a file it cannot
  // read on to every other backend, some of which probe USB devices and leak.
  const int api = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
  if (!s->cap.open(name, api)) throw InputError(name, option, "cannot open as a video (OpenCV videoio, FFmpeg)");
}

}  // namespace

bool IsSequencePattern(const std::string& s) {
  static const std::regex conv("%0?[0-9]*d");
  int n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') continue;
    if (i + 1 < s.size() && s[i + 1] == '%') {
      ++i;
      continue;
    }
    std::smatch m;
    const std::string rest = s.substr(i);
    if (!std::regex_search(rest, m, conv, std::regex_constants::match_continuous)) return false;
    ++n;
    i += m.length(0) - 1;
  }
  return n == 1;
}

int CameraIndex(const std::string& s) {
  static const std::regex re("camera:([0-9]{1,2})");
  std::smatch m;
  if (!std::regex_match(s, m, re)) return -1;
  return std::stoi(m[1].str());
}

struct StereoSource::Impl {
  StereoSourceOptions o;
  std::vector<Stream> streams;  // 2 (left, right) or 1 (side by side)
  bool live = false;
  double fps = 30.0;
  long next = 0;   // next frame number
  long index = 0;  // image-sequence index of the next frame
  std::string fps_note;

  // The image of stream `k` for this frame; empty with *why set on failure.
  cv::Mat Read(Stream& s, long seq_index, bool* missing, std::string* why) {
    *missing = false;
    cv::Mat im;
    switch (s.kind) {
      case Stream::Kind::kSequence: {
        const std::string path = s.PathAt(seq_index);
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
          *missing = true;
          *why = path + ": missing";
          return im;
        }
        im = cv::imread(path, cv::IMREAD_COLOR);
        if (im.empty()) *why = path + ": cannot decode";
        return im;
      }
      case Stream::Kind::kVideo:
        if (!s.cap.read(im) || im.empty()) {
          s.ended = true;
          im.release();
        }
        return im;
      case Stream::Kind::kCamera:
        if (!s.cap.retrieve(im) || im.empty()) {
          *why = s.name + ": no image from the camera";
          im.release();
        }
        return im;
    }
    return im;
  }
};

StereoSource::StereoSource(const StereoSourceOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = options;
  if (!options.side_by_side.empty()) {
    if (!options.left.empty() || !options.right.empty())
      throw InputError(options.side_by_side, "--sbs", "give either --sbs or --left and --right, not both");
    m.streams.resize(1);
    Open(&m.streams[0], options.side_by_side, "--sbs", options.first_index);
  } else {
    if (options.left.empty()) throw InputError("", "--left", "missing (or give --sbs)");
    if (options.right.empty()) throw InputError("", "--right", "missing (or give --sbs)");
    m.streams.resize(2);
    Open(&m.streams[0], options.left, "--left", options.first_index);
    Open(&m.streams[1], options.right, "--right", options.first_index);
    const bool cam0 = m.streams[0].kind == Stream::Kind::kCamera;
    const bool cam1 = m.streams[1].kind == Stream::Kind::kCamera;
    if (cam0 != cam1)
      throw InputError(options.right, "--right", "mixes a live camera with a recording: give two cameras or two recordings");
  }
  m.live = m.streams[0].kind == Stream::Kind::kCamera;
  m.index = options.first_index;
  if (!m.live) {
    if (options.fps > 0.0) {
      m.fps = options.fps;
      m.fps_note = "--fps";
    } else {
      double f = 0.0;
      for (auto& s : m.streams)
        if (s.kind == Stream::Kind::kVideo) {
          const double v = s.cap.get(cv::CAP_PROP_FPS);
          if (std::isfinite(v) && v > 0.0 && v < 1000.0 && f == 0.0) f = v;
        }
      m.fps = f > 0.0 ? f : 30.0;
      m.fps_note = f > 0.0 ? "from the video" : "default (no frame rate in the recording; set --fps)";
    }
  }
}

StereoSource::~StereoSource() = default;

bool StereoSource::Next(StereoFrame* f) {
  Impl& m = *impl_;
  f->left.release();
  f->right.release();
  f->problem.clear();
  f->index = m.next;
  if (m.live) {
    // Grab both first (close together in time), then decode.
    bool ok = true;
    for (auto& s : m.streams) ok = s.cap.grab() && ok;
    f->t_s = SteadySeconds();
    if (!ok) f->problem = "a camera returned no frame";
  } else {
    f->t_s = static_cast<double>(m.next) * (1.0 / m.fps);  // as the simulator's clock: k · period
  }
  std::string why[2];
  bool missing[2] = {false, false};
  cv::Mat im[2];
  for (std::size_t k = 0; k < m.streams.size(); ++k) im[k] = m.Read(m.streams[k], m.index, &missing[k], &why[k]);
  for (const auto& s : m.streams)
    if (s.ended) return false;  // a video ended: the recording ends
  if (m.streams.size() == 2 && missing[0] && missing[1]) return false;  // past a sequence's end
  if (m.streams.size() == 1 && missing[0]) return false;
  if (m.streams.size() == 1) {
    if (!im[0].empty()) {
      if (im[0].cols % 2 != 0) {
        why[0] = m.streams[0].name + ": side-by-side frame of odd width " + std::to_string(im[0].cols);
      } else {
        const int w = im[0].cols / 2;
        f->left = im[0](cv::Rect(0, 0, w, im[0].rows)).clone();
        f->right = im[0](cv::Rect(w, 0, w, im[0].rows)).clone();
      }
    }
    if (!why[0].empty()) f->problem = "both: " + why[0];
  } else {
    f->left = im[0];
    f->right = im[1];
    std::string p;
    if (!why[0].empty()) p = "left: " + why[0];
    if (!why[1].empty()) p += (p.empty() ? "" : "; ") + std::string("right: ") + why[1];
    if (!p.empty()) f->problem = f->problem.empty() ? p : f->problem + "; " + p;
  }
  ++m.next;
  ++m.index;
  if (m.live && f->left.empty() && f->right.empty())
    std::this_thread::sleep_for(std::chrono::milliseconds(30));  // a dead camera: do not spin
  return true;
}

bool StereoSource::live() const { return impl_->live; }
double StereoSource::fps() const { return impl_->live ? 0.0 : impl_->fps; }

std::string StereoSource::Describe() const {
  std::ostringstream os;
  const Impl& m = *impl_;
  auto kind = [](const Stream& s) {
    switch (s.kind) {
      case Stream::Kind::kSequence: return "image sequence";
      case Stream::Kind::kVideo: return "video";
      case Stream::Kind::kCamera: return "live camera";
    }
    return "";
  };
  if (m.streams.size() == 1) {
    os << "side by side: " << kind(m.streams[0]) << " " << m.streams[0].name;
  } else {
    os << "left: " << kind(m.streams[0]) << " " << m.streams[0].name << "; right: " << kind(m.streams[1]) << " "
       << m.streams[1].name;
  }
  if (!m.live) os << "; " << m.fps << " frames/s (" << m.fps_note << ")";
  return os.str();
}

}  // namespace stereodock::io
