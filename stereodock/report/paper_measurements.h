// The two measurements of docs/results.md that are not closed-loop runs: the RM-GA against
// a full search of the same 4-DoF box on pool-scene frames (paper §6.6, Fig. 31), and the
// GA generations that fit in one 33 ms frame (the paper's real-time rate). They need the
// renderer, the estimator and the full search directly, which a suite file cannot express
// (docs/suites.md).
#pragma once

#include <vector>

namespace stereodock::report {

/// RM-GA against the full search on `poses` pool-scene frames at servoing poses.
struct FullSearchComparison {
  int poses = 0;
  double max_yz_mm = 0, max_3d_ga_mm = 0, max_3d_refined_mm = 0;  ///< against the full search's best
  std::vector<double> ga_truth_mm, refined_truth_mm;               ///< per pose, against the truth
};

/// `n` random poses around the servoing pose (seeded, the same every time), each fed as 30
/// still frames to the 4-DoF RM-GA with 9 generations per frame; the full search scans the
/// same box on a 41×41×21×11 grid, then four finer grids around its best.
FullSearchComparison CompareWithFullSearch(int n);

/// The median generations of 60 that fit in one 33 ms frame (the budget includes the
/// refinement when `refine`), on a pool-scene frame, one core; frames 11–60 of 60. A wall
/// clock measurement: it depends on the machine.
double GenerationsPer33ms(bool refine);

}  // namespace stereodock::report
