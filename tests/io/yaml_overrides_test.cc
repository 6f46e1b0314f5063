// `--set KEY=VALUE` overrides of a scenario (io/yaml_overrides.h): an override is read exactly
// as the same key written in the file (same scenario, or the same error with the field named
// `--set KEY`); malformed assignments and paths through a non-map name the option.
#include "stereodock/io/yaml_overrides.h"

#include <functional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/sim/scenario_io.h"
#include "tests/io/expect_input_error.h"

namespace stereodock::io {
namespace {

using testing::CatchInputError;
using testing::Contains;

const std::string kBase = "name: t\nmode: regulate\nduration_s: 5\nseed: 2\n"
                          "start: {position_m: [0.3, 0.0, 0.42], yaw_deg: 0}\n";

sim::Scenario WithSets(const std::string& text, const std::vector<std::string>& sets) {
  return sim::ParseScenario(text, "t.yaml", ParseYamlOverrides(sets));
}

std::string WithoutLines(const std::string& reason) { return std::regex_replace(reason, std::regex(" \\(line \\d+\\)"), ""); }

TEST(YamlOverridesTest, AssignmentSplitsAtTheFirstEqualsIntoTheKeysPath) {
  const YamlOverride o = ParseYamlOverride(" disturbances.current.period_s = a=b");
  EXPECT_EQ(o.key, "disturbances.current.period_s");
  EXPECT_EQ(o.path, (std::vector<std::string>{"disturbances", "current", "period_s"}));
  EXPECT_EQ(o.value_text, " a=b");
  EXPECT_EQ(o.Field(), "--set disturbances.current.period_s");
  // Property: any dotted path of non-empty names splits back into its names.
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> len(1, 6), depth(1, 4), letter(0, 26);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::string> names(static_cast<std::size_t>(depth(rng)));
    std::string key;
    for (auto& n : names) {
      for (int k = len(rng); k > 0; --k) n += static_cast<char>(letter(rng) == 26 ? '_' : 'a' + letter(rng) % 26);
      key += (key.empty() ? "" : ".") + n;
    }
    const YamlOverride p = ParseYamlOverride(key + "=1");
    EXPECT_EQ(p.path, names) << key;
    EXPECT_EQ(p.key, key);
  }
}

TEST(YamlOverridesTest, MalformedAssignmentsNameTheOption) {
  for (const std::string bad : {"seed", "=3", " =3", "controller..kp_surge_v_per_m=1", ".seed=1", "seed.=1",
                                "disturbances.pushes[0].t_s=1"}) {
    const InputError e = CatchInputError([&] { ParseYamlOverride(bad); });
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.field(), "--set") << e.what();
  }
  EXPECT_TRUE(Contains(CatchInputError([] { ParseYamlOverride("seed"); }).reason(), "KEY=VALUE"));
  EXPECT_TRUE(Contains(CatchInputError([] { ParseYamlOverride("a[1]=2"); }).reason(), "--set a=[...]"));
  // A bad VALUE names the key.
  for (const std::string bad : {"seed=", "seed=  ", "start.position_m=[0.1, 0.2", "start={position_m: [0, 0, 0.4]}"}) {
    const InputError e = CatchInputError([&] { ParseYamlOverride(bad); });
    EXPECT_EQ(e.field(), std::string("--set ") + bad.substr(0, bad.find('='))) << e.what();
  }
  EXPECT_TRUE(Contains(CatchInputError([] { ParseYamlOverride("start={position_m: [0, 0, 0.4]}"); }).reason(),
                       "--set start.NAME=VALUE"));
}

TEST(YamlOverridesTest, OverridesChangeTheResolvedScenario) {
  const sim::Scenario s = WithSets(kBase, {"seed=3", "controller.kp_surge_v_per_m=0.4", "docking.no_progress_s=20",
                                           "image.turbidity=0.5", "start.position_m=[0.1, 0.05, 0.4]"});
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.disturbances.current.seed, 3u * 7919 + 1) << "derived from the overridden seed as from the file's";
  EXPECT_DOUBLE_EQ(s.controller.kp_surge_v_per_m, 0.4);
  EXPECT_DOUBLE_EQ(s.docking.no_progress_s, 20.0);
  EXPECT_DOUBLE_EQ(s.image.turbidity, 0.5);
  EXPECT_NEAR(s.start_W_T_H.translation().y(), 0.05, 1e-12);
  // The resolved file shows them and reads back to the same scenario.
  const sim::Scenario back = sim::ParseScenario(sim::FormatScenario(s), "resolved.yaml");
  EXPECT_EQ(sim::FormatScenario(back), sim::FormatScenario(s));
  EXPECT_DOUBLE_EQ(back.controller.kp_surge_v_per_m, 0.4);
  EXPECT_EQ(back.seed, 3u);
}

TEST(YamlOverridesTest, LaterWinsNullRestoresTheDefaultAndQuotesStayText) {
  EXPECT_EQ(WithSets(kBase, {"seed=3", "seed=5"}).seed, 5u);
  const std::string budget = kBase + "estimator: {budget_ms: 20}\n";
  // budget_ms removed (null: absent), generations given instead; without the null both are given.
  EXPECT_EQ(WithSets(budget, {"estimator.budget_ms=~", "estimator.generations=7"}).estimator.budget.generations, 7);
  EXPECT_TRUE(Contains(CatchInputError([&] { WithSets(budget, {"estimator.generations=7"}); }).reason(),
                       "not both"));
  const InputError e = CatchInputError([] { WithSets(kBase, {"seed=\"3\""}); });
  EXPECT_EQ(e.field(), "--set seed");
  EXPECT_TRUE(Contains(e.reason(), "quoted string")) << e.what();
}

