// The field table of EstimatorConfig (docs/fitness.md, docs/baseline.md, docs/colour.md
// have what these settings switch).
#include "stereodock/pipeline/estimator_fields.h"

namespace stereodock::pipeline {

const params::Table<EstimatorConfig>& EstimatorFields() {
  using params::Range;
  using C = EstimatorConfig;
  using estimation::SearchDof;
  static const params::Table<C> table = {
      params::Choice<C>("kind", &C::kind, {"rmga", "blob"},
                        "which estimator the vehicle runs: the paper's RM-GA (+ refinement) or the classical blob "
                        "+ triangulation baseline (docs/baseline.md; ignores the GA keys); `simulate --estimator` "
                        "overrides it"),
      params::Integer<C>("generations", [](auto& c) -> auto& { return c.budget.generations; }, "generations",
                         Range::Closed(1, 100000), "fixed GA generations per frame (reproducible; the paper's 9)")
          .Alternative("9"),
      params::Number<C>("budget_ms", [](auto& c) -> auto& { return c.budget.budget_s; }, "ms", Range::Above(0),
                        "instead of `generations`: a wall-clock budget per frame (masks + GA + refinement); "
                        "both given is an error")
          .Scaled(params::kMillis)
          .Alternative("– (`generations`)"),
      params::Number<C>("latency_ms", &C::latency_s, "ms", Range::Closed(0, 1000),
                        "capture-to-command delay charged to the simulated clock with `generations` (with "
                        "`budget_ms` the measured compute time is); at most `docking.max_pose_age_ms`, or no "
                        "pose is ever used (member `latency_s`)")
          .Scaled(params::kMillis),
      params::Choice<C>(
          "dof", {"4", "6"},
          [](const C& c) { return c.options.space.dof == SearchDof::kFour ? 0 : 1; },
          [](C& c, int i) { c.options.space.dof = i == 0 ? SearchDof::kFour : SearchDof::kSix; },
          "6: (x, y, z, ε1, ε2, ε3); 4: (x, y, z, ε3), roll and pitch assumed level"),
      params::Flag<C>("refine", [](auto& c) -> auto& { return c.options.refine_enabled; },
                      "run the refinement after the GA (beyond the paper)"),
      params::Flag<C>("motion_prediction", [](auto& c) -> auto& { return c.options.prediction.enabled; },
                      "put the pose extrapolated from the last two detections into the GA's population before "
                      "each frame (beyond the paper; docs/fitness.md §3a)"),
      params::Integer<C>("threads", [](auto& c) -> auto& { return c.options.threads; }, "–", Range::Closed(1, 64),
                         "threads evaluating one generation"),
      params::Choice<C>(
          "colour_masks", {"adaptive", "fixed"}, [](const C& c) { return c.options.mask.adaptive ? 0 : 1; },
          [](C& c, int i) { c.options.mask.adaptive = i == 0; },
          "colour masks adapted to the water once per frame (docs/colour.md) or the marker file's fixed "
          "saturation/value gates; RM-GA only"),
  };
  return table;
}

}  // namespace stereodock::pipeline
