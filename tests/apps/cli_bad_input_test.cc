// The CLI's bad-input contract (apps/main.cc): for every bad input the built `stereodock`
// exits with code 2 and prints exactly one line "error: <file>: <field>: <reason>" on
// stderr, without crashing. One test per fixture in tests/data/.
#include <gtest/gtest.h>

#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

const std::string kCalib = ConfigPath("stereo_calib.yaml");
const std::string kMarker = ConfigPath("marker.yaml");
const std::string kPlain = DataPath("plain_640x480.png");

/// `estimate` with one input replaced.
CliResult Estimate(const std::string& calib, const std::string& marker, const std::string& left,
                   const std::string& right) {
  return RunCli({"estimate", "--calib", calib, "--marker", marker, "--left", left, "--right", right,
                 "--frames", "1", "--generations", "1"});
}

CliResult RenderPose(const std::string& pose) {
  const std::string dir = MakeTempDir("cli_bad_pose");
  return RunCli({"render", "--calib", kCalib, "--marker", kMarker, "--pose", pose, "--left",
                 dir + "/l.png", "--right", dir + "/r.png"});
}

TEST(CliBadInput, MissingCalibrationFile) {
  const std::string path = DataPath("no_such_calibration.yaml");
  ExpectOneLineError(Estimate(path, kMarker, kPlain, kPlain), {path, "--calib", "file not found"});
}

TEST(CliBadInput, MissingImageFile) {
  const std::string path = DataPath("no_such_image.png");
  ExpectOneLineError(Estimate(kCalib, kMarker, kPlain, path), {path, "--right", "file not found"});
}

TEST(CliBadInput, UnreadablePngOfGarbageBytes) {
  ExpectOneLineError(Estimate(kCalib, kMarker, DataPath("garbage.png"), kPlain),
                     {DataPath("garbage.png"), ": format: ", "not a PNG"});
}

TEST(CliBadInput, TruncatedPng) {
  ExpectOneLineError(Estimate(kCalib, kMarker, kPlain, DataPath("truncated.png")),
                     {DataPath("truncated.png"), ": format: ", "truncated PNG"});
}

TEST(CliBadInput, LeftAndRightOfDifferentSizes) {
  ExpectOneLineError(Estimate(kCalib, kMarker, kPlain, DataPath("small_320x240.png")),
                     {DataPath("small_320x240.png"), ": image size: ", "320x240", "640x480"});
}

TEST(CliBadInput, ImageSizeNotMatchingTheCalibration) {
  ExpectOneLineError(Estimate(DataPath("calib_800x600.yaml"), kMarker, kPlain, kPlain),
                     {kPlain, ": image size: ", "640x480", "800x600"});
}

TEST(CliBadInput, GreyImage) {
  ExpectOneLineError(Estimate(kCalib, kMarker, DataPath("grey_640x480.png"), kPlain),
                     {DataPath("grey_640x480.png"), ": channels: ", "greyscale"});
}

TEST(CliBadInput, CalibrationMissingANode) {
  ExpectOneLineError(Estimate(DataPath("calib_missing_node.yaml"), kMarker, kPlain, kPlain),
                     {DataPath("calib_missing_node.yaml"), ": T: ", "missing node"});
}

TEST(CliBadInput, CalibrationHoldingNan) {
  ExpectOneLineError(Estimate(DataPath("calib_nan.yaml"), kMarker, kPlain, kPlain),
                     {DataPath("calib_nan.yaml"), ": K1: ", "not finite"});
}

TEST(CliBadInput, CalibrationWithMalformedYaml) {
  ExpectOneLineError(Estimate(DataPath("calib_malformed.yaml"), kMarker, kPlain, kPlain),
                     {DataPath("calib_malformed.yaml"), ": --calib: ", "malformed YAML at line 9"});
}

TEST(CliBadInput, MarkerWithAnUnknownKey) {
  ExpectOneLineError(Estimate(kCalib, DataPath("marker_unknown_key.yaml"), kPlain, kPlain),
                     {DataPath("marker_unknown_key.yaml"), ": spheres[1].colour: ", "unknown key"});
}

TEST(CliBadInput, MarkerWithADuplicateName) {
  ExpectOneLineError(Estimate(kCalib, DataPath("marker_duplicate_name.yaml"), kPlain, kPlain),
                     {DataPath("marker_duplicate_name.yaml"), ": spheres[2].name: ", "duplicate"});
}

