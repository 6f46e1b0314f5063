// "The paper's method alone" of docs/results.md: a scenario's RM-GA without the additions of
// ours to the pose estimation that are on by default and that the paper did not have — the
// refinement (and with it its colour edges and the partial pose of one hidden sphere, which
// are steps of it, docs/fitness.md §4, docs/occlusion.md) and the motion prediction
// (docs/fitness.md §3a). The GA, its budget, the colour masks, the controller, the state
// machine and the vehicle stay as the scenario has them, so the runs differ from ours in
// the estimator only.
#pragma once

#include "stereodock/sim/scenario.h"

namespace stereodock::report {

/// `s` with the refinement and the motion prediction switched off (the scenario keys
/// `estimator.refine: false`, `estimator.motion_prediction: false`).
sim::Scenario WithPaperEstimatorAlone(sim::Scenario s);

}  // namespace stereodock::report
