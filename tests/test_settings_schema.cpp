// The settings tables (io/settings_schema.hpp): every member of every settings struct is in
// its table, every setting reads and writes back bit for bit, every declared range is what
// the reader (or DeformationSettings::validate) enforces, and every key the docs' tables
// name is accepted.

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "pathdeform/io/scenario.hpp"
#include "pathdeform/io/settings_schema.hpp"

namespace pathdeform::io {
namespace {

namespace fs = std::filesystem;

const std::string kTrailer = "robot: {model: trailer}\n";
const std::string kPath = "path: {start: [0, 0, 0, 0], segments: [{inputs: [1, 0], length: 2}]";
const std::string kGoal = ", goal: [2, 0, 0, 0]";

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "test.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string shortest(double value) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

/// The number of members of an aggregate (a base class counts as one).
struct AnyValue {
  template <class T>
  operator T() const;  // never called: only in requires-expressions
};
template <class S, class... A>
constexpr std::size_t memberCount() {
  if constexpr (requires { S{A{}..., AnyValue{}}; })
    return memberCount<S, A..., AnyValue>();
  else
    return sizeof...(A);
}

template <class S>
std::size_t tableMembers() {
  std::size_t count = 0;
  forEachMember<S>([&](const auto&, auto) { ++count; });
  return count;
}

TEST(SettingsSchema, EveryStructMemberIsInItsTable) {
  // A member added to a struct without a line in its table fails here.
  EXPECT_EQ(tableMembers<DeformationSettings>(), memberCount<DeformationSettings>());
  EXPECT_EQ(tableMembers<planning::PlannerSettings>(), memberCount<planning::PlannerSettings>());
  EXPECT_EQ(tableMembers<reactive::ReactiveSettings>(), memberCount<reactive::ReactiveSettings>());
  EXPECT_EQ(tableMembers<reactive::FollowerSettings>(), memberCount<reactive::FollowerSettings>());
  // LaserSettings: frame and mount are the rows `body` and `pose`, read by hand.
  EXPECT_EQ(schema<sim::LaserSettings>().fields.size(), memberCount<sim::LaserSettings>());
  EXPECT_EQ(tableMembers<sim::LaserSettings>() + 2, memberCount<sim::LaserSettings>());
  // SimulationSettings: the controller's members and its own (the base counts as one), but
  // snapshot_count, an output option of `simulate` like deform's --snapshots, not a setting.
  EXPECT_EQ(
      tableMembers<sim::SimulationSettings>(),
      memberCount<reactive::ControllerSettings>() + memberCount<sim::SimulationSettings>() - 1 - 1);
}

// --- every setting, non-default, read and written back bit for bit ---------------------------

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
template <class T>
bool same(T a, T b) {
  return a == b;
}

/// A value other than the default, valid alone and with the others of nonDefaults (the checks
/// between keys: dt <= timeout, lqr_step <= horizon, d0 < d1, clearance < d1, ...).
double otherValue(const Setting& setting, double value) {
  const Range& r = setting.range;
  if (std::isinf(value)) return 100.0 / 3.0;
  double other = value * 4.0 / 3.0;
  if (other > r.hi || (r.hi_open && other >= r.hi)) other = value * 2.0 / 3.0;
  return other;
}
int otherValue(const Setting& setting, int value) {
  return value + 1 <= setting.range.hi ? value + 1 : value - 1;
}
unsigned otherValue(const Setting&, unsigned value) { return value + 1; }
bool otherValue(const Setting&, bool value) { return !value; }
template <class E>  // an enum
E otherValue(const Setting&, E value) {
  static_assert(std::is_enum_v<E>);
  for (const E choice : choices(E{}))
    if (choice != value) return choice;
  return value;
}

std::string text(double value) { return shortest(value); }
std::string text(int value) { return std::to_string(value); }
std::string text(unsigned value) { return std::to_string(value); }
std::string text(bool value) { return value ? "true" : "false"; }
template <class E>  // an enum
std::string text(E value) {
  static_assert(std::is_enum_v<E>);
  return to_string(value);
}

/// Sets every member of `expected` to another value than its default; returns them as
/// "key: value, ..." the way a user writes them.
template <class S>
std::string nonDefaults(S& expected) {
  std::string out;
  const S defaults{};
  forEachMember<S>([&](const Field<S>& field, auto member) {
    expected.*member = otherValue(field, defaults.*member);
    EXPECT_FALSE(same(expected.*member, defaults.*member)) << field.key;
    out += (out.empty() ? "" : ", ") + std::string(field.key) + ": " + text(expected.*member);
  });
  return out;
}

template <class S>
void expectSame(const S& a, const S& b, const std::string& what) {
  forEachMember<S>([&](const Field<S>& field, auto member) {
    EXPECT_TRUE(same(a.*member, b.*member))
        << what << ": " << schema<S>().path << "." << field.key << " = " << text(a.*member)
        << ", expected " << text(b.*member);
  });
}

TEST(SettingsSchema, EveryFieldRoundTripsBitForBit) {
  DeformationSettings deformation;
  planning::PlannerSettings planner;
  sim::SimulationSettings simulation;
  reactive::ReactiveSettings reactive;
  reactive::FollowerSettings follower;
  sim::LaserSettings sensor;
  const std::string file =
      kTrailer + kPath + kGoal + ", planner: {" + nonDefaults(planner) + "}}\n" + "deformation: {" +
      nonDefaults(deformation) + "}\n" + "sensor: {body: trailer, pose: [-1.3, 0.1, 3], " +
      nonDefaults(sensor) + "}\n" + "simulation: {" + nonDefaults(simulation) + "}\n" +
      "reactive: {" + nonDefaults(reactive) + "}\n" + "follower: {" + nonDefaults(follower) + "}\n";
  SCOPED_TRACE(file);
  const Scenario read = parseScenario(file, "every_setting.yaml");
  expectSame(read.settings, deformation, "read");
  expectSame(read.planner, planner, "read");
  expectSame(read.simulation, simulation, "read");
  expectSame(read.reactive, reactive, "read");
  expectSame(read.follower, follower, "read");
  expectSame(read.sensors[0], sensor, "read");
  EXPECT_EQ(read.sensors[0].frame, 1);
  EXPECT_TRUE(read.sensors[0].mount.origin == Vec2(-1.3, 0.1) && read.sensors[0].mount.heading == 3.0);

  const std::string written = scenarioYaml(read);
  const Scenario reread = parseScenario(written, "every_setting.yaml");
  expectSame(reread.settings, deformation, "written");
  expectSame(reread.planner, planner, "written");
  expectSame(reread.simulation, simulation, "written");
  expectSame(reread.reactive, reactive, "written");
  expectSame(reread.follower, follower, "written");
  expectSame(reread.sensors[0], sensor, "written");
  EXPECT_EQ(reread.sensors[0].frame, 1);
  EXPECT_TRUE(reread.sensors[0].mount.origin == read.sensors[0].mount.origin &&
              reread.sensors[0].mount.heading == read.sensors[0].mount.heading);
  EXPECT_EQ(scenarioYaml(reread), written);
  // Each value is written as it was given (the shortest text that reads back to it).
  for (const std::string entry : {"headroom: 0.06666666666666667", "stall_cycles: 11",
                                  "time_budget: 33.333333333333336", "direction: simple"})
    EXPECT_NE(written.find(entry), std::string::npos) << entry << " not in\n" << written;
}

TEST(SettingsSchema, UnlimitedBudgetsAreWrittenAsNull) {
  const Scenario s = parseScenario(kTrailer + kPath + "}\ndeformation: {time_budget: null}\n" +
                                   "simulation: {max_wall_time: null}\n");
  EXPECT_TRUE(std::isinf(s.settings.time_budget) && std::isinf(s.simulation.max_wall_time));
  const std::string written = scenarioYaml(s);
  EXPECT_NE(written.find("time_budget: null"), std::string::npos);
  EXPECT_NE(written.find("max_wall_time: null"), std::string::npos);
  EXPECT_TRUE(settingsJson(s.settings)["time_budget"].is_null());
  EXPECT_TRUE(settingsJson(s.simulation)["max_wall_time"].is_null());
}

// --- the declared ranges are the enforced ones -----------------------------------------------

/// `key: value` in its section of an otherwise valid scenario.
template <class S>
std::string withSetting(const std::string& key, const std::string& value) {
  const std::string section = schema<S>().path, entry = key + ": " + value;
  if (section == "path.planner") return kTrailer + kPath + kGoal + ", planner: {" + entry + "}}\n";
  return kTrailer + kPath + "}\n" + section + ": {" + entry + "}\n";
}

template <class S>
void expectRangesEnforced() {
  forEachMember<S>([&](const Field<S>& field, auto member) {
    using T = std::remove_reference_t<decltype(S{}.*member)>;
    const Range& r = field.range;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const std::string name = std::string(schema<S>().path) + "." + field.key + ": ";
      auto refused = [&](double value) {
        const std::string v =
            std::is_integral_v<T> ? std::to_string(static_cast<long long>(value)) : shortest(value);
        const std::string error = errorOf(withSetting<S>(field.key, v));
        EXPECT_EQ(error.rfind(name, 0), 0u) << field.key << " = " << v << ": " << error;
      };
      if (std::isfinite(r.hi)) refused(std::is_integral_v<T> ? r.hi + 1 : 2 * r.hi);
      if (std::isfinite(r.lo)) refused(std::is_integral_v<T> ? r.lo - 1 : r.lo > 0 ? r.lo / 2 : -1);
      if (r.sign == Sign::Positive) refused(0);
      if (r.sign == Sign::NonNegative) refused(-1e-9);
    }
  });
}

TEST(SettingsSchema, EveryDeclaredRangeIsEnforced) {
  expectRangesEnforced<DeformationSettings>();
  expectRangesEnforced<planning::PlannerSettings>();
  expectRangesEnforced<sim::SimulationSettings>();
  expectRangesEnforced<reactive::ReactiveSettings>();
  expectRangesEnforced<reactive::FollowerSettings>();
  expectRangesEnforced<sim::LaserSettings>();
}

TEST(SettingsSchema, DeformationRangesAreValidates) {
  // The deformation's ranges are DeformationSettings::validate()'s (the core's, which every
  // caller meets): the table must say the same, to the last bit of each bound.
  forEachMember<DeformationSettings>([&](const Field<DeformationSettings>& field, auto member) {
    using T = std::remove_reference_t<decltype(DeformationSettings{}.*member)>;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (!field.range.validated) return;
      const Range& r = field.range;
      auto problem = [&](double value) {
        DeformationSettings s;
        s.*member = static_cast<T>(value);
        return s.validate();
      };
      auto accepted = [&](double value) {  // another field's check between keys may still fail
        EXPECT_NE(problem(value).rfind(std::string(field.key) + ":", 0), 0u)
            << field.key << " = " << value << ": " << problem(value);
      };
      auto refused = [&](double value) {
        EXPECT_EQ(problem(value).rfind(std::string(field.key) + ":", 0), 0u)
            << field.key << " = " << value << " accepted";
      };
      constexpr double kInf = std::numeric_limits<double>::infinity();
      const bool integer = std::is_integral_v<T>;
      if (std::isfinite(r.lo)) {
        accepted(r.lo);
        refused(integer ? r.lo - 1 : std::nextafter(r.lo, -kInf));
      }
      if (r.sign == Sign::Positive) refused(0.0);
      if (r.sign == Sign::NonNegative) refused(std::nextafter(0.0, -kInf));
      if (std::isfinite(r.hi) && r.hi_limit) accepted(r.hi);  // the reader's own limit is lower
      if (std::isfinite(r.hi) && !r.hi_limit) {
        if (r.hi_open) {
          refused(r.hi);
          accepted(std::nextafter(r.hi, -kInf));
        } else {
          accepted(r.hi);
          refused(std::nextafter(r.hi, kInf));
        }
      }
    }
  });
}

