// `stereodock validate`: on a tiny set the test writes (three pairs of the marker renderer
// through config/stereo_calib.yaml, a truth.json in the validation set's schema) both
// estimators run, exit 0 and write validation.csv and validation.md; a fixed generation
// count reproduces the CSV; bad input (malformed truth.json, a missing image, an unknown
// estimator or condition, GA flags with the blob) is a one-line error with exit code 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "stereodock/io/pose_io.h"
#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

struct SetCase {
  const char* id;
  const char* condition;
  const char* pose;  ///< x,y,z m, roll,pitch,yaw deg
  const char* noise;  ///< sensor noise sigma, DN
};
const SetCase kCases[] = {
    {"case_000", "clean", "0.55,-0.04,-0.06,-2,3,-6", "0"},
    {"case_001", "noisy", "0.70,0.05,0.02,1,-2,5", "3"},
    {"case_002", "clean", "0.62,0.00,-0.03,0,0,10", "0"},
};

class CliValidate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_ = new std::string(MakeTempDir("cli_validate_set"));
    fs::copy_file(ConfigPath("stereo_calib.yaml"), *set_ + "/calib.yaml");
    fs::copy_file(ConfigPath("marker.yaml"), *set_ + "/marker.yaml");
    nlohmann::json truth = {{"description", "CliValidate test set"}, {"cases", nlohmann::json::array()}};
    for (const SetCase& c : kCases) {
      const std::string dir = *set_ + "/" + c.id;
      fs::create_directory(dir);
      const CliResult r = RunCli({"render", "--calib", ConfigPath("stereo_calib.yaml"), "--marker",
                                  ConfigPath("marker.yaml"), "--pose", c.pose, "--noise", c.noise, "--left",
                                  dir + "/left.png", "--right", dir + "/right.png"});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const geometry::Isometry3 T = io::ParsePoseString(c.pose);
      nlohmann::json R = nlohmann::json::array();
      for (int i = 0; i < 3; ++i) R.push_back({T.rotation()(i, 0), T.rotation()(i, 1), T.rotation()(i, 2)});
      truth["cases"].push_back(
          {{"id", c.id},
           {"condition", c.condition},
           {"tags", {c.condition}},
           {"H_T_M",
            {{"position_m", {T.translation().x(), T.translation().y(), T.translation().z()}},
             {"rotation_matrix", R}}}});
    }
    std::ofstream(*set_ + "/truth.json") << truth.dump(1);
  }
  static void TearDownTestSuite() {
    delete set_;
    set_ = nullptr;
  }
  static const std::string& Set() { return *set_; }

  /// A copy of the set in a fresh directory, for the tests that break one of its files.
  static std::string CopyOfSet(const std::string& tag) {
    const std::string dir = MakeTempDir(tag) + "/set";
    fs::copy(Set(), dir, fs::copy_options::recursive);
    return dir;
  }

  /// validate's CSV lines (header first) after a run with `extra` arguments into `out`.
  static std::vector<std::string> Run(const std::vector<std::string>& extra, const std::string& out,
                                      CliResult* result = nullptr) {
    std::vector<std::string> args = {"validate", "--set", Set(), "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = RunCli(args);
    if (result) *result = r;
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return Lines(ReadText(out + "/validation.csv"));
  }

  inline static std::string* set_ = nullptr;
};

const std::vector<std::string> kRmga = {"--generations", "40", "--frames", "6"};

