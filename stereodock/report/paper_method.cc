// The paper's method alone: refinement and motion prediction off.
#include "stereodock/report/paper_method.h"

namespace stereodock::report {

sim::Scenario WithPaperEstimatorAlone(sim::Scenario s) {
  s.estimator.options.refine_enabled = false;
  s.estimator.options.prediction.enabled = false;
  return s;
}

}  // namespace stereodock::report
