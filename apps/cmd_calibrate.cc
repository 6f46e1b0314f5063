// `stereodock calibrate`: a stereo calibration file from recorded views of a chessboard
// (vision/stereo_calibration.h: OpenCV's chessboard corners, calibrateCamera and
// stereoCalibrate), in the format --calib reads (io/calibration_io.h). The views come as
// `run` reads them (io/stereo_source.h): two image sequences or videos, or one side-by-side.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>

#include "apps/cli_common.h"
#include "apps/commands.h"
#include "stereodock/io/calibration_io.h"
#include "stereodock/io/stereo_source.h"
#include "stereodock/vision/stereo_calibration.h"

namespace stereodock::apps {

namespace {

struct CalibrateArgs {
  std::string left, right, sbs, out, board = "9x6", model = "plumb_bob";
  double square_m = 0.025;
  long first_index = 0;
  int every = 1;
  int min_pairs = 8;
  bool free_k3 = false;
};

cv::Size ParseBoard(const std::string& s) {
  int c = 0, r = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &c, &x, &r, &extra) != 3 || (x != 'x' && x != 'X'))
    throw InputError("command line", "--board", "'" + s + "' is not COLSxROWS of inner corners, e.g. 9x6");
  return {c, r};
}

int RunCalibrate(const CalibrateArgs& a) {
  vision::StereoCalibrationOptions o;
  o.board.inner_corners = ParseBoard(a.board);
  o.board.square_m = a.square_m;
  o.min_pairs = a.min_pairs;
  o.free_k3 = a.free_k3;
  const auto model = geometry::ParseDistortionModel(a.model);
  if (!model)
    throw InputError("command line", "--model",
                     "'" + a.model + "' is not a lens model: plumb_bob, rational_polynomial or fisheye");
  o.model = *model;
  if (a.free_k3 && o.model != geometry::DistortionModel::kPlumbBob)
    throw InputError("command line", "--free-k3", "is for --model plumb_bob (the other models fit all their coefficients)");
  std::string why;
  if (!o.board.IsValid(&why)) throw InputError("command line", "--board", why);
  io::StereoSourceOptions so;
  so.left = a.left;
  so.right = a.right;
  so.side_by_side = a.sbs;
  so.first_index = a.first_index;
  for (const std::string* s : {&a.left, &a.right, &a.sbs})
    if (io::CameraIndex(*s) >= 0)
      throw InputError(*s, s == &a.sbs ? "--sbs" : (s == &a.left ? "--left" : "--right"),
                       "calibrate reads recordings: record the board with both cameras first (image sequences or videos)");
  io::StereoSource source(so);
  std::vector<long> index;  // the frame number of each pair given to the calibrator
  io::StereoFrame f;
  vision::StereoCalibrationResult r;
  try {
    vision::StereoCalibrator calibrator(o);
    for (long k = 0; source.Next(&f); ++k) {
      if (k % a.every != 0) continue;
      if (!f.problem.empty()) std::cerr << "warning: frame " << f.index + a.first_index << ": " << f.problem << "\n";
      index.push_back(f.index + a.first_index);
      calibrator.Add(f.left, f.right);
    }
    r = calibrator.Calibrate();
  } catch (const vision::CalibrationError& e) {
    throw InputError(source.Describe(), "", e.what());
  }
  const auto path = std::filesystem::path(a.out);
  if (path.has_parent_path()) MakeOutputDir(path.parent_path().string(), "--out");
  WithOption("--out", [&] { io::SaveStereoCalibration(a.out, r.rig); });

  std::printf("board %dx%d inner corners, %.4g m squares: found in both images of %zu of %zu pairs\n",
              o.board.inner_corners.width, o.board.inner_corners.height, o.board.square_m, r.pairs_used.size(),
              index.size());
  if (!r.pairs_rejected.empty()) {
    std::printf("  not used (board not found in one image or both): frames");
    for (const int i : r.pairs_rejected) std::printf(" %ld", index[static_cast<std::size_t>(i)]);
    std::printf("\n");
  }
  std::printf("RMS reprojection error %.3f px (both cameras)\n", r.rms_px);
  std::vector<std::size_t> order(r.pair_rms_px.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return r.pair_rms_px[i] > r.pair_rms_px[j]; });
  std::printf("  worst pairs:");
  for (std::size_t k = 0; k < std::min<std::size_t>(3, order.size()); ++k)
    std::printf(" frame %ld %.3f px", index[static_cast<std::size_t>(r.pairs_used[order[k]])], r.pair_rms_px[order[k]]);
  std::printf("\n");
  static const char* const kRadTanNames[] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  static const char* const kFisheyeNames[] = {"k1", "k2", "k3", "k4"};
  std::printf("lens model %s\n", geometry::DistortionModelName(o.model));
  for (const geometry::Side side : geometry::kSides) {
    const auto& k = r.rig.camera(side).intrinsics();
    std::printf("%-5s fx %.2f fy %.2f cx %.2f cy %.2f px;", geometry::SideName(side), k.fx, k.fy, k.cx, k.cy);
    const char* const* names = k.model == geometry::DistortionModel::kFisheye ? kFisheyeNames : kRadTanNames;
    for (int i = 0; i < geometry::DistortionCoefficientCount(k.model); ++i)
      std::printf(" %s %.5g", names[i], k.distortion[static_cast<std::size_t>(i)]);
    std::printf("\n");
  }
  const geometry::Vec3& t = r.rig.t_R_L();
  std::printf("baseline %.2f mm (T = %.2f, %.2f, %.2f mm)\n", 1e3 * r.rig.baseline_m(), 1e3 * t.x(), 1e3 * t.y(),
              1e3 * t.z());
  std::printf("wrote %s\n", a.out.c_str());
  if (r.rms_px > 1.0)
    std::cerr << "warning: an RMS error above 1 px usually means blurred or mis-detected views, or --square wrong "
                 "by a factor; check the worst pairs\n";
  return 0;
}

}  // namespace

