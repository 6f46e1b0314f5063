// The docking loop on recorded or live stereo images.
#include "stereodock/runtime/camera_loop.h"

#include <cmath>
#include <stdexcept>

namespace stereodock::runtime {

namespace {

const CameraLoopOptions& Checked(const CameraLoopOptions& o) {
  if (!(o.period_s > 0.0 && std::isfinite(o.period_s))) throw std::invalid_argument("period_s must be finite and positive");
  return o;
}

}  // namespace

CameraLoop::CameraLoop(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                       const CameraLoopOptions& options)
    : options_(Checked(options)),
      step_(rig, marker, options.pipeline, options.live ? pipeline::AgeClock::kSteady : pipeline::AgeClock::kCharged) {}

const pipeline::FrameRow& CameraLoop::Process(const io::StereoFrame& f) {
  pipeline::StepFrame frame;
  frame.index = f.index;
  frame.t_s = f.t_s;
  frame.left = f.left;
  frame.right = f.right;
  frame.problem = f.problem;
  // The period since the previous frame (the first: the nominal one).
  double dt = options_.period_s;
  if (have_last_) {
    if (options_.live && f.t_s > last_t_s_) dt = f.t_s - last_t_s_;
    if (!options_.live && f.index > last_index_) dt = static_cast<double>(f.index - last_index_) * options_.period_s;
  }
  last_t_s_ = f.t_s;
  last_index_ = f.index;
  have_last_ = true;
  last_period_s_ = dt;
  return step_.Step(frame, dt);
}

}  // namespace stereodock::runtime
