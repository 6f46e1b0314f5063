// Field tables (params/field_table.h) and their YAML codec (io/field_yaml.h): ranges with
// open and closed ends, the checks of IsValid, the docs' rows, and every table of the
// library read back from what its writer wrote.
#include "stereodock/params/field_table.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "stereodock/common/errors.h"
#include "stereodock/control/controller_fields.h"
#include "stereodock/docking/docking_fields.h"
#include "stereodock/io/field_yaml.h"
#include "stereodock/pipeline/estimator_fields.h"
#include "stereodock/sim/disturbance_fields.h"
#include "stereodock/sim/image_fields.h"
#include "stereodock/sim/thruster_fields.h"

namespace stereodock::params {
namespace {

enum class Colour { kRed, kGreen };
struct Toy {
  double gain = 2.0;
  double angle_rad = 0.5;
  int count = 3;
  bool on = true;
  Colour colour = Colour::kGreen;
  struct Inner {
    double depth_m = 0.25;
  } inner;
};

const Table<Toy>& ToyFields() {
  static const Table<Toy> t = {
      Number<Toy>("gain", &Toy::gain, "V/m", Range::OpenClosed(0, 5), "a gain"),
      Number<Toy>("angle_deg", &Toy::angle_rad, "deg", Range::Closed(0, 90), "an angle").Scaled(kDegrees),
      Integer<Toy>("count", &Toy::count, "–", Range::Closed(1, 10), "a count"),
      Flag<Toy>("on", &Toy::on, "a switch"),
      Choice<Toy>("colour", &Toy::colour, {"red", "green"}, "a choice"),
      Number<Toy>("depth_m", [](auto& s) -> auto& { return s.inner.depth_m; }, "m", Range::AtLeast(0), "nested")
          .NotInFile(),
  };
  return t;
}

TEST(FieldRangeTest, EndsAreOpenOrClosedAsDeclared) {
  EXPECT_FALSE(Range::OpenClosed(0, 2.5).Contains(0.0));
  EXPECT_TRUE(Range::OpenClosed(0, 2.5).Contains(2.5));
  EXPECT_TRUE(Range::ClosedOpen(0, 2.5).Contains(0.0));
  EXPECT_FALSE(Range::ClosedOpen(0, 2.5).Contains(2.5));
  EXPECT_TRUE(Range::Any().Contains(-1e300));
  for (const Range& r : {Range::Any(), Range::AtLeast(0), Range::Closed(-1, 1)}) {
    EXPECT_FALSE(r.Contains(std::nan("")));
    EXPECT_FALSE(r.Contains(INFINITY));
  }
  EXPECT_EQ(Range::AtLeast(0).Requirement(), "must not be negative");
  EXPECT_EQ(Range::Above(0).Requirement(), "must be positive");
  EXPECT_EQ(Range::Closed(0, 2.5).Requirement(), "must be in 0..2.5");
  EXPECT_EQ(Range::OpenClosed(0, 2.5).Requirement(), "must be in (0, 2.5]");
  EXPECT_EQ(Range::ClosedOpen(0, 2.5).Notation(), "[0, 2.5)");
  EXPECT_EQ(Range::AtLeast(1).Notation(), "≥ 1");
  EXPECT_EQ(Range::Any().Notation(), "any");
}

TEST(FieldTableTest, CheckFieldsNamesTheKeyAndItsRangeInFileUnits) {
  std::string why;
  EXPECT_TRUE(CheckFields(ToyFields(), Toy{}, &why)) << why;
  Toy t;
  t.angle_rad = 2.0;  // 114.6°
  EXPECT_FALSE(CheckFields(ToyFields(), t, &why));
  EXPECT_EQ(why, "angle_deg must be in 0..90, got 114.592");
  t = Toy{};
  t.gain = 0.0;
  EXPECT_FALSE(CheckFields(ToyFields(), t, &why));
  EXPECT_EQ(why, "gain must be in (0, 5], got 0");
  t = Toy{};
  t.inner.depth_m = std::nan("");
  EXPECT_FALSE(CheckFields(ToyFields(), t, &why));
  EXPECT_EQ(why, "depth_m must be finite");
  t = Toy{};
  t.colour = static_cast<Colour>(7);
  EXPECT_FALSE(CheckFields(ToyFields(), t, &why));
  EXPECT_EQ(why, "colour is not one of its choices");
}

TEST(FieldTableTest, DocRowsShowTheDefaultsInFileUnits) {
  const std::vector<DocRow> rows = DocRows(ToyFields());
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].default_value, "2");
  EXPECT_EQ(rows[0].valid, "(0, 5]");
  EXPECT_EQ(rows[1].default_value, "28.6479");
  EXPECT_EQ(rows[2].valid, "[1, 10] (integer)");
  EXPECT_EQ(rows[3].default_value, "true");
  EXPECT_EQ(rows[4].default_value, "`green`");
  EXPECT_EQ(rows[4].valid, "`red`, `green`");
  EXPECT_NE(rows[5].doc.find("not a scenario key"), std::string::npos);
  const std::string md = MarkdownTable(rows);
  EXPECT_EQ(md.substr(0, md.find('\n')), "| key | unit | default | valid | meaning |");
  EXPECT_NE(md.find("| `angle_deg` | deg | 28.6479 | [0, 90] | an angle |\n"), std::string::npos) << md;
}