// --- the docs ---------------------------------------------------------------------------------

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct DocumentedKey {
  std::string section, key, default_cell;
};

/// Every row of the scenario file's tables in docs/scenario.md (up to the result file), with
/// the section its heading names.
std::vector<DocumentedKey> documentedKeys() {
  std::istringstream in(readText(fs::path(PATHDEFORM_SOURCE_DIR) / "docs" / "scenario.md"));
  const std::regex heading(R"(^### (?:Top level|`([a-z_]+)`))"),
      planner(R"(^\*\*`path\.planner`\*\*)"), trailers(R"(^\*\*`robot\.trailers`\*\*)");
  const std::regex row(R"(^\| `([a-z_0-9]+)` \|[^|]*\| *([^|]*?) *\|)");
  std::vector<DocumentedKey> keys;
  std::string section, line;
  bool in_file = false;
  std::smatch m;
  while (std::getline(in, line)) {
    if (line.rfind("## Scenario file", 0) == 0) in_file = true;
    if (line.rfind("## Result file", 0) == 0) break;
    if (!in_file) continue;
    if (std::regex_search(line, m, heading)) section = m[1];
    if (std::regex_search(line, planner)) section = "path.planner";
    if (std::regex_search(line, trailers)) section = "robot.trailers";
    if (line.rfind("### Errors", 0) == 0) section = "?";
    if (std::regex_search(line, m, row) && section != "?") keys.push_back({section, m[1], m[2]});
  }
  return keys;
}

