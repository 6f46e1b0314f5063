// SceneRenderer's public face (scene_renderer.h) and the order of its stages: per camera the
// per-frame setup (frame_setup.cc), then the seven stages of CameraPass (camera_pass.h), then
// the camera response (camera_response.h). The model is in docs/rendering.md; its "Code
// layout" section lists the files of the stages.
#include "stereodock/render/scene_renderer.h"

#include <algorithm>
#include <stdexcept>

#include "stereodock/common/check.h"
#include "stereodock/render/camera_pass.h"

namespace stereodock::render {

using geometry::Isometry3;
using geometry::Side;
using internal::BuildTransmittance;
using internal::HasAvx2;

SceneRenderer::Impl::CameraPass::CameraPass(const Impl& scene, int cam, const CameraFrame& f, const FrameEffects& fe,
                                            Scratch* sc, cv::Mat* out)
    : im_(scene),
      cam_(cam),
      f_(f),
      fe_(fe),
      sc_(sc),
      out_(out),
      width_(scene.width),
      height_(scene.height),
      use_avx2_(HasAvx2() && !scene.force_sse2),
      noisy_(scene.noise.enabled()),
      rays_(scene.rays[cam].data()),
      focal_px_(static_cast<float>(scene.rig.camera(geometry::kSides[cam]).intrinsics().fx))
#if defined(__x86_64__) && defined(__GNUC__)
      ,
      shade_k_{&f, static_cast<float>(scene.options.light.ground_fraction), scene.beam_inv_se, scene.shininess},
      box_k_{f.R_MC, f.o_M,         scene.block.lo, scene.block.hi, scene.plate.lo, scene.plate.hi,
             scene.hole_y, scene.hole_z, scene.hole_r}
#endif
{
  const internal::NoiseTexture::Offsets offsets = scene.noise.For(fe.noise_seed, cam);
  sc->noise_rows.resize(height_);
  for (int y = 0; y < height_; ++y) sc->noise_rows[y] = noisy_ ? scene.noise.Row(offsets, y) : nullptr;
  for (int k = 0; k < 6; ++k) face_n_[k] = f.R_CM * internal::BoxFaceNormal(k);
}

void SceneRenderer::Impl::RenderCamera(int cam, const CameraFrame& f, const FrameEffects& fe,
                                       Scratch* sc, cv::Mat* out, RenderStats* st) const {
  CameraPass pass(*this, cam, f, fe, sc, out);
  pass.ReducedBackground();
  pass.MarkDisagreeingCells();
  pass.InterpolateToFullSize();
  pass.MarkPixelsToCast();
  const long cast = pass.CastMarkedPixels();
  const long edges = pass.AntialiasEdges();
  pass.ClearMarks();
  const long bubbles = pass.DrawBubbles();
  if (st) {
    st->background_samples += static_cast<long>(reduced_w) * reduced_h;
    st->detail_pixels += cast;
    st->supersampled_pixels += edges;
    st->bubble_pixels += bubbles;
  }
}

SceneRenderer::SceneRenderer(const geometry::StereoRig& rig, const world::World& world,
                             const SceneRenderOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SceneRenderOptions: " + why);
  if (!world.IsValid(&why)) throw std::invalid_argument("World: " + why);
  for (int c = 0; c < 2; ++c)
    if (!rig.camera(geometry::kSides[c]).intrinsics().IsValid(&why))
      throw std::invalid_argument("StereoRig: " + why);
  if (rig.camera(Side::kLeft).width() != rig.camera(Side::kRight).width() ||
      rig.camera(Side::kLeft).height() != rig.camera(Side::kRight).height())
    throw std::invalid_argument("StereoRig: both cameras must have the same image size");
  if (rig.width() < 16 || rig.height() < 16 || rig.width() > 4096)
    throw std::invalid_argument("StereoRig: image width must be in 16..4096, height >= 16");
  impl_ = std::make_unique<Impl>(rig, world, options);
}

SceneRenderer::~SceneRenderer() = default;
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;

const SceneRenderOptions& SceneRenderer::options() const { return impl_->options; }
void SceneRenderer::ForceSse2(bool on) { impl_->force_sse2 = on; }
bool SceneRenderer::UsesAvx2() const { return HasAvx2() && !impl_->force_sse2; }
const world::World& SceneRenderer::world() const { return impl_->world; }
const geometry::StereoRig& SceneRenderer::rig() const { return impl_->rig; }

Isometry3 SceneRenderer::VehiclePoseFor(const Isometry3& H_T_M) const {
  return impl_->world.station.W_T_M * H_T_M.inverse();
}

StereoImages SceneRenderer::Render(const Isometry3& W_T_H, const FrameEffects& effects,
                                   RenderStats* stats) const {
  StereoImages out;
  RenderInto(W_T_H, effects, &out, stats);
  return out;
}

void SceneRenderer::RenderInto(const Isometry3& W_T_H, const FrameEffects& effects,
                               StereoImages* out, RenderStats* stats) const {
  STEREODOCK_CHECK(out != nullptr);
  STEREODOCK_CHECK_MSG(static_cast<int>(effects.occluders.size()) <= kMaxOccluders,
                       "at most " << kMaxOccluders << " occluders per frame");
  thread_local Scratch scratch;
  thread_local CameraFrame frame;
  const Impl& im = *impl_;
  const V3* T = im.transmittance.data();
  if (effects.turbidity && std::clamp(*effects.turbidity, 0.0, 1.0) != im.options.water.turbidity) {
    const cv::Vec3d c = im.options.water.Attenuation(std::clamp(*effects.turbidity, 0.0, 1.0));
    if (scratch.turbid_attenuation != c || scratch.turbid_transmittance.empty()) {
      BuildTransmittance(c, &scratch.turbid_transmittance);
      scratch.turbid_attenuation = c;
    }
    T = scratch.turbid_transmittance.data();
  }
  for (int c = 0; c < 2; ++c) {
    im.BuildFrame(c, W_T_H, effects, T, &frame);
    im.RenderCamera(c, frame, effects, &scratch, &out->image[c], stats);
    ApplyCameraResponse(im.options.response[c], &out->image[c]);  // nothing at the default (linear)
  }
}

}  // namespace stereodock::render