Toy Read(const std::string& yaml) {
  const io::YamlReader r("toy.yaml");
  Toy t;
  io::ReadSection(r, r.LoadMap(yaml), "toy", ToyFields(), &t);
  return t;
}

std::string Write(const Toy& t) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  io::WriteSection(e, "toy", ToyFields(), t);
  e << YAML::EndMap;
  return e.c_str();
}

TEST(FieldYamlTest, ReadsEachKindAndRejectsWhatTheTableDoesNotAllow) {
  const Toy t = Read("toy: {gain: 5, angle_deg: 90, count: 10, on: false, colour: red}\n");
  EXPECT_EQ(t.gain, 5.0);
  EXPECT_EQ(t.angle_rad, 90.0 * kDegrees.to_member);
  EXPECT_EQ(t.count, 10);
  EXPECT_FALSE(t.on);
  EXPECT_EQ(t.colour, Colour::kRed);
  std::string why;
  EXPECT_TRUE(CheckFields(ToyFields(), t, &why)) << why;  // the reader's limits pass IsValid's
  const struct {
    const char* yaml;
    const char* field;
    const char* reason;
  } bad[] = {
      {"toy: {gain: 0}\n", "toy.gain", "must be in (0, 5], got 0 (line 1)"},
      {"toy: {angle_deg: 91}\n", "toy.angle_deg", "must be in 0..90, got 91 (line 1)"},
      {"toy: {count: 2.5}\n", "toy.count", "must be an integer"},
      {"toy: {count: 0}\n", "toy.count", "must be in 1..10, got 0"},
      {"toy: {on: 3}\n", "toy.on", "true or false"},
      {"toy: {colour: blue}\n", "toy.colour", "must be one of red, green"},
      {"toy: {depth_m: 1}\n", "toy.depth_m", "unknown key (expected one of: gain, angle_deg, count, on, colour)"},
      {"toy: {gain: \"1\"}\n", "toy.gain", "quoted string"},
  };
  for (const auto& b : bad) {
    try {
      Read(b.yaml);
      ADD_FAILURE() << b.yaml << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "toy.yaml");
      EXPECT_EQ(e.field(), b.field) << e.what();
      EXPECT_NE(e.reason().find(b.reason), std::string::npos) << e.what();
    }
  }
}

// Any value in a field's range, written and read back, is the same value.
template <typename S>
void ExpectRoundTrips(const Table<S>& table, std::mt19937_64& rng) {
  for (int trial = 0; trial < 50; ++trial) {
    S s{};
    for (const auto& f : table) {
      if (!f.in_file || f.alternative) continue;
      double v = 0.0;  // in file units
      switch (f.kind) {
        case Kind::kBool: v = static_cast<double>(rng() % 2); break;
        case Kind::kChoice: v = static_cast<double>(rng() % f.choices.size()); break;
        default: {
          const double lo = std::isfinite(f.range.min) ? f.range.min : -100.0;
          const double hi = std::isfinite(f.range.max) ? f.range.max : lo + 100.0;
          v = std::round(std::uniform_real_distribution<double>(lo, hi)(rng) * 1000.0) / 1000.0;
          if (f.kind == Kind::kInteger) v = std::round(v);
          v = std::clamp(v, lo, hi);
          if (!f.range.Contains(v)) v = f.get(S{}) * f.scale.to_file;
        }
      }
      f.set(s, f.kind == Kind::kNumber ? v * f.scale.to_member : v);
    }
    YAML::Emitter e;
    e.SetDoublePrecision(10);
    e << YAML::BeginMap;
    io::WriteSection(e, "t", table, s);
    e << YAML::EndMap;
    const io::YamlReader r("written.yaml");
    S back{};
    io::ReadSection(r, r.LoadMap(e.c_str()), "t", table, &back);
    for (const auto& f : table) {
      if (f.in_file && !f.alternative) {
        EXPECT_EQ(f.get(back), f.get(s)) << f.key << " in\n" << e.c_str();
      }
    }
  }
}

TEST(FieldYamlTest, WhatIsWrittenReadsBackToTheSameValues) {
  std::mt19937_64 rng(17);
  ExpectRoundTrips(ToyFields(), rng);
  ExpectRoundTrips(control::ControllerFields(), rng);
  ExpectRoundTrips(pipeline::EstimatorFields(), rng);
  ExpectRoundTrips(docking::DockingFields(), rng);
  ExpectRoundTrips(sim::ImageFields(), rng);
  ExpectRoundTrips(sim::BubblesFields(), rng);
  ExpectRoundTrips(sim::ThrusterFields(), rng);
}

TEST(FieldYamlTest, TheWriterWritesEveryFileKeyInTheTablesOrder) {
  EXPECT_EQ(Write(Toy{}), "toy:\n  gain: 2\n  angle_deg: 28.64788976\n  count: 3\n  on: true\n  colour: green");
  EXPECT_NEAR(Read(Write(Toy{})).angle_rad, Toy{}.angle_rad, 1e-9);  // 10 digits, as the scenario writer
}

}  // namespace
}  // namespace stereodock::params