TEST(CliBadInput, MarkerWithANegativeRadius) {
  ExpectOneLineError(
      Estimate(kCalib, DataPath("marker_negative_radius.yaml"), kPlain, kPlain),
      {DataPath("marker_negative_radius.yaml"), ": spheres[2].radius_m: ", "positive"});
}

TEST(CliBadInput, MarkerWithAHueOutside0To360) {
  ExpectOneLineError(
      Estimate(kCalib, DataPath("marker_hue_out_of_range.yaml"), kPlain, kPlain),
      {DataPath("marker_hue_out_of_range.yaml"), ": spheres[1].hue_deg: ", "0..360"});
}

TEST(CliBadInput, MarkerWithMalformedYaml) {
  ExpectOneLineError(
      Estimate(kCalib, DataPath("marker_malformed.yaml"), kPlain, kPlain),
      {DataPath("marker_malformed.yaml"), ": --marker: ", "malformed YAML at line 12"});
}

TEST(CliBadInput, PoseWithTooFewNumbers) {
  ExpectOneLineError(RenderPose("0.6,0,0,0,0"), {"command line", ": --pose: ", "got 5"});
}

TEST(CliBadInput, PoseNotNumeric) {
  ExpectOneLineError(RenderPose("0.6,0,0,0,0,abc"),
                     {": --pose: ", "yaw_deg: 'abc' is not a number"});
}

TEST(CliBadInput, PoseHoldingNan) {
  ExpectOneLineError(RenderPose("0.6,0,nan,0,0,0"), {": --pose: ", "z: 'nan' is not finite"});
}

TEST(CliBadInput, OverlayIntoAMissingDirectory) {
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", kPlain,
                              "--right", kPlain, "--frames", "1", "--generations", "1", "--overlay",
                              "/nonexistent_dir_stereodock/o.png"});
  ExpectOneLineError(r, {"/nonexistent_dir_stereodock/o.png", ": --overlay: "});
}

TEST(CliBadInput, LandscapeOutputThatIsAFile) {
  const CliResult r =
      RunCli({"landscape", "--calib", kCalib, "--marker", kMarker, "--left", kPlain, "--right",
              kPlain, "--frames", "1", "--generations", "1", "--out", kPlain});
  ExpectOneLineError(r, {kPlain, ": --out: ", "not a directory"});
}

// --- command-line parse errors: exit 2 and one line, too ------------------------------

TEST(CliBadInput, UnknownOptionExitsWith2) {
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", kPlain,
                              "--right", kPlain, "--bogus"});
  ExpectOneLineError(r, {"--bogus"});
}

TEST(CliBadInput, MissingRequiredOptionExitsWith2) {
  ExpectOneLineError(RunCli({"estimate", "--calib", kCalib}), {"--marker is required"});
}

TEST(CliBadInput, BadNumberExitsWith2) {
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", kPlain,
                              "--right", kPlain, "--frames", "many"});
  ExpectOneLineError(r, {"--frames"});
}

TEST(CliBadInput, GenerationsAndBudgetAreMutuallyExclusive) {
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", kPlain,
                              "--right", kPlain, "--generations", "5", "--budget-ms", "10"});
  ExpectOneLineError(r, {"--generations", "--budget-ms"});
}

TEST(CliBadInput, UnsupportedDofExitsWith2) {
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", kPlain,
                              "--right", kPlain, "--dof", "5"});
  ExpectOneLineError(r, {"--dof"});
}

TEST(CliBadInput, UnknownCameraToneExitsWith2) {
  for (const char* tone : {"gamma:9", "gamma:", "srgb2", "gamma:2.2x"}) {
    const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", kPlain,
                                "--right", kPlain, "--generations", "2", "--frames", "1", "--camera-tone", tone});
    ExpectOneLineError(r, {"--camera-tone"});
  }
}

TEST(CliBadInput, BadRefinementOptionsExitWith2) {
  for (const char* kv : {"colour_edge_limb=maybe", "colour_edge_limbo=true", "colour_edge_limb_max=2",
                         "colour_edge_limb", "=1"}) {
    const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", kPlain,
                                "--right", kPlain, "--generations", "2", "--frames", "1", "--refinement", kv});
    ExpectOneLineError(r, {"--refinement"});
  }
}

TEST(CliBadInput, NoSubcommandExitsWith2) { ExpectOneLineError(RunCli({}), {"subcommand"}); }

TEST(Cli, HelpExitsWith0) {
  const CliResult r = RunCli({"estimate", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--calib"), std::string::npos);
}

}  // namespace
}  // namespace stereodock::testing
