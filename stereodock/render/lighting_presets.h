// Lighting set-ups beside the default pool light (docs/rendering.md "Lighting set-ups"):
// flat, ambient-only light, and a strong key light from one side and above with little
// ambient. Both keep the irradiance of a face that looks at the vehicle (normal -x_W, the
// marker's front) at the default's, so that they change the light's direction, not its level.
#pragma once

#include <string>

#include "stereodock/geometry/pose.h"
#include "stereodock/render/scene_renderer.h"

namespace stereodock::render {

/// Towards the key light, in W: up (-z_W), to port (-y_W) and towards the vehicle (-x_W),
/// 46° from the vertical (unit).
geometry::Vec3 KeyLightDirW();

/// Irradiance (full scale) of a vertical face with normal -x_W under `light` at the
/// surface: its ambient share A·(f_g + (1 - f_g)/2) plus S·max(0, -l_sky.x).
double FrontFaceIrradiance(const LightingOptions& light);

/// `base` with its ambient and sky light replaced: `directional_fraction` (0..0.98) of the
/// front face's irradiance (FrontFaceIrradiance of the default light, 0.48) comes from a
/// directional key light towards KeyLightDirW(), the rest from the hemispherical ambient.
/// 0 is flat light: ambient only, the same from every side (ground_fraction 1). LEDs, gain
/// and the rest of `base` are kept.
LightingOptions KeyLighting(double directional_fraction, const LightingOptions& base = {});

/// KeyLighting(0): flat, ambient-only light.
inline LightingOptions FlatLighting(const LightingOptions& base = {}) { return KeyLighting(0.0, base); }

}  // namespace stereodock::render