TEST(YamlOverridesTest, BadKeysAndValuesNameTheOverride) {
  struct Case {
    std::string set, field, reason;
  };
  for (const Case& c : std::vector<Case>{
           {"controller.kp_x=0.4", "--set controller.kp_x", "unknown key"},
           {"seed=abc", "--set seed", "must be a number"},
           {"image.turbidity=1.5", "--set image.turbidity", "must be in 0..1"},
           {"start.position_m=[0.1, 0.2]", "--set start.position_m", "list of 3 numbers"},
           {"start.position_m=[0.1, x, 0.4]", "--set start.position_m[1]", "must be a number"},
           {"seed.x=1", "--set seed.x", "'seed' is a scalar"},
           {"start.position_m.x=1", "--set start.position_m.x", "'start.position_m' is a list"},
       }) {
    const InputError e = CatchInputError([&] { WithSets(kBase, {c.set}); });
    EXPECT_EQ(e.file(), "t.yaml") << c.set;
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_TRUE(Contains(e.reason(), c.reason)) << e.what();
    EXPECT_FALSE(Contains(e.reason(), "(line")) << "an override has no line in the file: " << e.what();
  }
  // An error elsewhere keeps its field and says what was overridden.
  const InputError e = CatchInputError([] { WithSets(kBase + "docking: {tolerance_mm: 20}\n", {"seed=4"}); });
  EXPECT_EQ(e.field(), "docking.tolerance_mm");
  EXPECT_TRUE(Contains(e.reason(), "(with --set seed=4)")) << e.what();
}

// The property the design rests on: `--set KEY=VALUE` on a file without KEY's section reads as
// that section written in the file with the value: the same scenario, or the same error (its
// field `--set FIELD` when the error is about KEY, the file's own line numbers aside).
TEST(YamlOverridesTest, AnOverrideIsReadExactlyAsTheFileWouldBe) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto number = [&](double lo, double hi) { return std::to_string(lo + (hi - lo) * (u(rng) + 1.0) / 2.0); };
  auto pick = [&](std::vector<std::string> v) { return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)]; };
  struct Key {
    std::string section, name;
    std::function<std::string()> value;  // valid and invalid values alike
  };
  const std::vector<Key> keys = {
      {"controller", "kp_surge_v_per_m", [&] { return number(-2, 10); }},
      {"controller", "sway_on_offset_v", [&] { return number(-0.5, 3); }},  // validation's range (0, 2.5]
      {"controller", "sway_law", [&] { return pick({"on_off", "pd", "bang", "3"}); }},
      {"docking", "no_progress_s", [&] { return pick({number(-5, 60), "\"10\"", "[1]"}); }},
      {"image", "turbidity", [&] { return number(-0.5, 1.5); }},
      {"estimator", "refine", [&] { return pick({"true", "false", "maybe", "1.5"}); }},
      {"estimator", "generations", [&] { return pick({number(-5, 200), "12", "0", "nine"}); }},
      {"marker_pose", "position_m", [&] {
         std::string list = "[";  // appended: `"[" + std::string&&` trips GCC 12's -Wrestrict (PR105329)
         list += number(-2, 2) + ", " + number(-1.2, 1.2) + ", 0.35]";
         return list;
       }},
      {"controller", "kp_typo", [&] { return number(0, 1); }},
      // The scenario's own tables (sim/scenario_fields.h): a choice, lists of records.
      {"vehicle", "preset", [&] { return pick({"bluerov2_scaled", "bluerov2_heavy_scaled", "box"}); }},
      {"disturbances", "pushes", [&] {
         std::string list = "[{time_s: ";
         list += number(-1, 20) + ", axis: " + pick({"yaw", "x", "w"}) + ", yaw_deg: " + number(-100, 100) + "}]";
         return list;
       }},
      {"disturbances", "light_steps", [&] {
         std::string list = "[{time_s: 1, gain: ";
         list += number(-1, 11) + "}]";
         return list;
       }},
      {"faults", "nan_pose", [&] {
         std::string list = "[{start_s: ";
         list += number(-1, 5) + pick({", duration_s: 1}]", "}]"});
         return list;
       }},
  };
  int accepted = 0, rejected = 0;
  for (int trial = 0; trial < 180; ++trial) {
    const Key& k = keys[static_cast<std::size_t>(trial) % keys.size()];
    const std::string value = k.value();
    const std::string key = k.section + "." + k.name;
    const std::string file = kBase + k.section + ":\n  " + k.name + ": " + value + "\n";
    std::string from_file, from_set;
    InputError file_error("", "", ""), set_error("", "", "");
    try {
      from_file = sim::FormatScenario(sim::ParseScenario(file, "t.yaml"));
    } catch (const InputError& e) {
      file_error = e;
    }
    try {
      from_set = sim::FormatScenario(WithSets(kBase, {key + "=" + value}));
    } catch (const InputError& e) {
      set_error = e;
    }
    SCOPED_TRACE(key + "=" + value);
    EXPECT_EQ(from_set, from_file);
    if (!from_file.empty()) {
      ++accepted;
      continue;
    }
    ++rejected;
    const bool about_key = file_error.field().rfind(key, 0) == 0;
    EXPECT_EQ(set_error.field(), about_key ? "--set " + file_error.field() : file_error.field()) << set_error.what();
    EXPECT_EQ(set_error.reason(), WithoutLines(file_error.reason()) + (about_key ? "" : " (with --set " + key + "=" + value + ")"))
        << set_error.what() << "\nvs the file's: " << file_error.what();
  }
  EXPECT_GT(accepted, 20);
  EXPECT_GT(rejected, 20);
}

}  // namespace
}  // namespace stereodock::io
