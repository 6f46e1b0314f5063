// The field table of ThrusterParams (docs/vehicle.md "Thrusters").
#include "stereodock/sim/thruster_fields.h"

namespace stereodock::sim {

const params::Table<ThrusterParams>& ThrusterFields() {
  using params::Range;
  using P = ThrusterParams;
  static const params::Table<P> table = {
      params::Number<P>("max_thrust_n", &P::max_thrust_n, "N", Range::Above(0),
                        "thrust along +axis at full command (paper Table 1)")
          .NotInFile(),
      params::Number<P>("reverse_ratio", &P::reverse_ratio, "–", Range::OpenClosed(0, 1),
                        "reverse maximum / forward maximum")
          .NotInFile(),
      params::Number<P>("dead_band_v", &P::dead_band_v, "V", Range::ClosedOpen(0, 2.5),
                        "half-width of the zero-thrust band around 2.5 V, below `saturation_v` (independent "
                        "of `controller.dead_band_v`)"),
      params::Number<P>("saturation_v", &P::saturation_v, "V", Range::OpenClosed(0, 2.5),
                        "\\|v − 2.5\\| of full thrust (the paper's §6.1 fringe of 0.3 V near 0 and 5 V)")
          .NotInFile(),
      params::Number<P>("time_constant_s", &P::time_constant_s, "s", Range::AtLeast(0),
                        "first-order thrust lag; 0: no lag"),
  };
  return table;
}

}  // namespace stereodock::sim
