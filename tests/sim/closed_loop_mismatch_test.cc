// The closed loop with a model mismatch (scenario `mismatch:`, sim/model_mismatch.h): a zero
// mismatch runs bit for bit as a scenario without the section (every telemetry column but the
// estimator's wall time), and a focal error reaches the
// estimator only: the renderer draws the same images as without it, while the estimated
// depth is 2 % larger.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/io/file_util.h"
#include "stereodock/sim/closed_loop.h"
#include "stereodock/sim/scenario_io.h"
#include "tests/test_util.h"
#include "stereodock_source_dir.h"

namespace stereodock::sim {
namespace {

std::string RegulateText() { return io::ReadFileBytes(std::string(STEREODOCK_SOURCE_DIR) + "/scenarios/regulate.yaml"); }

Scenario Parse(const std::string& text) {
  Scenario s = sim::ParseScenario(text, "inline.yaml");
  s.duration_s = 1.5;  // 45 periods: enough detections for the depth ratio, seconds under the sanitizers
  return s;
}

struct LoopRun {
  std::vector<std::string> csv;
  std::vector<TelemetryRow> rows;
  cv::Mat first_left;
};

// A telemetry row without its estimator_ms column, the one wall-clock figure in it.
std::string WithoutWallTime(const std::string& row) {
  static const std::size_t column = [] {
    const std::string head = CsvHeader();
    const std::size_t at = head.find("estimator_ms");
    return static_cast<std::size_t>(std::count(head.begin(), head.begin() + static_cast<long>(at), ','));
  }();
  std::string out;
  std::size_t field = 0;
  for (char ch : row) {
    if (ch == ',') ++field;
    if (field != column || ch == ',') out += ch;
  }
  return out;
}

LoopRun RunIt(const Scenario& s) {
  ClosedLoop loop(s, geometry::StereoRig::Default());
  LoopRun r;
  while (!loop.Finished()) {
    r.rows.push_back(loop.Step());
    r.csv.push_back(WithoutWallTime(FormatCsvRow(r.rows.back())));
    if (r.rows.size() == 1) r.first_left = loop.last_images().image[0].clone();
  }
  return r;
}

TEST(ClosedLoopMismatchTest, ZeroMismatchRunsBitForBitAsNoSection) {
  const LoopRun plain = RunIt(Parse(RegulateText()));
  const LoopRun zero = RunIt(Parse(RegulateText() +
                               "mismatch:\n  calibration: {focal_error_pct: 0, baseline_error_m: 0, rotation_error_deg: 0}\n"
                               "  marker: {sphere_center_error_m: 0, sphere_hue_error_deg: 0}\n"));
  ASSERT_EQ(plain.csv.size(), zero.csv.size());
  for (std::size_t i = 0; i < plain.csv.size(); ++i) ASSERT_EQ(plain.csv[i], zero.csv[i]) << "period " << i;
  // ... and the comparison can fail: 0.1 % of focal length changes the estimates.
  const LoopRun tiny = RunIt(Parse(RegulateText() + "mismatch:\n  calibration: {focal_error_pct: 0.1}\n"));
  bool differs = false;
  for (std::size_t i = 0; i < std::min(plain.csv.size(), tiny.csv.size()); ++i) differs |= plain.csv[i] != tiny.csv[i];
  EXPECT_TRUE(differs);
}

TEST(ClosedLoopMismatchTest, AFocalErrorReachesTheEstimatorAndNotTheRenderer) {
  const Scenario s = Parse(RegulateText() + "mismatch:\n  calibration: {focal_error_pct: 2}\n");
  {
    ClosedLoop loop(s, geometry::StereoRig::Default());
    EXPECT_DOUBLE_EQ(loop.estimator_rig().camera(geometry::Side::kLeft).intrinsics().fx, 408.0);
    EXPECT_DOUBLE_EQ(loop.rig().camera(geometry::Side::kLeft).intrinsics().fx, 400.0);
  }
  const LoopRun plain = RunIt(Parse(RegulateText()));
  const LoopRun mism = RunIt(s);
  // The first frame is rendered before any command acts: the same true pose, the same image.
  ASSERT_FALSE(mism.first_left.empty());
  EXPECT_EQ(cv::norm(plain.first_left, mism.first_left, cv::NORM_INF), 0.0);
  std::vector<double> ratio;
  for (const auto& r : mism.rows)
    if (r.detected) ratio.push_back(r.est_H_T_M.translation().x() / r.true_H_T_M.translation().x());
  ASSERT_GE(ratio.size(), 20u);
  EXPECT_NEAR(testing::Quantile(ratio, 0.5), 1.02, 0.004);
}

}  // namespace
}  // namespace stereodock::sim
