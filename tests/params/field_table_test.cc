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

// The kinds beyond numbers: a text, a 3-vector, a nested map (of a member and of the struct's
// own rows), a list of records with a check across a record's keys, a required key and a key
// written only under a condition.
struct Point {
  double x = 0, y = 0, z = 0;
};
struct Vec3Like {  // what Vector needs of an Eigen vector
  static constexpr int RowsAtCompileTime = 3;
  double v[3] = {0, 0, 0};
  double& operator[](std::ptrdiff_t k) { return v[k]; }
  const double* data() const { return v; }
  std::ptrdiff_t size() const { return 3; }
};
struct Stop {
  std::string name;
  double wait_s = 1.0;
  double limit_s = 5.0;
};
struct Route {
  std::string title = "route";
  Vec3Like start_m;
  Point offset;
  std::vector<Stop> stops;
  int repeat = 0;
  bool has_note = false;
};

const Table<Point>& PointFields() {
  static const Table<Point> t = {
      Number<Point>("x", &Point::x, "m", Range::Closed(-1, 1), "x"),
      Number<Point>("z", &Point::z, "m", Range::Any(), "z"),
  };
  return t;
}
const Table<Stop>& StopFields() {
  static const Table<Stop> t = {
      Text<Stop>("name", &Stop::name, "its name").Required(),
      Number<Stop>("wait_s", &Stop::wait_s, "s", Range::Above(0), "the wait"),
      Number<Stop>("limit_s", &Stop::limit_s, "s", Range::Above(0), "not below wait_s"),
  };
  return t;
}
const Table<Route>& RouteFields() {
  static const Table<Route> t = {
      Text<Route>("title", &Route::title, "a title").Required(),
      Vector<Route>("start_m", &Route::start_m, "m", Range::Closed(-2, 2), "[x, y, z]", "a position"),
      Map<Route>("offset", &Route::offset, PointFields(), "a member's map"),
      Records<Route, Stop>("stops", &Route::stops, StopFields(), "a list",
                           [](const Route&, Stop& s, std::string* key, std::string* why) {
                             if (s.limit_s >= s.wait_s) return true;
                             *key = "limit_s";
                             *why = "must not be below wait_s";
                             return false;
                           }),
      Group<Route>("extra", {Integer<Route>("repeat", &Route::repeat, "–", Range::AtLeast(0), "a count")
                                 .WrittenIf([](const Route& r) { return r.repeat > 0; })},
                   "the struct's own rows in a map"),
  };
  return t;
}

Route ReadRoute(const std::string& yaml) {
  const io::YamlReader r("route.yaml");
  Route t;
  io::ReadSection(r, r.LoadMap(yaml), "route", RouteFields(), &t);
  return t;
}
std::string WriteRoute(const Route& t) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  io::WriteSection(e, "route", RouteFields(), t);
  e << YAML::EndMap;
  return e.c_str();
}

TEST(FieldYamlTest, TextVectorMapRecordsRequiredAndConditionalKeys) {
  const Route t = ReadRoute(
      "route: {title: r1, start_m: [0.5, -1, 2], offset: {x: 0.25}, stops: [{name: a, wait_s: 2, limit_s: 3}, "
      "{name: b}], extra: {repeat: 4}}\n");
  EXPECT_EQ(t.title, "r1");
  EXPECT_EQ(t.start_m.v[0], 0.5);
  EXPECT_EQ(t.start_m.v[2], 2.0);
  EXPECT_EQ(t.offset.x, 0.25);
  ASSERT_EQ(t.stops.size(), 2u);
  EXPECT_EQ(t.stops[0].name, "a");
  EXPECT_EQ(t.stops[0].limit_s, 3.0);
  EXPECT_EQ(t.stops[1].wait_s, 1.0);
  EXPECT_EQ(t.repeat, 4);
  const std::string written = WriteRoute(t);
  EXPECT_EQ(WriteRoute(ReadRoute(written)), written);
  EXPECT_NE(written.find("start_m: [0.5, -1, 2]"), std::string::npos) << written;
  EXPECT_NE(written.find("repeat: 4"), std::string::npos) << written;
  Route none = t;
  none.repeat = 0;
  EXPECT_EQ(WriteRoute(none).find("repeat"), std::string::npos) << "written only when positive";
  std::string why;
  EXPECT_TRUE(CheckFields(RouteFields(), t, &why)) << why;
  Route bad = t;
  bad.start_m.v[1] = 3.0;
  EXPECT_FALSE(CheckFields(RouteFields(), bad, &why));
  EXPECT_EQ(why, "start_m[1] must be in -2..2, got 3");
  bad = t;
  bad.stops[1].wait_s = -1;
  EXPECT_FALSE(CheckFields(RouteFields(), bad, &why));
  EXPECT_EQ(why, "stops[1].wait_s must be positive, got -1");
  bad = t;
  bad.offset.x = 2;
  EXPECT_FALSE(CheckFields(RouteFields(), bad, &why));
  EXPECT_EQ(why, "offset.x must be in -1..1, got 2");

  const struct {
    const char* yaml;
    const char* field;
    const char* reason;
  } errors[] = {
      {"route: {start_m: [0, 0, 0]}\n", "route.title", "missing"},
      {"route: {title: [a]}\n", "route.title", "must be text"},
      {"route: {title: t, start_m: [0, 0]}\n", "route.start_m", "must be a list of 3 numbers [x, y, z], got a list of 2"},
      {"route: {title: t, start_m: [0, 0, 3]}\n", "route.start_m[2]", "must be in -2..2, got 3"},
      {"route: {title: t, start_m: [0, x, 0]}\n", "route.start_m[1]", "must be a number"},
      {"route: {title: t, offset: {y: 1}}\n", "route.offset.y", "unknown key"},
      {"route: {title: t, offset: 3}\n", "route.offset", "must be a map"},
      {"route: {title: t, stops: {name: a}}\n", "route.stops", "must be a list"},
      {"route: {title: t, stops: [{name: a}, {wait_s: 1}]}\n", "route.stops[1].name", "missing"},
      {"route: {title: t, stops: [{name: a, wait: 1}]}\n", "route.stops[0].wait", "unknown key"},
      {"route: {title: t, stops: [{name: a, wait_s: 9}]}\n", "route.stops[0].limit_s", "must not be below wait_s"},
      {"route: {title: t, extra: {repeat: -1}}\n", "route.extra.repeat", "must not be negative"},
  };
  for (const auto& c : errors) {
    try {
      ReadRoute(c.yaml);
      ADD_FAILURE() << c.yaml << " was read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "route.yaml");
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
    }
  }
}

TEST(FieldTableTest, DocRowsFlattenMapsAndRecords) {
  const std::vector<DocRow> rows = DocRows(RouteFields());
  std::vector<std::string> keys;
  for (const DocRow& r : rows) keys.push_back(r.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"`title`", "`start_m`", "`offset`", "`offset.x`", "`offset.z`", "`stops`",
                                            "`stops[].name`", "`stops[].wait_s`", "`stops[].limit_s`", "`extra`",
                                            "`extra.repeat`"}));
  EXPECT_EQ(rows[0].default_value, "required");
  EXPECT_EQ(rows[1].default_value, "[0, 0, 0]");
  EXPECT_EQ(rows[1].valid, "3 numbers [x, y, z], each [-2, 2]");
}

}  // namespace
}  // namespace stereodock::params
