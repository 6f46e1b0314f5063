// The field table of MaskOptions (docs/colour.md has the adaptive gates these tune).
#include "stereodock/vision/mask_fields.h"

namespace stereodock::vision {

const params::Table<MaskOptions>& MaskFields() {
  using params::Range;
  using O = MaskOptions;
  static const params::Table<O> table = {
      params::Flag<O>("adaptive", &O::adaptive,
                      "white balance and gates adapted to the water once per frame; false: the marker file's "
                      "fixed gates (docs/files.md), no white balance; the scenario's `estimator.colour_masks`")
          .NotInFile(),
      params::Integer<O>("stats_step_px", &O::stats_step_px, "px", Range::Closed(1, 64),
                         "statistics from every n-th pixel in x and y"),
      params::Number<O>("white_balance_strength", &O::white_balance_strength, "–", Range::Closed(0, 1),
                        "exponent of the white-balance gains (0: none, 1: the water exactly grey)"),
      params::Number<O>("max_gain", &O::max_gain, "–", Range::Closed(1, 1.95),
                        "gains limited to [1 / this, this]"),
      params::Number<O>("min_saturation", &O::min_saturation, "–", Range::Closed(0, 0.99),
                        "alpha (the saturation line's slope) of the windows away from the grey hue, and the "
                        "least; never above the marker's `saturation_min`"),
      params::Number<O>("grey_factor", &O::grey_factor, "–", Range::Closed(0, 4),
                        "alpha ≥ this × the balanced grey's saturation in a window near the grey's hue"),
      params::Number<O>("grey_hue_margin_deg", &O::grey_hue_margin_deg, "deg", Range::Closed(0, 180),
                        "a hue window within this of the hue a grey surface takes from the balance takes that "
                        "alpha"),
      params::Number<O>("noise_factor", &O::noise_factor, "–", Range::Closed(0, 20),
                        "beta (the chroma floor) ≥ this × the estimated sensor noise σ"),
      params::Number<O>("min_chroma_dn", &O::min_chroma_dn, "DN", Range::Closed(0, 128), "beta never below this"),
      params::Number<O>("value_fraction", &O::value_fraction, "–", Range::Closed(0, 1),
                        "the value gate becomes min(marker `value_min`, this × median V of the samples)"),
      params::Number<O>("grey_surface_area_fraction", &O::grey_surface_area_fraction, "fraction",
                        Range::Closed(0, 1),
                        "a grey surface is taken to be in view (the grey-hue windows get a neutral grey's "
                        "line) when more than this fraction of the samples is explainable as one (1: never)"),
  };
  return table;
}

}  // namespace stereodock::vision
