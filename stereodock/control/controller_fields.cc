// The field table of ControllerOptions (docs/control.md has the laws these gains enter).
#include "stereodock/control/controller_fields.h"

namespace stereodock::control {

const params::Table<ControllerOptions>& ControllerFields() {
  using params::Range;
  using O = ControllerOptions;
  static const params::Table<O> table = {
      params::Number<O>("kp_surge_v_per_m", &O::kp_surge_v_per_m, "V/m", Range::AtLeast(0),
                        "kp1: v1 = 2.5 + kp1 · e_x"),
      params::Number<O>("kp_yaw_v_per_rad", &O::kp_yaw_v_per_rad, "V/rad", Range::AtLeast(0),
                        "kp2: v3 = 2.5 + kp2 · e_yaw"),
      params::Number<O>("kp_heave_v_per_m", &O::kp_heave_v_per_m, "V/m", Range::AtLeast(0),
                        "kp3: v4 = 2.5 + kp3 · e_z"),
      params::Number<O>("sway_band_m", &O::sway_band_m, "m", Range::AtLeast(0),
                        "on/off band of the sway loop (paper eq. 2); the `pd` law's rest band"),
      params::Number<O>("sway_on_offset_v", &O::sway_on_offset_v, "V", Range::OpenClosed(0, 2.5),
                        "sway on-level 2.5 ± this (paper: 2.5 V, i.e. 0 V / 5 V; docs/control.md)"),
      params::Number<O>("dead_band_v", &O::dead_band_v, "V", Range::ClosedOpen(0, 2.5),
                        "thruster dead band the controller compensates per thruster after mixing; 0 = off"),
      params::Choice<O>("sway_law", &O::sway_law, {"on_off", "pd"},
                        "`on_off`: the paper's eq. (2); `pd`: damped sway (beyond the paper, docs/control.md "
                        "\"Sway with damping\")"),
      params::Number<O>("kp_sway_v_per_m", &O::kp_sway_v_per_m, "V/m", Range::AtLeast(0),
                        "`pd` law only: proportional gain on e_y"),
      params::Number<O>("kd_sway_v_s_per_m", &O::kd_sway_v_s_per_m, "V·s/m", Range::AtLeast(0),
                        "`pd` law only: gain on d e_y/dt (low-passed difference of the fresh poses, "
                        "τ = 0.1 s)"),
      params::Number<O>("sway_max_offset_v", &O::sway_max_offset_v, "V", Range::OpenClosed(0, 2.5),
                        "`pd` law only: the command's limit, 2.5 ± this"),
  };
  return table;
}

}  // namespace stereodock::control
