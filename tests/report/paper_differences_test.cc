// report::WithPaperEstimatorAlone and AdditionsToThePaper: the paper's method alone differs
// from a scenario in the estimator's refinement and motion prediction only, and the list of
// additions reads each item's state from the scenario's options.
#include "stereodock/report/paper_differences.h"

#include <gtest/gtest.h>

#include "stereodock/report/paper_method.h"

namespace stereodock::report {
namespace {

bool IsOn(const std::vector<Addition>& v, const std::string& name_start) {
  for (const auto& a : v)
    if (a.name.rfind(name_start, 0) == 0) return a.on;
  ADD_FAILURE() << "no addition starting with '" << name_start << "'";
  return false;
}

TEST(PaperMethodTest, SwitchesOffRefinementAndPredictionAndNothingElse) {
  sim::Scenario s;
  s.controller.sway_on_offset_v = 1.1;
  const sim::Scenario p = WithPaperEstimatorAlone(s);
  EXPECT_FALSE(p.estimator.options.refine_enabled);
  EXPECT_FALSE(p.estimator.options.prediction.enabled);
  EXPECT_EQ(p.estimator.options.mask.adaptive, s.estimator.options.mask.adaptive);
  EXPECT_EQ(p.estimator.budget.generations, s.estimator.budget.generations);
  EXPECT_EQ(p.controller.sway_on_offset_v, 1.1);
  EXPECT_EQ(p.docking.search_s, s.docking.search_s);
}

TEST(PaperDifferencesTest, EachAdditionReadsItsStateFromTheScenario) {
  const sim::Scenario defaults;
  const auto on = AdditionsToThePaper(defaults);
  EXPECT_TRUE(IsOn(on, "refinement"));
  EXPECT_TRUE(IsOn(on, "colour edges"));
  EXPECT_TRUE(IsOn(on, "partial pose"));
  EXPECT_TRUE(IsOn(on, "motion prediction"));
  EXPECT_TRUE(IsOn(on, "masks adapted"));
  EXPECT_TRUE(IsOn(on, "grey-surface rule"));
  EXPECT_TRUE(IsOn(on, "search"));
  EXPECT_FALSE(IsOn(on, "sway and yaw hold"));
  EXPECT_FALSE(IsOn(on, "damped sway"));

  const auto paper = AdditionsToThePaper(WithPaperEstimatorAlone(defaults));
  for (const char* name : {"refinement", "colour edges", "partial pose", "a pose the refinement", "motion prediction"})
    EXPECT_FALSE(IsOn(paper, name)) << name;
  EXPECT_TRUE(IsOn(paper, "masks adapted"));

  sim::Scenario other = defaults;
  other.estimator.options.mask.adaptive = false;
  other.docking.approach_hold = true;
  other.docking.search_s = 0.0;
  other.controller.sway_on_offset_v = 2.5;
  const auto changed = AdditionsToThePaper(other);
  EXPECT_FALSE(IsOn(changed, "masks adapted"));
  EXPECT_FALSE(IsOn(changed, "grey-surface rule"));
  EXPECT_TRUE(IsOn(changed, "sway and yaw hold"));
  EXPECT_FALSE(IsOn(changed, "search"));
  EXPECT_FALSE(IsOn(changed, "sway on-level"));
}

}  // namespace
}  // namespace stereodock::report
