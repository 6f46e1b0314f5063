// docs/parameters.md's tables of the options structs with field tables are generated from
// those tables (params::DocRows): this test fails while a table in the doc differs, and
// rewrites the doc when run with STEREODOCK_WRITE_PARAMETER_DOCS=1.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/params/field_table.h"
#include "stereodock/sim/parameter_tables.h"
#include "stereodock_source_dir.h"

namespace stereodock {
namespace {

const char* const kDoc = STEREODOCK_SOURCE_DIR "/docs/parameters.md";
const char* const kRegenerate =
    "STEREODOCK_WRITE_PARAMETER_DOCS=1 build/release/tests/stereodock_tests --gtest_filter='ParameterDocs.*'";

TEST(ParameterDocs, TheTablesInTheDocAreTheFieldTables) {
  std::ifstream in(kDoc);
  ASSERT_TRUE(in) << kDoc;
  std::stringstream ss;
  ss << in.rdbuf();
  std::string doc = ss.str();
  const bool write = std::getenv("STEREODOCK_WRITE_PARAMETER_DOCS") != nullptr;
  bool changed = false;
  for (const sim::ParameterTable& t : sim::ParameterTables()) {
    const std::string markdown = params::MarkdownTable(t.rows);
    const std::size_t b = doc.find(sim::BeginMarker(t));
    const std::size_t e = doc.find(sim::EndMarker(t));
    ASSERT_NE(b, std::string::npos) << kDoc << " has no line " << sim::BeginMarker(t);
    ASSERT_NE(e, std::string::npos) << kDoc << " has no line " << sim::EndMarker(t);
    ASSERT_LT(b, e);
    const std::size_t from = b + sim::BeginMarker(t).size();
    if (doc.compare(from, e - from, markdown) == 0) continue;
    if (write) {
      doc.replace(from, e - from, markdown);
      changed = true;
    } else {
      ADD_FAILURE() << kDoc << ": the " << t.name << " table differs from " << t.source
                    << "; regenerate it with\n  " << kRegenerate << "\nIt should read:\n" << markdown;
    }
  }
  if (changed) std::ofstream(kDoc) << doc;
}

}  // namespace
}  // namespace stereodock
