// What our system adds to the paper's (Myint et al.), item by item, for the "Where ours
// differs" section of docs/results.md: each addition with whether a given scenario has it
// on (read from its options, so the list stays true when a default changes), what the paper
// did instead, and the page that describes it. Items that cannot be switched off in a
// scenario (the frame guard, the stale-pose rule) are always on.
#pragma once

#include <string>
#include <vector>

#include "stereodock/sim/scenario.h"

namespace stereodock::report {

struct Addition {
  std::string area;   ///< estimation, colour masks, control, docking
  std::string name;   ///< what it is, in a few words
  bool on = false;    ///< on in the scenario given
  std::string paper;  ///< what the paper did instead
  std::string where;  ///< the docs page (and section) that describes it
};

/// Our additions to the paper and their state in `s` (the shipped dock scenarios use the
/// defaults). The blob estimator (`estimator.kind: blob`) is not the paper's estimator at
/// all; for it the estimation items read off.
std::vector<Addition> AdditionsToThePaper(const sim::Scenario& s);

}  // namespace stereodock::report
