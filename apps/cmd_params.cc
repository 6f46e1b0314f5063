// `stereodock params [--markdown]`: every parameter of the scenario's options structs (key,
// default, unit, valid values, meaning), from the field tables (sim/parameter_tables.h), so
// that users see them all without reading the docs; --markdown prints the tables exactly as
// docs/parameters.md holds them between its markers.
#include <algorithm>
#include <array>
#include <iostream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "stereodock/params/field_table.h"
#include "stereodock/sim/parameter_tables.h"

namespace stereodock::apps {
namespace {

// Characters as a terminal shows them (UTF-8: the bytes that do not continue a character).
std::size_t DisplayWidth(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// Markdown's code quotes and escaped bars as plain text.
std::string Plain(const std::string& md) {
  std::string s;
  for (std::size_t i = 0; i < md.size(); ++i) {
    if (md[i] == '`') continue;
    if (md[i] == '\\' && i + 1 < md.size() && md[i + 1] == '|') continue;
    s += md[i];
  }
  return s;
}

// One table: a heading, then one line per key with the columns aligned.
void PrintPlain(const sim::ParameterTable& t, std::ostream& os) {
  os << sim::PlaceOf(t) << ": " << t.of << "\n";
  std::vector<std::array<std::string, 5>> lines = {{"key", "default", "unit", "valid", "meaning"}};
  for (const params::DocRow& r : t.rows)
    lines.push_back({sim::DottedKey(t, Plain(r.key)), Plain(r.default_value), Plain(r.unit), Plain(r.valid), Plain(r.doc)});
  std::array<std::size_t, 4> width{};
  for (const auto& l : lines)
    for (std::size_t c = 0; c < width.size(); ++c) width[c] = std::max(width[c], DisplayWidth(l[c]));
  for (const auto& l : lines) {
    os << "  ";
    for (std::size_t c = 0; c < width.size(); ++c) os << l[c] << std::string(width[c] - DisplayWidth(l[c]) + 2, ' ');
    os << l[4] << "\n";
  }
}

void PrintMarkdown(const sim::ParameterTable& t, std::ostream& os) {
  os << "### `" << sim::PlaceOf(t) << "`: " << t.of << "\n\n"
     << sim::BeginMarker(t) << params::MarkdownTable(t.rows) << sim::EndMarker(t) << "\n";
}

}  // namespace

Command AddParamsCommand(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "params",
      "Print every scenario parameter from the field tables: its key (the dotted path `--set` and suites' "
      "`set:` take), default, unit, valid values and meaning (docs/parameters.md).");
  sub->add_flag("--markdown", *markdown,
                "print the Markdown tables as docs/parameters.md holds them (with their generated-table markers)");
  return {sub, [markdown] {
            bool first = true;
            for (const sim::ParameterTable& t : sim::ParameterTables()) {
              if (!first) std::cout << "\n";
              first = false;
              if (*markdown) PrintMarkdown(t, std::cout);
              else PrintPlain(t, std::cout);
            }
            return 0;
          }};
}

}  // namespace stereodock::apps