Command AddCalibrateCommand(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* sub = app.add_subcommand(
      "calibrate", "Write a stereo calibration file (for --calib) from recorded views of a chessboard.");
  sub->add_option("--left", a->left, "left views: image sequence (dir/%04d.png) or video")->type_name("SRC");
  sub->add_option("--right", a->right, "right views, as --left")->type_name("SRC");
  sub->add_option("--sbs", a->sbs, "instead of --left/--right: side-by-side views (left half, right half)")
      ->type_name("SRC");
  sub->add_option("--board", a->board, "inner corners per row and column, COLSxROWS (a 10x7-square board is 9x6)")
      ->capture_default_str();
  sub->add_option("--square", a->square_m, "side of a square, m")->check(CLI::Range(1e-4, 1.0))->capture_default_str();
  sub->add_option("--out", a->out, "calibration file to write (OpenCV FileStorage YAML)")->required()->type_name("FILE");
  sub->add_option("--first-index", a->first_index, "image sequences: the number of the first frame")
      ->capture_default_str();
  sub->add_option("--every", a->every, "use every N-th frame (videos)")->check(CLI::Range(1, 100000))->capture_default_str();
  sub->add_option("--min-pairs", a->min_pairs, "fewer pairs with the board in both images: an error")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  sub->add_option("--model", a->model,
                  "lens model: plumb_bob (k1 k2 p1 p2 [k3]), rational_polynomial (8 coefficients, "
                  "cv::CALIB_RATIONAL_MODEL) or fisheye (cv::fisheye, k1..k4)")
      ->capture_default_str();
  sub->add_flag("--free-k3", a->free_k3,
                "plumb_bob: estimate the third radial coefficient too (needs many well-spread views)");
  return {sub, [a] {
            // --sbs with --left/--right is refused by io::StereoSource, as for `run`.
            if (a->sbs.empty() && (a->left.empty() || a->right.empty()))
              throw InputError("command line", a->left.empty() ? "--left" : "--right", "is required (or --sbs)");
            return RunCalibrate(*a);
          }};
}

}  // namespace stereodock::apps
