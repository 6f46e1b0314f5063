// libFuzzer target: the marker YAML reader (io::ParseMarker, which io::LoadMarker calls on
// the file's bytes). Contract: any input either yields a model or throws
// stereodock::InputError; anything else (crash, sanitizer report, other exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stereodock/common/errors.h"
#include "fuzz/roundtrip.h"
#include "stereodock/io/marker_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stereodock::marker::MarkerModel m = stereodock::io::ParseMarker(text, "fuzz.yaml");
    // A model the reader accepts must be valid and must survive a write/read round trip.
    std::string why;
    if (!m.IsValid(&why)) __builtin_trap();
    stereodock::fuzz::ExpectRoundTrip(stereodock::io::FormatMarker(m), [](const std::string& t) {
      (void)stereodock::io::ParseMarker(t, "roundtrip.yaml");
    });
  } catch (const stereodock::InputError&) {
    // Clean rejection.
  }
  return 0;
}
