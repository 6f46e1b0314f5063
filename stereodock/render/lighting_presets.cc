// Flat and key-light set-ups of LightingOptions (lighting_presets.h).
#include "stereodock/render/lighting_presets.h"

#include <algorithm>
#include <cmath>

#include "stereodock/common/check.h"

namespace stereodock::render {

geometry::Vec3 KeyLightDirW() { return geometry::Vec3(-0.55, -0.45, -0.70).normalized(); }

double FrontFaceIrradiance(const LightingOptions& light) {
  const double g = light.ground_fraction;
  const geometry::Vec3 l = light.sky_dir_W.normalized();
  return light.ambient * (g + 0.5 * (1.0 - g)) + light.sky * std::max(0.0, -l.x());
}

LightingOptions KeyLighting(double s, const LightingOptions& base) {
  STEREODOCK_CHECK_MSG(s >= 0.0 && s <= 0.98, "directional fraction " << s << " outside 0..0.98");
  const double E = FrontFaceIrradiance(LightingOptions{});
  LightingOptions o = base;
  o.sky_dir_W = KeyLightDirW();
  if (s == 0.0) {
    o.ground_fraction = 1.0;
    o.ambient = E;
    o.sky = 0.0;
    return o;
  }
  const double g = o.ground_fraction;
  o.ambient = (1.0 - s) * E / (g + 0.5 * (1.0 - g));
  o.sky = s * E / -o.sky_dir_W.x();
  return o;
}

}  // namespace stereodock::render
