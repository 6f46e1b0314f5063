// The field table of ImageParams (docs/rendering.md has the renderer these settings enter).
#include "stereodock/sim/image_fields.h"

namespace stereodock::sim {

const params::Table<ImageParams>& ImageFields() {
  using params::Range;
  using P = ImageParams;
  static const params::Table<P> table = {
      params::Number<P>("turbidity", &P::turbidity, "–", Range::Closed(0, 1),
                        "0 clear tap water, 1 murky (visibility ≈ 1 m)"),
      params::Number<P>("light_gain", &P::light_gain, "–", Range::Closed(0, 10),
                        "initial global light level (sky, ambient, LEDs, backscatter)"),
      params::Flag<P>("leds", &P::leds, "the vehicle's two LEDs on"),
      params::Number<P>("noise_sigma", &P::noise_sigma, "DN", Range::Closed(0, 40),
                        "Gaussian sensor noise per channel (the renderer's own default is 1.5; its noise "
                        "texture holds up to 40 DN)"),
  };
  return table;
}

}  // namespace stereodock::sim
