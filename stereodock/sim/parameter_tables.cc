// The list of the scenario's field tables (control/, docking/, pipeline/, optim/, estimation/,
// vision/, sim/).
#include "stereodock/sim/parameter_tables.h"

#include "stereodock/control/controller_fields.h"
#include "stereodock/docking/docking_fields.h"
#include "stereodock/estimation/blob_fields.h"
#include "stereodock/estimation/estimator_options_fields.h"
#include "stereodock/estimation/fitness_fields.h"
#include "stereodock/estimation/frame_guard_fields.h"
#include "stereodock/estimation/refine_fields.h"
#include "stereodock/estimation/search_space_fields.h"
#include "stereodock/optim/rmga_fields.h"
#include "stereodock/pipeline/estimator_fields.h"
#include "stereodock/sim/disturbance_fields.h"
#include "stereodock/sim/image_fields.h"
#include "stereodock/sim/scenario_fields.h"
#include "stereodock/sim/thruster_fields.h"
#include "stereodock/vision/mask_fields.h"

namespace stereodock::sim {

std::vector<ParameterTable> ParameterTables() {
  using params::DocRows;
  return {
      {"controller", "control::ControllerFields()", "controller", "ControllerOptions (control/p_controller.h)",
       DocRows(control::ControllerFields())},
      {"docking", "docking::DockingFields()", "docking", "DockingOptions (docking/docking_state_machine.h)",
       DocRows(docking::DockingFields())},
      {"estimator", "pipeline::EstimatorFields()", "estimator", "EstimatorConfig (pipeline/docking_step.h)",
       DocRows(pipeline::EstimatorFields())},
      {"estimator_options", "estimation::EstimatorOptionsFields()", "EstimatorOptions",
       "EstimatorOptions' own members (estimation/pose_estimator.h)", DocRows(estimation::EstimatorOptionsFields())},
      {"motion_prediction", "estimation::MotionPredictionFields()", "EstimatorOptions.prediction",
       "MotionPredictionOptions (estimation/pose_estimator.h)", DocRows(estimation::MotionPredictionFields())},
      {"ideal_view", "estimation::IdealViewFields()", "EstimatorOptions.ideal_view",
       "IdealViewOptions (estimation/ideal_view.h)", DocRows(estimation::IdealViewFields())},
      {"fitness", "estimation::FitnessFields()", "EstimatorOptions.fitness", "FitnessOptions (estimation/fitness.h)",
       DocRows(estimation::FitnessFields())},
      {"blob", "estimation::BlobFields()", "EstimatorConfig.blob",
       "BlobEstimatorOptions (estimation/blob_estimator.h)", DocRows(estimation::BlobFields())},
      {"search_space", "estimation::SearchSpaceFields()", "estimator.search_space",
       "SearchSpace (estimation/search_space.h)", DocRows(estimation::SearchSpaceFields())},
      {"rmga", "optim::RmgaFields()", "estimator.rmga", "RmgaOptions (optim/rmga.h)", DocRows(optim::RmgaFields())},
      {"refinement", "estimation::RefineFields()", "estimator.refinement", "RefineOptions (estimation/refine.h)",
       DocRows(estimation::RefineFields())},
      {"masks", "vision::MaskFields()", "estimator.masks", "MaskOptions (vision/hue_masks.h)",
       DocRows(vision::MaskFields())},
      {"frame_guard", "estimation::FrameGuardFields()", "estimator.frame_guard",
       "FrameGuardOptions (estimation/frame_guard.h)", DocRows(estimation::FrameGuardFields())},
      {"image", "sim::ImageFields()", "image", "ImageParams (sim/scenario.h)", DocRows(ImageFields())},
      {"thruster", "sim::ThrusterFields()", "thruster", "ThrusterParams (sim/thruster.h)",
       DocRows(ThrusterFields())},
      {"scenario", "sim::ScenarioKeyFields()", "", "Scenario (sim/scenario.h)", DocRows(ScenarioKeyFields())},
      {"disturbances", "sim::DisturbanceFields()", "disturbances",
       "Scenario's disturbances, image_disturbances (sim/scenario.h)", DocRows(DisturbanceFields())},
      {"faults", "sim::FaultFields()", "faults", "Scenario's camera, thruster_failures, nan_pose (sim/scenario.h)",
       DocRows(FaultFields())},
      {"mismatch", "sim::MismatchFields()", "mismatch", "ModelMismatch (sim/model_mismatch.h)",
       DocRows(MismatchFields())},
  };
}

std::string PlaceOf(const ParameterTable& t) { return t.path.empty() ? "(top level)" : t.path; }

std::string DottedKey(const ParameterTable& t, const std::string& key) { return t.path.empty() ? key : t.path + "." + key; }

std::string BeginMarker(const ParameterTable& t) {
  return "<!-- fields " + t.name + ": begin (generated from " + t.source + "; " +
         "the test ParameterDocs.* fails while it differs) -->\n";
}

std::string EndMarker(const ParameterTable& t) { return "<!-- fields " + t.name + ": end -->"; }

}  // namespace stereodock::sim
