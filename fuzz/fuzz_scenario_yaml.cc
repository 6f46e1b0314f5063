// libFuzzer target: the scenario reader (io::ParseScenario, which io::LoadScenario calls on
// the file's bytes). Contract: a valid scenario or stereodock::InputError; anything else is a
// bug. An accepted scenario must also survive FormatScenario -> ParseScenario.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stereodock/common/errors.h"
#include "fuzz/roundtrip.h"
#include "stereodock/io/scenario_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stereodock::sim::Scenario s = stereodock::io::ParseScenario(text, "fuzz_scenario.yaml");
    stereodock::fuzz::ExpectRoundTrip(stereodock::io::FormatScenario(s), [](const std::string& t) {
      (void)stereodock::io::ParseScenario(t, "roundtrip.yaml");
    });
  } catch (const stereodock::InputError&) {
    // Clean rejection.
  }
  return 0;
}
