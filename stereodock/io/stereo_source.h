// Stereo frames from recordings or live cameras, through OpenCV's videoio and imgcodecs,
// for the docking loop on real images (runtime/camera_loop.h). A source is two streams
// (left and right) or one side-by-side stream split in halves. Each stream is a video
// file (or anything cv::VideoCapture opens by name), an image sequence given as a printf
// pattern with one integer conversion (`left/%04d.png`), or a live camera `camera:N`.
//
// Time: a recording's frame k is captured at k · (1 / fps) (fps from the option, else the
// container's, else 30); a live camera's at the steady clock when both were grabbed.
// A frame whose image is missing or unreadable comes back with that image empty and the
// reason in `problem` (the frame guard then reports it dropped); a recording ends when
// a video stream ends or an image sequence has neither image at an index.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace stereodock::io {

struct StereoFrame {
  long index = 0;          ///< 0-based frame number
  double t_s = 0.0;        ///< capture time, s (recordings: index / fps; live: steady clock)
  cv::Mat left, right;     ///< 8-bit BGR; empty: that camera's image is missing this frame
  std::string problem;     ///< why an image is empty ("right: <file>: cannot decode"), else ""
};

struct StereoSourceOptions {
  /// Each: a video file, an image-sequence pattern (`dir/left_%04d.png`) or `camera:N`.
  std::string left, right;
  /// Instead of left and right: one stream whose frames hold the left image in the left
  /// half and the right image in the right half.
  std::string side_by_side;
  double fps = 0.0;         ///< recordings: frame rate, 1/s; 0: the container's (sequences: 30)
  long first_index = 0;     ///< image sequences: the number of the first frame
};

/// True when `s` names an image sequence: it has exactly one printf integer conversion
/// (`%d`, `%04d`, ...) and no other `%` than `%%`.
bool IsSequencePattern(const std::string& s);
/// The camera index of `camera:N` (N = 0..99), or -1 when `s` is not of that form.
int CameraIndex(const std::string& s);

class StereoSource {
 public:
  /// Opens the streams and reads nothing yet. Throws InputError naming the stream (its
  /// option `--left`, `--right` or `--sbs` as the field) when it cannot be opened, when
  /// recordings and cameras are mixed, or when a sequence's first image is missing.
  explicit StereoSource(const StereoSourceOptions& options);
  ~StereoSource();
  StereoSource(const StereoSource&) = delete;
  StereoSource& operator=(const StereoSource&) = delete;

  /// The next frame into `*frame`; false at the end of a recording (never for cameras).
  /// Never throws for a bad image: it comes back empty, with `frame->problem` set.
  bool Next(StereoFrame* frame);

  bool live() const;
  /// Frames per second of a recording (0 for cameras).
  double fps() const;
  /// One line: what each stream is.
  std::string Describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stereodock::io