/// The scenario with `key: value` in `section`, for each model.
std::vector<std::string> scenariosWith(const std::string& section, const std::string& key,
                                       const std::string& value) {
  std::vector<std::string> out;
  for (const std::string model : {"unicycle", "trailer", "car"}) {
    const std::string start = model == "unicycle" ? "[0, 0, 0]" : "[0, 0, 0, 0]";
    const std::string goal = model == "unicycle" ? "[2, 0, 0]" : "[2, 0, 0, 0]";
    std::string robot = "robot: {model: " + model + "}\n";
    std::string path = "path: {start: " + start + ", segments: [{inputs: [1, 0], length: 2}]";
    const std::string entry = key + ": " + value;
    std::string rest;
    if (section.empty()) {
      if (key == "robot" || key == "path")
        rest = "";
      else
        rest = entry + "\n";
    } else if (section == "robot") {
      robot = key == "model" ? "robot: {model: " + value + "}\n"
                             : "robot: {model: " + model + ", " + entry + "}\n";
    } else if (section == "robot.trailers") {
      if (model == "trailer") continue;  // the trailer model tows its own
      std::string link = entry;
      if (key != "hitch") link += ", hitch: 0.3";
      if (key != "length") link += ", length: 0.8";
      robot = "robot: {model: " + model + ", trailers: [{" + link + "}]}\n";
      const std::string q = model == "unicycle" ? "[0, 0, 0, 0]" : "[0, 0, 0, 0, 0]";
      path = "path: {start: " + q + ", segments: [{inputs: [1, 0], length: 2}]";
    } else if (section == "path") {
      path += ", " + entry;
    } else if (section == "path.planner") {
      path += ", goal: " + goal + ", planner: {" + entry + "}";
    } else {
      rest = section + ": {" + entry + "}\n";
    }
    out.push_back(robot + path + "}\n" + rest);
  }
  return out;
}

