// The numerics table (api/numerics_table.hpp): each row is what the parser accepts and rejects
// and what the effective parameters echo. The served OpenAPI schema is checked against the same
// rows in tests/server/test_server.cpp (ServerTest.OpenApiNumericsSchemaIsTheTable).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "slosh/api/job.hpp"
#include "slosh/api/numerics_table.hpp"

namespace slosh::api {
namespace {

using nlohmann::json;

json job_with_numerics(const json& numerics) {
  json doc = json::parse(R"({
    "tank": {"length": 0.4, "breadth": 0.3, "height": 0.4, "fill_height": 0.1},
    "excitation": {"record": {"dt": 0.01, "accel": [0.0, 0.1, -0.2, 0.05, 0.0], "units": "g"}}
  })");
  doc["numerics"] = numerics;
  return doc;
}

// Limits that a single field at the edge of its range cannot reach (100000 particles across,
// a step of 1e-9 s): the rows' ranges, not the cost limits, are under test here.
ParseContext roomy() {
  ParseContext ctx;
  ctx.limits.max_particles = std::int64_t{1} << 50;
  ctx.limits.max_steps = std::int64_t{1} << 50;
  return ctx;
}

// The reason of the ValidationError that parsing numerics gives at numerics.<field>; fails the
// test when it is accepted or fails elsewhere.
std::string rejection(const json& numerics, const std::string& field) {
  try {
    parse_job(job_with_numerics(numerics), roomy());
    ADD_FAILURE() << numerics.dump() << " was accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "numerics." + field) << e.what();
    return e.reason();
  }
  return {};
}

std::string g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The interval as the error messages write it: "[1, 6]", "(0, 0.01]".
std::string interval(const NumericsField& f) {
  auto bound = [&](double v) {
    return f.type == FieldType::kInteger ? std::to_string(static_cast<long long>(v)) : g(v);
  };
  return std::string(f.range.min_exclusive ? "(" : "[") + bound(f.range.min) + ", " +
         bound(f.range.max) + (f.range.max_exclusive ? ")" : "]");
}

// Values a row accepts: both ends of its range (just inside an open end) and its middle, every
// choice, both booleans, the alternative string.
std::vector<json> accepted_values(const NumericsField& f) {
  std::vector<json> values;
  const FieldRange& r = f.range;
  switch (f.type) {
    case FieldType::kNumber: {
      const double inside = 1e-6 * (r.max - r.min);
      values = {r.min_exclusive ? r.min + inside : r.min, 0.5 * (r.min + r.max),
                r.max_exclusive ? r.max - inside : r.max};
      if (f.alternative) values.push_back(f.alternative);
      break;
    }
    case FieldType::kInteger:
      values = {json(static_cast<std::int64_t>(r.min) + (r.min_exclusive ? 1 : 0)),
                json(static_cast<std::int64_t>(r.max) - (r.max_exclusive ? 1 : 0))};
      // the rows across the depth are bounded by the spacing along the length too (dy/dx in
      // [0.5, 2], tests/api/test_job.cpp): at the paper's 60 across its 0.1 m fill takes 8 to
      // 30 rows; the range's 100000 is for a tank as deep against its spacing
      if (std::string(f.name) == "particles_y") values = {json(0), json(8), json(29)};
      break;
    case FieldType::kBoolean: values = {true, false}; break;
    case FieldType::kChoice:
      for (const std::string& c : f.choices) values.push_back(c);
      break;
  }
  return values;
}

std::vector<std::string> member_names() {
  std::vector<std::string> names;
  for (const NumericsField& f : numerics_fields())
    if (!f.is_selector()) names.push_back(f.name);
  return names;
}

TEST(NumericsTable, EveryKeyOnceSelectorsFirst) {
  std::set<std::string> names;
  bool members_started = false;
  for (const NumericsField& f : numerics_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << "twice: " << f.name;
    EXPECT_NE(std::string(f.doc), "") << f.name;
    EXPECT_EQ(find_numerics_field(f.name), &f);
    // a member reads and writes core::NumericsSpec; a selector has a place in parse_job instead
    EXPECT_EQ(f.get == nullptr, f.set == nullptr) << f.name;
    if (!f.is_selector()) members_started = true;
    EXPECT_FALSE(members_started && f.is_selector()) << f.name << " after the members";
    if (f.type == FieldType::kNumber || f.type == FieldType::kInteger) {
      EXPECT_LT(f.range.min, f.range.max) << f.name;
    }
    if (f.type == FieldType::kChoice) {
      EXPECT_FALSE(f.choices.empty()) << f.name;
    }
  }
  for (const char* selector : {"preset", "resolution", "tolerance"})
    ASSERT_NE(find_numerics_field(selector), nullptr) << selector;
  EXPECT_EQ(find_numerics_field("warp_drive"), nullptr);
}

// One instance per row of core::NumericsSpec, named by its field.
class NumericsRow : public ::testing::TestWithParam<std::string> {
 protected:
  const NumericsField& field() const { return *find_numerics_field(GetParam()); }
};

TEST_P(NumericsRow, AcceptsItsRangeAndEchoesIt) {
  const NumericsField& f = field();
  for (const json& value : accepted_values(f)) {
    const JobSpec job = parse_job(job_with_numerics({{f.name, value}}), roomy());
    // the value lands in the member...
    EXPECT_EQ(f.get(job.numerics), value) << f.name << " = " << value;
    // ...and is echoed (particles_y: the count used, which 0 derives from the spacing)
    const json echoed = effective_parameters(job)["numerics"][f.name];
    if (f.echo) {
      EXPECT_EQ(echoed, f.echo(sim_params(job))) << f.name << " = " << value;
    } else {
      EXPECT_EQ(echoed, value) << f.name << " = " << value;
    }
    // everything else stays the paper preset's
    for (const NumericsField& other : numerics_fields()) {
      if (other.is_selector() || &other == &f) continue;
      EXPECT_EQ(other.get(job.numerics), other.get(core::NumericsSpec{}))
          << other.name << " changed by " << f.name << " = " << value;
    }
  }
}

TEST_P(NumericsRow, RejectsOutsideItsRangeNamingIt) {
  const NumericsField& f = field();
  const FieldRange& r = f.range;
  std::vector<json> outside;
  if (f.type == FieldType::kNumber) {
    const double step = 1e-3 * (r.max - r.min);
    outside = {r.min_exclusive ? r.min : r.min - step, r.max_exclusive ? r.max : r.max + step};
  } else if (f.type == FieldType::kInteger) {
    outside = {json(static_cast<std::int64_t>(r.min) - (r.min_exclusive ? 0 : 1)),
               json(static_cast<std::int64_t>(r.max) + (r.max_exclusive ? 0 : 1))};
  }
  for (const json& value : outside)
    EXPECT_NE(rejection({{f.name, value}}, f.name).find("must be in " + interval(f)),
              std::string::npos)
        << f.name << " = " << value;
  // a choice outside the list is named with the list
  if (f.type == FieldType::kChoice) {
    const std::string reason = rejection({{f.name, "no_such_choice"}}, f.name);
    for (const std::string& c : f.choices)
      EXPECT_NE(reason.find("\"" + c + "\""), std::string::npos) << reason;
  }
}

TEST_P(NumericsRow, RejectsTheWrongType) {
  const NumericsField& f = field();
  std::vector<json> wrong;
  switch (f.type) {
    case FieldType::kNumber: wrong = {"0.5", true, json::array({0.5}), json::object()}; break;
    case FieldType::kInteger: wrong = {10.5, "10", true, json::array({10})}; break;
    case FieldType::kBoolean: wrong = {1, "true", json::array({true})}; break;
    case FieldType::kChoice: wrong = {1, true, json::array({f.choices.front()})}; break;
  }
  for (const json& value : wrong)
    EXPECT_EQ(rejection({{f.name, value}}, f.name).rfind("must be ", 0), 0u)
        << f.name << " = " << value;
}

INSTANTIATE_TEST_SUITE_P(Members, NumericsRow, ::testing::ValuesIn(member_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// Each preset's effective numerics: exactly the member rows, each the preset's value.
TEST(NumericsTable, EffectiveParametersEchoEveryRow) {
  const std::vector<std::string> names = member_names();
  for (const std::string& preset : preset_names()) {
    const JobSpec job = parse_job(job_with_numerics({{"preset", preset}}));
    const json echoed = effective_parameters(job)["numerics"];
    EXPECT_EQ(echoed.size(), names.size()) << echoed.dump();
    const core::NumericsSpec expected = *preset_numerics(preset);
    for (const std::string& name : names) {
      const NumericsField& f = *find_numerics_field(name);
      ASSERT_TRUE(echoed.contains(name)) << preset << ": " << name;
      EXPECT_EQ(echoed[name], f.echo ? f.echo(sim_params(job)) : f.get(expected))
          << preset << ": " << name;
    }
    EXPECT_EQ(effective_parameters(job)["preset"], preset);
  }
  // particles_y 0 echoes the derived count: 15 in the paper's tank (seed section 3.3)
  EXPECT_EQ(effective_parameters(parse_job(job_with_numerics(json::object())))["numerics"]
                                ["particles_y"],
            15);
}

TEST(NumericsTable, SelectorsFollowTheirRows) {
  const NumericsField& preset = *find_numerics_field("preset");
  EXPECT_EQ(preset.choices, preset_names());
  EXPECT_EQ(parse_job(job_with_numerics(json::object())).preset,
            preset.selector_default.get<std::string>());
  for (const std::string& name : preset.choices)
    EXPECT_EQ(parse_job(job_with_numerics({{"preset", name}})).preset, name);
  EXPECT_NE(rejection({{"preset", "no_such_preset"}}, "preset").find("unknown preset"),
            std::string::npos);

  // resolution "auto" with the tolerance's default and range
  const NumericsField& tolerance = *find_numerics_field("tolerance");
  const json fast_auto = {{"preset", "fast"}, {"resolution", "auto"}};
  EXPECT_EQ(parse_job(job_with_numerics(fast_auto)).resolution->tolerance,
            tolerance.selector_default.get<double>());
  json doc = fast_auto;
  doc["tolerance"] = tolerance.range.max;
  EXPECT_EQ(parse_job(job_with_numerics(doc)).resolution->tolerance, tolerance.range.max);
  for (const double outside : {tolerance.range.min, tolerance.range.max + 0.5}) {
    doc["tolerance"] = outside;
    EXPECT_NE(rejection(doc, "tolerance").find("must be in " + interval(tolerance)),
              std::string::npos);
  }
  doc["tolerance"] = "0.05";
  EXPECT_EQ(rejection(doc, "tolerance").rfind("must be a number", 0), 0u);
  EXPECT_EQ(find_numerics_field("resolution")->choices, std::vector<std::string>{"auto"});
  EXPECT_NE(rejection({{"resolution", "fine"}}, "resolution").find("must be \"auto\""),
            std::string::npos);
}

TEST(NumericsTable, UnknownKeysAreRejectedByName) {
  for (const char* key : {"warp_drive", "particle_x", "Beta", "time_step"})
    EXPECT_EQ(rejection({{key, 1}}, key), "unknown field") << key;
}

// The values a null leaves alone: null is "not given", as everywhere in the document.
TEST(NumericsTable, NullKeepsThePresetValue) {
  for (const std::string& name : member_names()) {
    const JobSpec job = parse_job(job_with_numerics({{"preset", "fast"}, {name, nullptr}}));
    const NumericsField& f = *find_numerics_field(name);
    EXPECT_EQ(f.get(job.numerics), f.get(*preset_numerics("fast"))) << name;
  }
}

// with_numerics_schema() rewrites only the lines between the markers, indented like the first.
TEST(NumericsTable, SchemaBlockIsSplicedBetweenTheMarkers) {
  const std::string before = "a:\n  numerics:\n    " + std::string(kSchemaBegin) +
                             " (how to rebuild)\n    stale: true\n    " + kSchemaEnd + "\nb: 1\n";
  const std::string after = with_numerics_schema(before);
  EXPECT_EQ(with_numerics_schema(after), after);  // idempotent
  EXPECT_EQ(after.rfind("a:\n  numerics:\n    " + std::string(kSchemaBegin) + " (how to rebuild)\n",
                        0),
            0u);
  EXPECT_EQ(after.find("stale"), std::string::npos);
  const std::string tail = "    " + std::string(kSchemaEnd) + "\nb: 1\n";
  ASSERT_GE(after.size(), tail.size());
  EXPECT_EQ(after.substr(after.size() - tail.size()), tail);
  // the block is the schema, as JSON, every line indented under the key
  const std::size_t from = after.find('\n', after.find(kSchemaBegin)) + 1;
  const std::string block = after.substr(from, after.size() - tail.size() - from);
  std::istringstream lines(block);
  for (std::string line; std::getline(lines, line);) EXPECT_EQ(line.rfind("    ", 0), 0u) << line;
  EXPECT_EQ(json::parse(block), json(numerics_schema()));

  EXPECT_THROW(with_numerics_schema("a: 1\n"), std::runtime_error);
  EXPECT_THROW(with_numerics_schema(std::string(kSchemaEnd) + "\n" + kSchemaBegin + "\n"),
               std::runtime_error);
}

}  // namespace
}  // namespace slosh::api