TEST_F(CliValidate, RmgaScoresEveryCaseAndWritesCsvAndMarkdown) {
  const std::string out = MakeTempDir("cli_validate") + "/out";
  CliResult r;
  const auto lines = Run(kRmga, out, &r);
  ASSERT_EQ(lines.size(), 4u) << ReadText(out + "/validation.csv");
  EXPECT_EQ(lines[0],
            "id,condition,tags,detected,fitness,error_mm,along_mm,across_mm,rotation_error_deg,generations,"
            "spheres_used,note");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = CsvFields(lines[i]);
    ASSERT_EQ(f.size(), 12u) << lines[i];
    EXPECT_EQ(f[0], kCases[i - 1].id);
    EXPECT_EQ(f[1], kCases[i - 1].condition);
    EXPECT_EQ(f[3], "1") << "not detected: " << lines[i];
    const double error = std::stod(f[5]), along = std::stod(f[6]), across = std::stod(f[7]);
    EXPECT_LT(error, 3.0) << lines[i];
    EXPECT_NEAR(error * error, along * along + across * across, 0.01 + 0.01 * error) << lines[i];
    EXPECT_LT(std::stod(f[8]), 2.0) << lines[i];
    EXPECT_EQ(f[9], "40");
  }
  const std::string md = ReadText(out + "/validation.md");
  EXPECT_NE(md.find("| clean | 2 | 2 | 100 % | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| noisy | 1 | 1 | 100 % | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **all** | 3 | 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("code at `"), std::string::npos) << md;
  EXPECT_NE(md.find("validate --set"), std::string::npos) << md;
  EXPECT_NE(md.find("6 frames x 40 generations, seed 1"), std::string::npos) << md;
  // The table on stdout, one progress line per case on stderr.
  EXPECT_NE(r.out.find("noisy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("all"), std::string::npos) << r.out;
  EXPECT_EQ(Lines(r.err).size(), 3u) << r.err;
}

TEST_F(CliValidate, FixedGenerationsReproduceTheCsv) {
  const std::string dir = MakeTempDir("cli_validate_repro");
  EXPECT_EQ(Run(kRmga, dir + "/a"), Run(kRmga, dir + "/b"));
}

TEST_F(CliValidate, BlobBaselineRuns) {
  const std::string out = MakeTempDir("cli_validate_blob") + "/out";
  const auto lines = Run({"--estimator", "blob", "--frames", "2"}, out);
  ASSERT_EQ(lines.size(), 4u);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = CsvFields(lines[i]);
    EXPECT_EQ(f[3], "1") << lines[i];
    EXPECT_EQ(f[9], "0") << "the blob has no GA: " << lines[i];
  }
  EXPECT_NE(ReadText(out + "/validation.md").find("# Validation: blob"), std::string::npos);
}

TEST_F(CliValidate, ConditionSelectsCases) {
  const std::string out = MakeTempDir("cli_validate_cond") + "/out";
  auto args = kRmga;
  args.insert(args.end(), {"--condition", "noisy", "--condition", "noisy"});
  const auto lines = Run(args, out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(CsvFields(lines[1])[0], "case_001");
  const std::string md = ReadText(out + "/validation.md");
  EXPECT_NE(md.find("| noisy | 1 | 1 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| noisy |"), md.rfind("| noisy |")) << "one row per condition, asked twice:\n" << md;
  EXPECT_EQ(md.find("| clean |"), std::string::npos) << md;
}

TEST_F(CliValidate, MalformedTruthNamesFileAndField) {
  const std::string set = CopyOfSet("cli_validate_badtruth");
  nlohmann::json truth = nlohmann::json::parse(ReadText(set + "/truth.json"));
  truth["cases"][0]["H_T_M"]["position_m"] = {0.5, 0.1};
  std::ofstream(set + "/truth.json") << truth.dump();
  ExpectOneLineError(RunCli({"validate", "--set", set, "--generations", "1", "--frames", "1"}),
                     {set + "/truth.json", "cases[0].H_T_M.position_m", "3 numbers"});
  std::ofstream(set + "/truth.json") << "{\"cases\": [";
  ExpectOneLineError(RunCli({"validate", "--set", set}), {"truth.json", "line 1", "not valid JSON"});
}

TEST_F(CliValidate, MissingImageIsAnError) {
  const std::string set = CopyOfSet("cli_validate_noimage");
  fs::remove(set + "/case_001/right.png");
  ExpectOneLineError(RunCli({"validate", "--set", set, "--generations", "1", "--frames", "1"}),
                     {set + "/case_001/right.png", "cases[1].id", "case_001", "does not exist"});
}

TEST_F(CliValidate, CorruptImageNamesTheCase) {
  const std::string set = CopyOfSet("cli_validate_corrupt");
  std::ofstream(set + "/case_002/left.png") << "not a png";
  ExpectOneLineError(RunCli({"validate", "--set", set, "--generations", "1", "--frames", "1"}),
                     {set + "/case_002/left.png", "not a PNG"});
}

TEST_F(CliValidate, MissingCalibrationNamesFileAndSet) {
  const std::string set = CopyOfSet("cli_validate_nocalib");
  fs::remove(set + "/calib.yaml");
  ExpectOneLineError(RunCli({"validate", "--set", set}), {set + "/calib.yaml", "--set", "file not found"});
  ExpectOneLineError(RunCli({"validate", "--set", set + "/nothing"}), {"--set", "not a directory"});
}

TEST_F(CliValidate, UnknownEstimatorOrConditionIsAnError) {
  ExpectOneLineError(RunCli({"validate", "--set", Set(), "--estimator", "sift"}), {"--estimator"});
  ExpectOneLineError(RunCli({"validate", "--set", Set(), "--condition", "murky"}),
                     {"truth.json", "--condition", "murky", "clean, noisy"});
}

TEST_F(CliValidate, GaOnlyFlagsAreRejectedWithTheBlob) {
  ExpectOneLineError(RunCli({"validate", "--set", Set(), "--estimator", "blob", "--generations", "5"}),
                     {"--generations", "RM-GA only"});
}

}  // namespace
}  // namespace stereodock::testing
