// libFuzzer target: the scenario reader (sim::ParseScenario, which sim::LoadScenario calls on
// the file's bytes). Contract: a valid scenario or stereodock::InputError; anything else is a
// bug. An accepted scenario must also survive FormatScenario -> ParseScenario.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stereodock/common/errors.h"
#include "fuzz/roundtrip.h"
#include "stereodock/sim/scenario_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stereodock::sim::Scenario s = stereodock::sim::ParseScenario(text, "fuzz_scenario.yaml");
    stereodock::fuzz::ExpectRoundTrip(stereodock::sim::FormatScenario(s), [](const std::string& t) {
      (void)stereodock::sim::ParseScenario(t, "roundtrip.yaml");
    });
  } catch (const stereodock::InputError&) {
    // Clean rejection.
  }
  return 0;
}
