// Realistic stereo renderer of the pool scene for the simulator and tests (docs/rendering.md): tiled
// pool, water surface from below, docking station with the marker, the vehicle's rod, water
// attenuation and backscatter, sky light and the vehicle's LEDs, bubbles, occluders, noise.
// About 2 ms per 640x480 stereo pair on one core with AVX2; the model is in docs/rendering.md.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/render/camera_response.h"
#include "stereodock/render/marker_renderer.h"
#include "stereodock/render/shadows.h"
#include "stereodock/world/world.h"

namespace stereodock::render {

/// The water between the camera and a surface (docs/rendering.md "Water").
/// Radiance reaching the camera over a path of length d (m), per channel:
///   L_cam = L_surface · exp(-c·d) + B∞ · (1 - exp(-c·d)),
/// with c = attenuation_per_m + turbidity · turbid_attenuation_per_m and
/// B∞ = backscatter_strength · lerp(backscatter_bgr, turbid_backscatter_bgr, turbidity).
/// Sky light reaching depth z is dimmed by exp(-c·z) the same way. Channels are B, G, R.
struct WaterOptions {
  cv::Vec3d attenuation_per_m{0.05, 0.07, 0.30};      ///< c of clear tap water, 1/m
  cv::Vec3d turbid_attenuation_per_m{1.5, 1.55, 1.6};  ///< added to c at turbidity 1, 1/m
  cv::Vec3d backscatter_bgr{125.0, 118.0, 25.0};       ///< B∞ of clear water, DN (hue 184°)
  cv::Vec3d turbid_backscatter_bgr{128.0, 128.0, 104.0};  ///< B∞ at turbidity 1, DN (hue 180°)
  double backscatter_strength = 1.0;  ///< scales B∞
  double turbidity = 0.0;             ///< 0 clear .. 1 murky (marker at 0.6 m: contrast 40 %)
  /// Veil added in front of the LEDs (their light scattered back), DN on the beam axis at
  /// turbidity 1 and unit LED gain; scales with turbidity and the LED power.
  double led_backscatter_dn = 45.0;

  /// c (1/m, B G R) at `turbidity`.
  cv::Vec3d Attenuation(double turbidity_value) const;
  /// B∞ (DN, B G R) at `turbidity` (before the lighting gain).
  cv::Vec3d Backscatter(double turbidity_value) const;
  bool IsValid(std::string* why) const;
};

/// Light sources. Irradiance is in units of full scale: a white Lambertian surface under
/// irradiance 1 images at 255 DN before the water and the gain.
struct LightingOptions {
  double ambient = 0.62;            ///< hemispherical sky/pool light at the surface, on an upward face
  double ground_fraction = 0.55;    ///< ambient on a downward face / on an upward face (bright floor)
  double sky = 0.35;                ///< directional light from above at the surface (Lambert)
  geometry::Vec3 sky_dir_W{0.25, -0.15, -1.0};  ///< towards the sky light, in W (up is -z_W)
  double sky_radiance = 1.5;        ///< the surface seen through Snell's window (×255 DN)
  bool leds_on = true;              ///< the vehicle's two LEDs (world.vehicle.led_*_H)
  double led_power = 0.05;          ///< irradiance on the beam axis at 1 m (E = P/d²), per LED
  double led_half_angle_deg = 35.0; ///< beam half-angle at half intensity
  geometry::Vec3 led_axis_H{1.0, 0.0, 0.0};  ///< beam direction in H (forward)
  cv::Vec3d led_bgr{1.0, 0.97, 0.90};  ///< LED colour (cool white), relative
  double specular = 0.15;           ///< Blinn-Phong weight of glossy parts (spheres, metal)
  double shininess = 40.0;          ///< Blinn-Phong exponent
  double gain = 1.0;                ///< multiplies every light (sky, ambient, LEDs, backscatter)

