// The scene renderer's options (scene_renderer.h): their checks, and the water's attenuation
// and backscatter at a turbidity.
#include <cmath>
#include <string>

#include "stereodock/render/scene_renderer.h"

namespace stereodock::render {

namespace {

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}
bool FiniteNonNegative(const cv::Vec3d& v) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k]) || v[k] < 0.0) return false;
  return true;
}
bool Finite(double v) { return std::isfinite(v); }

}  // namespace

cv::Vec3d WaterOptions::Attenuation(double t) const {
  return attenuation_per_m + t * turbid_attenuation_per_m;
}

cv::Vec3d WaterOptions::Backscatter(double t) const {
  return backscatter_strength * ((1.0 - t) * backscatter_bgr + t * turbid_backscatter_bgr);
}

bool WaterOptions::IsValid(std::string* why) const {
  if (!FiniteNonNegative(attenuation_per_m)) return Fail(why, "water.attenuation_per_m must be >= 0");
  if (!FiniteNonNegative(turbid_attenuation_per_m))
    return Fail(why, "water.turbid_attenuation_per_m must be >= 0");
  if (!FiniteNonNegative(backscatter_bgr)) return Fail(why, "water.backscatter_bgr must be >= 0");
  if (!FiniteNonNegative(turbid_backscatter_bgr))
    return Fail(why, "water.turbid_backscatter_bgr must be >= 0");
  if (!(backscatter_strength >= 0.0 && Finite(backscatter_strength)))
    return Fail(why, "water.backscatter_strength must be >= 0");
  if (!(turbidity >= 0.0 && turbidity <= 1.0)) return Fail(why, "water.turbidity must be in 0..1");
  if (!(led_backscatter_dn >= 0.0 && Finite(led_backscatter_dn)))
    return Fail(why, "water.led_backscatter_dn must be >= 0");
  return true;
}

bool LightingOptions::IsValid(std::string* why) const {
  for (double v : {ambient, sky, sky_radiance, led_power, specular, gain})
    if (!(v >= 0.0 && Finite(v))) return Fail(why, "light: levels and gain must be finite and >= 0");
  if (!(ground_fraction >= 0.0 && ground_fraction <= 1.0))
    return Fail(why, "light.ground_fraction must be in 0..1");
  if (!(sky_dir_W.allFinite() && sky_dir_W.norm() > 0.0))
    return Fail(why, "light.sky_dir_W must be a non-zero vector");
  if (!(led_axis_H.allFinite() && led_axis_H.norm() > 0.0))
    return Fail(why, "light.led_axis_H must be a non-zero vector");
  if (!(led_half_angle_deg > 0.0 && led_half_angle_deg < 80.0))
    return Fail(why, "light.led_half_angle_deg must be in (0, 80)");
  if (!FiniteNonNegative(led_bgr)) return Fail(why, "light.led_bgr must be >= 0");
  if (!(shininess >= 1.0 && shininess <= 1000.0)) return Fail(why, "light.shininess must be in 1..1000");
  return true;
}

bool SensorOptions::IsValid(std::string* why) const {
  if (!(noise_sigma >= 0.0 && noise_sigma <= 40.0)) return Fail(why, "sensor.noise_sigma must be in 0..40 DN");
  if (!(vignetting >= 0.0 && vignetting < 1.0)) return Fail(why, "sensor.vignetting must be in [0, 1)");
  return true;
}

bool AppearanceOptions::IsValid(std::string* why) const {
  if (!(sphere_saturation >= 0.0 && sphere_saturation <= 1.0 && sphere_value >= 0.0 &&
        sphere_value <= 1.0))
    return Fail(why, "look.sphere_saturation and sphere_value must be in 0..1");
  if (!(tile_size_m > 0.0 && grout_width_m >= 0.0 && grout_width_m < tile_size_m))
    return Fail(why, "look.tile_size_m must be > 0 and grout_width_m in [0, tile size)");
  for (const cv::Vec3d& c : {tile_bgr, grout_bgr, stripe_bgr, block_bgr, hole_bgr, plate_bgr,
                             metal_bgr, rod_bgr, stand_bgr})
    if (!FiniteNonNegative(c)) return Fail(why, "look: colours must be finite and >= 0");
  if (!(stripe_width_m >= 0.0 && caustics >= 0.0 && Finite(caustics)))
    return Fail(why, "look.stripe_width_m and caustics must be >= 0");
  if (!(plate_thickness_m > 0.0 && plate_margin_m >= 0.0 && stand_radius_m > 0.0))
    return Fail(why, "look: plate thickness and stand radius must be > 0, plate margin >= 0");
  if (!(backing_plate_margin_m >= 0.0 && backing_plate_margin_m <= 1.0))
    return Fail(why, "look.backing_plate_margin_m must be in 0..1 m");
  if (!(metal_gloss >= 0.0 && metal_gloss <= 10.0)) return Fail(why, "look.metal_gloss must be in 0..10");
  return true;
}

bool SceneRenderOptions::IsValid(std::string* why) const {
  if (!water.IsValid(why) || !light.IsValid(why) || !sensor.IsValid(why) || !look.IsValid(why) ||
      !shadows.IsValid(why))
    return false;
  for (int c = 0; c < 2; ++c)
    if (!response[c].IsValid(why)) {
      if (why) *why = std::string(c == 0 ? "left " : "right ") + *why;
      return false;
    }
  if (supersample < 1 || supersample > 6) return Fail(why, "supersample must be in 1..6");
  if (background_scale < 1 || background_scale > 8) return Fail(why, "background_scale must be in 1..8");
  return true;
}

}  // namespace stereodock::render
