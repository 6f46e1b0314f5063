// Shared by the YAML fuzz targets: what a reader accepted, its writer must write in a form
// the reader accepts again. A rejection of the written text is a bug, reported by abort().
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "stereodock/common/errors.h"

namespace stereodock::fuzz {

template <class Parse>
void ExpectRoundTrip(const std::string& written, Parse parse) {
  try {
    parse(written);
  } catch (const InputError& e) {
    std::fprintf(stderr, "round trip failed: %s\n--- written text ---\n%s\n", e.what(),
                 written.c_str());
    std::abort();
  }
}

}  // namespace stereodock::fuzz