  bool IsValid(std::string* why) const;
};

/// The camera sensor.
struct SensorOptions {
  double noise_sigma = 1.5;  ///< Gaussian read noise, DN (0: none); added then quantised to 8 bit
  double vignetting = 0.2;   ///< relative fall-off at the image corner (cos⁴-like profile)
  std::uint64_t seed = 1;    ///< seeds the precomputed noise textures
  bool IsValid(std::string* why) const;
};

/// Surface colours and sizes of the scene (albedo 0..1, B G R). Colours are chosen outside
/// every default sphere window (hue 20..95°, 145..215°, 265..340° or saturation < 0.35).
struct AppearanceOptions {
  double sphere_saturation = 0.85;  ///< HSV saturation of the sphere albedo (hue from the marker)
  double sphere_value = 0.90;       ///< HSV value of the sphere albedo
  double tile_size_m = 0.125;       ///< square pool tiles
  double grout_width_m = 0.004;
  cv::Vec3d tile_bgr{0.80, 0.80, 0.66};   ///< pale aqua glazed tile (hue 180°, s 0.18)
  cv::Vec3d grout_bgr{0.50, 0.50, 0.48};
  cv::Vec3d stripe_bgr{0.06, 0.06, 0.06}; ///< black lane line on the floor, T on the far wall
  double stripe_width_m = 0.12;
  double caustics = 0.35;           ///< strength of the (static) caustic pattern on the floor
  cv::Vec3d block_bgr{0.74, 0.74, 0.72};  ///< docking block, matte white plastic
  cv::Vec3d hole_bgr{0.10, 0.10, 0.10};   ///< inside the docking hole
  cv::Vec3d plate_bgr{0.50, 0.50, 0.50};  ///< mounting plate
  cv::Vec3d metal_bgr{0.55, 0.55, 0.55};  ///< arms, hub, post
  double metal_gloss = 1.0;               ///< specular weight of arms, hub, post × light.specular
  cv::Vec3d rod_bgr{0.60, 0.60, 0.58};    ///< the vehicle's docking rod
  cv::Vec3d stand_bgr{0.45, 0.45, 0.45};  ///< stand from the plate to the floor
  double plate_thickness_m = 0.012;
  double plate_margin_m = 0.02;     ///< plate extends this far beyond the block and the post
  double stand_radius_m = 0.015;
  /// A backing plate: the mounting plate (at x_M = station.back_x_m, plate_bgr) spans the
  /// marker's spheres as well as the block and the post, plus backing_plate_margin_m on
  /// every side (as behind the marker of the independent validation set). Off: the plate
  /// spans only the block and the post, plus plate_margin_m.
  bool backing_plate = false;
  double backing_plate_margin_m = 0.15;
  bool IsValid(std::string* why) const;
};

struct SceneRenderOptions {
  WaterOptions water;
  LightingOptions light;
  SensorOptions sensor;
  AppearanceOptions look;
  /// Shadows of the marker on the block and the plate (off: none but in the docking hole).
  ShadowOptions shadows;
  /// Per camera (left, right): white balance and tone curve applied to the finished image
  /// (default linear, unit gains: the image as rendered).
  std::array<CameraResponse, 2> response;
  /// Anti-aliasing of the edges between background objects (block faces, hole, plate,
  /// pool): rays per pixel along each axis, 2..6; 1 blends each edge pixel 30 % with its
  /// neighbours across the edge (cheap). Small objects (spheres, arms, rod, occluders) are
  /// always antialiased by their exact analytic coverage.
  int supersample = 1;
  /// The background (pool, block, plate) is traced every `background_scale` pixels and
  /// interpolated; edges between its objects are traced at full resolution. 1 traces every
  /// pixel (slow reference), 1..8.
  int background_scale = 4;

  bool IsValid(std::string* why) const;
};

/// An air bubble near the cameras (moves with the vehicle): bright rim where it reflects
/// totally, a demagnified and whitened view of what is behind it inside.
struct Bubble {
  geometry::Vec3 center_H = geometry::Vec3::Zero();  ///< m, in H
  double radius_m = 0.003;
};

/// An opaque matte sphere in the pool (a fish, a diver's hand, debris), e.g. hiding one
/// marker sphere. A coloured occluder may be a distractor on purpose.
struct Occluder {
  geometry::Vec3 center_W = geometry::Vec3::Zero();  ///< m, in W
  double radius_m = 0.03;
  cv::Vec3d bgr{0.35, 0.35, 0.35};  ///< albedo 0..1
};

/// What changes from frame to frame besides the vehicle pose.
struct FrameEffects {
  double light_gain = 1.0;        ///< multiplies LightingOptions::gain this frame (lighting steps)
  std::optional<double> turbidity;  ///< overrides WaterOptions::turbidity this frame
  std::vector<Bubble> bubbles;
  std::vector<Occluder> occluders;  ///< at most SceneRenderer::kMaxOccluders
  std::uint64_t noise_seed = 0;   ///< selects this frame's noise (same seed, same image)
};

/// Work done by one Render call, for benchmarks and tuning.
struct RenderStats {
  long background_samples = 0;  ///< low-resolution background rays (both cameras)
  long detail_pixels = 0;       ///< pixels ray-cast at full resolution
  long supersampled_pixels = 0; ///< edge pixels with supersample² rays
  long bubble_pixels = 0;
};

class SceneRenderer {
 public:
  static constexpr int kMaxOccluders = 32;

  /// Precomputes per-camera ray tables (through the rig's distortion), pool textures and
  /// noise textures (~0.1 s). Throws std::invalid_argument on invalid options or world.
  SceneRenderer(const geometry::StereoRig& rig, const world::World& world,
                const SceneRenderOptions& options);
  ~SceneRenderer();
  SceneRenderer(SceneRenderer&&) noexcept;
  SceneRenderer& operator=(SceneRenderer&&) noexcept;

  /// Render both cameras with the vehicle at W_T_H (maps H into W). Images are CV_8UC3
  /// BGR of the rig's size. Const and thread-safe (scratch memory is per thread).
  StereoImages Render(const geometry::Isometry3& W_T_H, const FrameEffects& effects,
                      RenderStats* stats = nullptr) const;
  /// As Render, reusing the buffers of `out` when they have the right size and type.
  void RenderInto(const geometry::Isometry3& W_T_H, const FrameEffects& effects,
                  StereoImages* out, RenderStats* stats = nullptr) const;

  /// The vehicle pose in W that puts the marker at H_T_M: W_T_M · H_T_M⁻¹.
  geometry::Isometry3 VehiclePoseFor(const geometry::Isometry3& H_T_M) const;

  /// With `on`, Render takes the SSE2/scalar code even on a CPU with AVX2, as on one without
  /// (for the tests and benchmarks that compare the two: the images are the same). Not
  /// thread-safe against a concurrent Render. The kernels already on the SIMD layer
  /// (render/upsample_kernel.h, render/box_kernel.h) follow simd::ActiveTarget instead.
  void ForceSse2(bool on);
  /// Whether Render takes the AVX2 kernels: the CPU has AVX2 and ForceSse2 is off.
  bool UsesAvx2() const;

  const SceneRenderOptions& options() const;
  const world::World& world() const;
  const geometry::StereoRig& rig() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stereodock::render
