// docs/parameters.md's tables of the options structs with field tables are generated from
// those tables (params::DocRows): this test fails while a table in the doc differs, and
// rewrites the doc when run with STEREODOCK_WRITE_PARAMETER_DOCS=1.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/control/controller_fields.h"
#include "stereodock/docking/docking_fields.h"
#include "stereodock/params/field_table.h"
#include "stereodock/pipeline/estimator_fields.h"
#include "stereodock/sim/disturbance_fields.h"
#include "stereodock/sim/image_fields.h"
#include "stereodock/sim/thruster_fields.h"
#include "stereodock_source_dir.h"

namespace stereodock {
namespace {

const char* const kDoc = STEREODOCK_SOURCE_DIR "/docs/parameters.md";
const char* const kRegenerate =
    "STEREODOCK_WRITE_PARAMETER_DOCS=1 build/release/tests/stereodock_tests --gtest_filter='ParameterDocs.*'";

struct GeneratedTable {
  std::string name;  ///< in the doc's markers: <!-- fields NAME: begin --> ... <!-- fields NAME: end -->
  std::string source;
  std::string markdown;
};

std::vector<GeneratedTable> Tables() {
  return {
      {"controller", "control::ControllerFields()",
       params::MarkdownTable(params::DocRows(control::ControllerFields()))},
      {"estimator", "pipeline::EstimatorFields()",
       params::MarkdownTable(params::DocRows(pipeline::EstimatorFields()))},
      {"docking", "docking::DockingFields()", params::MarkdownTable(params::DocRows(docking::DockingFields()))},
      {"image", "sim::ImageFields()", params::MarkdownTable(params::DocRows(sim::ImageFields()))},
      {"bubbles", "sim::BubblesFields()", params::MarkdownTable(params::DocRows(sim::BubblesFields()))},
      {"thruster", "sim::ThrusterFields()", params::MarkdownTable(params::DocRows(sim::ThrusterFields()))},
  };
}

std::string Begin(const GeneratedTable& t) {
  return "<!-- fields " + t.name + ": begin (generated from " + t.source + "; " +
         "the test ParameterDocs.* fails while it differs) -->\n";
}
std::string End(const GeneratedTable& t) { return "<!-- fields " + t.name + ": end -->"; }

TEST(ParameterDocs, TheTablesInTheDocAreTheFieldTables) {
  std::ifstream in(kDoc);
  ASSERT_TRUE(in) << kDoc;
  std::stringstream ss;
  ss << in.rdbuf();
  std::string doc = ss.str();
  const bool write = std::getenv("STEREODOCK_WRITE_PARAMETER_DOCS") != nullptr;
  bool changed = false;
  for (const GeneratedTable& t : Tables()) {
    const std::size_t b = doc.find(Begin(t));
    const std::size_t e = doc.find(End(t));
    ASSERT_NE(b, std::string::npos) << kDoc << " has no line " << Begin(t);
    ASSERT_NE(e, std::string::npos) << kDoc << " has no line " << End(t);
    ASSERT_LT(b, e);
    const std::size_t from = b + Begin(t).size();
    if (doc.compare(from, e - from, t.markdown) == 0) continue;
    if (write) {
      doc.replace(from, e - from, t.markdown);
      changed = true;
    } else {
      ADD_FAILURE() << kDoc << ": the " << t.name << " table differs from " << t.source
                    << "; regenerate it with\n  " << kRegenerate << "\nIt should read:\n" << t.markdown;
    }
  }
  if (changed) std::ofstream(kDoc) << doc;
}

}  // namespace
}  // namespace stereodock