TEST(SettingsDocs, EveryDocumentedKeyIsAccepted) {
  const std::vector<DocumentedKey> keys = documentedKeys();
  ASSERT_GT(keys.size(), 80u);
  // A default cell that is a value as written in a file: it must read without error.
  const std::regex literal(R"(^(-?[0-9][0-9.e+-]*|true|false|`[a-z_]+`|\[[0-9, .-]*\])$)");
  int with_default = 0;
  for (const DocumentedKey& k : keys) {
    std::string cell = k.default_cell;
    const bool is_literal = std::regex_match(cell, literal);
    if (is_literal && cell.front() == '`') cell = cell.substr(1, cell.size() - 2);
    bool known = false, valid = false;
    std::string errors;
    for (const std::string& text : scenariosWith(k.section, k.key, is_literal ? cell : "0")) {
      const std::string error = errorOf(text);
      known = known || error.find("unknown key") == std::string::npos;
      valid = valid || error.empty();
      errors += "\n  " + error;
    }
    EXPECT_TRUE(known) << k.section << "." << k.key << ": documented but refused" << errors;
    if (is_literal) {
      ++with_default;
      EXPECT_TRUE(valid) << k.section << "." << k.key << ": the documented default " << cell
                         << " is refused" << errors;
    }
  }
  EXPECT_GT(with_default, 50);
  // And the tables of the settings list every key of their tables.
  auto documented = [&](const std::string& section, const std::string& key) {
    for (const DocumentedKey& k : keys)
      if (k.section == section && k.key == key) return true;
    return false;
  };
  auto all = [&]<class S>(const Section<S>& s) {
    for (const Field<S>& field : s.fields)
      EXPECT_TRUE(documented(s.path, field.key)) << s.path << "." << field.key << " undocumented";
  };
  all(schema<DeformationSettings>());
  all(schema<planning::PlannerSettings>());
  all(schema<sim::SimulationSettings>());
  all(schema<reactive::ReactiveSettings>());
  all(schema<reactive::FollowerSettings>());
  all(schema<sim::LaserSettings>());
}

TEST(SettingsDocs, TablesComeFromTheSchema) {
  const std::string table = markdownTable("reactive");
  EXPECT_EQ(table.substr(0, table.find('\n')), "| key | unit | default | valid | meaning |");
  EXPECT_NE(table.find("| `half_width` | s | 2.5 | [0.001, 10⁴] | half the length"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| `stall_cycles` |  | 10 | integer 1 … 10⁶ |"), std::string::npos) << table;
  const std::string docs =
      "intro\n<!-- settings: reactive -->\nold\n<!-- end settings -->\nafter\n";
  EXPECT_EQ(updateSettingsTables(docs),
            "intro\n<!-- settings: reactive -->\n" + table + "<!-- end settings -->\nafter\n");
  EXPECT_THROW(updateSettingsTables("<!-- settings: nothing -->\n<!-- end settings -->\n"),
               std::invalid_argument);
  EXPECT_THROW(updateSettingsTables("<!-- settings: reactive -->\n"), std::invalid_argument);
  EXPECT_EQ(docstring(documentation<reactive::ReactiveSettings>().front()),
            "half the length of the deformation interval, centred on the first collision "
            "[units of s]; default 2.5; valid [0.001, 10⁴]");
}

}  // namespace
}  // namespace pathdeform::io
