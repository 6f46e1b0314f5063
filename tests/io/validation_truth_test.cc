// Tests of io/validation_truth: a truth.json in the validation set's schema is read (pose,
// condition, tags; unknown keys ignored), and every malformed field it uses is an
// InputError naming the file and the field path.
#include "stereodock/io/validation_truth.h"

#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "tests/io/expect_input_error.h"

namespace stereodock::io {
namespace {

using testing::CatchInputError;
using testing::Contains;

/// A valid truth.json with two cases; the second is rotated 90 deg about z_H.
nlohmann::json TwoCases() {
  return nlohmann::json::parse(R"({
    "description": "test set", "conventions": {"pose": "p_H = R p_M + t"},
    "cases": [
      {"id": "case_000", "condition": "clean", "tags": ["clean"],
       "H_T_M": {"position_m": [0.6, 0.05, -0.02], "quaternion_wxyz": [1, 0, 0, 0],
                 "rotation_matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
       "image": {"left": {}}},
      {"id": "case_001", "condition": "turbid", "tags": [],
       "H_T_M": {"position_m": [0.8, 0, 0.1],
                 "rotation_matrix": [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}}
    ]})");
}

InputError ErrorOf(const nlohmann::json& j) {
  return CatchInputError([&] { ParseValidationTruth(j.dump(), "truth.json"); });
}

TEST(ValidationTruth, ReadsIdConditionTagsAndPose) {
  const auto cases = ParseValidationTruth(TwoCases().dump(), "truth.json");
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].id, "case_000");
  EXPECT_EQ(cases[0].condition, "clean");
  EXPECT_EQ(cases[0].tags, std::vector<std::string>{"clean"});
  EXPECT_TRUE(cases[0].H_T_M.translation().isApprox(geometry::Vec3(0.6, 0.05, -0.02), 1e-15));
  EXPECT_TRUE(cases[1].tags.empty());
  // Row-major: maps x_M onto y_H.
  EXPECT_TRUE((cases[1].H_T_M.rotation() * geometry::Vec3::UnitX()).isApprox(geometry::Vec3::UnitY(), 1e-15));
}

TEST(ValidationTruth, SyntaxErrorNamesLineAndColumn) {
  const InputError e =
      CatchInputError([] { ParseValidationTruth("{\n  \"cases\": [\n    {\"id\": }\n  ]\n}", "truth.json"); });
  EXPECT_EQ(e.file(), "truth.json");
  EXPECT_TRUE(Contains(e.field(), "line 3")) << e.what();
  EXPECT_TRUE(Contains(e.reason(), "not valid JSON")) << e.what();
}

TEST(ValidationTruth, MissingOrEmptyCasesIsAnError) {
  EXPECT_EQ(ErrorOf(nlohmann::json::object()).field(), "cases");
  EXPECT_EQ(ErrorOf({{"cases", nlohmann::json::array()}}).field(), "cases");
  EXPECT_EQ(ErrorOf({{"cases", 3}}).field(), "cases");
  EXPECT_EQ(ErrorOf(nlohmann::json::array()).field(), "(top level)");
}

TEST(ValidationTruth, EachMalformedFieldIsNamed) {
  struct Bad {
    const char* pointer;  ///< JSON pointer of the field to replace
    nlohmann::json value;
    const char* field;    ///< expected InputError field
  };
  const std::vector<Bad> bad = {
      {"/cases/1/id", "../etc", "cases[1].id"},
      {"/cases/1/id", "", "cases[1].id"},
      {"/cases/1/id", "..", "cases[1].id"},
      {"/cases/1/id", "case_000", "cases[1].id"},  // listed twice
      {"/cases/0/condition", 7, "cases[0].condition"},
      {"/cases/0/condition", "a|b", "cases[0].condition"},
      {"/cases/0/tags", "clean", "cases[0].tags"},
      {"/cases/0/tags/0", 1, "cases[0].tags[0]"},
      {"/cases/0/H_T_M", nlohmann::json::array(), "cases[0].H_T_M"},
      {"/cases/0/H_T_M/position_m", {0.6, 0.0}, "cases[0].H_T_M.position_m"},
      {"/cases/0/H_T_M/position_m/1", "0.1", "cases[0].H_T_M.position_m[1]"},
      {"/cases/0/H_T_M/position_m/2", nullptr, "cases[0].H_T_M.position_m[2]"},
      {"/cases/1/H_T_M/rotation_matrix/2", {0, 0}, "cases[1].H_T_M.rotation_matrix[2]"},
      {"/cases/1/H_T_M/rotation_matrix/2/2", 1.01, "cases[1].H_T_M.rotation_matrix"},   // not orthonormal
      {"/cases/1/H_T_M/rotation_matrix/2/2", -1, "cases[1].H_T_M.rotation_matrix"},     // a reflection
      {"/cases/1", "case_001", "cases[1]"},
  };
  for (const Bad& b : bad) {
    nlohmann::json j = TwoCases();
    j[nlohmann::json::json_pointer(b.pointer)] = b.value;
    const InputError e = ErrorOf(j);
    EXPECT_EQ(e.file(), "truth.json") << b.pointer;
    EXPECT_EQ(e.field(), b.field) << b.pointer << ": " << e.what();
  }
}

TEST(ValidationTruth, MissingFieldsAreNamed) {
  for (const char* pointer : {"/cases/0/id", "/cases/0/condition", "/cases/0/tags", "/cases/0/H_T_M",
                              "/cases/0/H_T_M/position_m", "/cases/0/H_T_M/rotation_matrix"}) {
    nlohmann::json j = TwoCases();
    const nlohmann::json::json_pointer p(pointer);
    j[p.parent_pointer()].erase(p.back());
    const InputError e = ErrorOf(j);
    EXPECT_EQ(e.reason(), "missing") << pointer << ": " << e.what();
    std::string field = std::string(pointer).substr(std::string("/cases/0/").size());
    for (auto& ch : field)
      if (ch == '/') ch = '.';
    EXPECT_EQ(e.field(), "cases[0]." + field) << e.what();
  }
}

TEST(ValidationTruth, NumberBeyondADoubleIsAnInputError) {
  // JSON has no NaN; a number too large for a double is nlohmann's out_of_range, not a
  // syntax error, and must still come out as an InputError (not an internal error).
  std::string text = TwoCases().dump();
  const std::string from = "[0.6,0.05,-0.02]";
  ASSERT_NE(text.find(from), std::string::npos) << text;
  text.replace(text.find(from), from.size(), "[0.6,1e999,-0.02]");
  const InputError e = CatchInputError([&] { ParseValidationTruth(text, "truth.json"); });
  EXPECT_EQ(e.file(), "truth.json");
  EXPECT_TRUE(Contains(e.reason(), "1e999")) << e.what();
}

TEST(ValidationTruth, UnreadableFileNamesThePath) {
  const InputError e = CatchInputError([] { LoadValidationTruth("/nonexistent/truth.json"); });
  EXPECT_EQ(e.file(), "/nonexistent/truth.json");
}

}  // namespace
}  // namespace stereodock::io
