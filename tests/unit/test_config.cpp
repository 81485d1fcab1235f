// Unit tests of multizoom_config (schema validation, overrides, files) on the realistic schema of
// `multizoom run`, plus the cross-key checks of parse_run_config.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "docs_configuration.hpp"  // apps/multizoom: the generated block of the page
#include "multizoom/config/schema.hpp"
#include "multizoom/core/error.hpp"
#include "multizoom/run/run_config.hpp"

namespace mz = multizoom;
namespace cfg = multizoom::config;
namespace fs = std::filesystem;

namespace {

// The smallest valid run configuration (every required key).
const char* kMinimal = R"(
ics:
  file: ic.hdf5
time:
  end: 1.0
  dt: 0.01
gravity:
  softening: 0.05
)";

YAML::Node minimal() {
  return YAML::Load(kMinimal);
}

// Runs `f`, expects an InputError and returns its message (empty string, and a failure, if
// nothing or something else was thrown).
std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const mz::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return "";
}

// Message of validating `yaml` (a full document) against the run schema.
std::string validate_error(const std::string& yaml,
                           const std::vector<std::string>& overrides = {}) {
  return input_error(
      [&] { cfg::validate(mz::run::run_schema(), YAML::Load(yaml), "run.yaml", overrides); });
}

// Message of validating the minimal configuration with one key changed.
std::string error_with(const std::string& section, const std::string& key,
                       const std::string& value) {
  YAML::Node root = minimal();
  if (section.empty())
    root[key] = YAML::Load(value);
  else
    root[section][key] = YAML::Load(value);
  return input_error([&] { cfg::validate(mz::run::run_schema(), root, "run.yaml"); });
}

std::string override_error(const std::string& text) {
  return input_error([&] { cfg::validate(mz::run::run_schema(), minimal(), "run.yaml", {text}); });
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(testing::TempDir()) /
                     ("multizoom_test_config_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Edit distance and suggestions

TEST(Closest, EditDistance) {
  EXPECT_EQ(cfg::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(cfg::edit_distance("", "abc"), 3u);
  EXPECT_EQ(cfg::edit_distance("abc", ""), 3u);
  EXPECT_EQ(cfg::edit_distance("same", "same"), 0u);
  EXPECT_EQ(cfg::edit_distance("softning", "softening"), 1u);
  EXPECT_EQ(cfg::edit_distance("ab", "ba"), 2u);  // no transpositions: two substitutions
}

TEST(Closest, SuggestsTyposNotUnrelatedWords) {
  const std::vector<std::string> keys = {"enabled", "softening", "opening_angle", "quadrupole"};
  EXPECT_EQ(cfg::closest("softning", keys), "softening");
  EXPECT_EQ(cfg::closest("Softening", keys), "softening");
  EXPECT_EQ(cfg::closest("opening_angel", keys), "opening_angle");
  EXPECT_EQ(cfg::closest("xyz", keys), "");
  EXPECT_EQ(cfg::closest("temperature", keys), "");
  EXPECT_EQ(cfg::closest("anything", {}), "");
}

// ---------------------------------------------------------------------------------------------
// Validation against the run schema

TEST(Validate, MinimalConfigurationGetsEveryDefault) {
  const YAML::Node in = minimal();
  const YAML::Node v = cfg::validate(mz::run::run_schema(), in, "run.yaml");
  EXPECT_EQ(v["ics"]["file"].as<std::string>(), "ic.hdf5");
  EXPECT_EQ(v["time"]["begin"].as<double>(), 0.0);
  EXPECT_EQ(v["time"]["end"].as<double>(), 1.0);
  EXPECT_EQ(v["time"]["dt"].as<double>(), 0.01);
  EXPECT_FALSE(v["box"]["periodic"].as<bool>());
  EXPECT_EQ(v["output"]["dir"].as<std::string>(), "out");
  EXPECT_EQ(v["output"]["timeline_every"].as<long long>(), 1);
  EXPECT_TRUE(v["gravity"]["enabled"].as<bool>());
  EXPECT_EQ(v["gravity"]["opening_angle"].as<double>(), 0.8);
  EXPECT_TRUE(v["gravity"]["quadrupole"].as<bool>());
  EXPECT_EQ(v["checkpoint"]["every_steps"].as<long long>(), 1000);
  EXPECT_EQ(v["checkpoint"]["every_seconds"].as<double>(), 0.0);
  EXPECT_EQ(v["checkpoint"]["keep"].as<long long>(), 2);
  EXPECT_EQ(v["threads"].as<long long>(), 0);
  // Optional keys without default stay absent.
  EXPECT_FALSE(v["box"]["size"]);
  EXPECT_FALSE(v["units"]["G"]);
  EXPECT_FALSE(v["output"]["times"]);
  // The input tree is not modified.
  EXPECT_FALSE(in["time"]["begin"]);
  EXPECT_FALSE(in["checkpoint"]);
}

TEST(Validate, GivenValuesAreKept) {
  YAML::Node root = minimal();
  root["time"]["begin"] = 0.5;
  root["box"]["size"] = YAML::Load("[1, 2, 3]");
  root["output"]["times"] = YAML::Load("[0.7, 0.6]");
  root["threads"] = 3;
  const YAML::Node v = cfg::validate(mz::run::run_schema(), root, "run.yaml");
  EXPECT_EQ(v["time"]["begin"].as<double>(), 0.5);
  EXPECT_EQ(v["box"]["size"][2].as<double>(), 3.0);
  EXPECT_EQ(v["output"]["times"][0].as<double>(), 0.7);
  EXPECT_EQ(v["threads"].as<int>(), 3);
}

TEST(Validate, EmptyOrNullSectionsAreFine) {
  // "checkpoint:" with nothing under it is a null section: defaults apply.
  const YAML::Node v = cfg::validate(
      mz::run::run_schema(), YAML::Load(std::string(kMinimal) + "checkpoint:\n"), "run.yaml");
  EXPECT_EQ(v["checkpoint"]["keep"].as<int>(), 2);
}

TEST(Validate, UnknownKeySuggestsTheClosest) {
  const std::string m = validate_error(std::string(kMinimal) + "box:\n  periodc: true\n");
  EXPECT_HAS(m, "run.yaml");
  EXPECT_HAS(m, "unknown key 'box.periodc'");
  EXPECT_HAS(m, "did you mean 'periodic'?");
  const std::string g = validate_error(R"(
ics: {file: a.hdf5}
time: {end: 1, dt: 0.1}
gravity: {softning: 0.1}
)");
  EXPECT_HAS(g, "gravity.softning");
  EXPECT_HAS(g, "did you mean 'softening'?");
}

TEST(Validate, UnknownKeyFarFromAnyListsTheValidOnes) {
  const std::string m = error_with("time", "temperature", "3");
  EXPECT_HAS(m, "unknown key 'time.temperature'");
  EXPECT_HAS(m, "valid: begin, end, dt");
}

TEST(Validate, UnknownSection) {
  const std::string m = validate_error(std::string(kMinimal) + "gravty:\n  enabled: false\n");
  EXPECT_HAS(m, "run.yaml");
  EXPECT_HAS(m, "unknown key 'gravty'");
  EXPECT_HAS(m, "did you mean 'gravity'?");
  const std::string t = validate_error(std::string(kMinimal) + "thread: 4\n");
  EXPECT_HAS(t, "unknown key 'thread'");
  EXPECT_HAS(t, "did you mean 'threads'?");
  const std::string u = validate_error(std::string(kMinimal) + "hydrodynamics: {}\n");
  EXPECT_HAS(u, "unknown key 'hydrodynamics'");
  EXPECT_HAS(u, "valid: ");
}

TEST(Validate, SectionMustBeAMapping) {
  const std::string m = validate_error("ics: {file: a}\ntime: 5\n");
  EXPECT_HAS(m, "'time' must be a mapping");
}

TEST(Validate, WrongTypes) {
  std::string m = error_with("time", "dt", "fast");
  EXPECT_HAS(m, "run.yaml: time.dt");
  EXPECT_HAS(m, "expected a number, got 'fast'");
  m = error_with("time", "dt", "[0.1, 0.2]");
  EXPECT_HAS(m, "time.dt");
  EXPECT_HAS(m, "got a list");
  m = error_with("", "threads", "2.5");
  EXPECT_HAS(m, "threads");
  EXPECT_HAS(m, "expected an integer, got '2.5'");
  m = error_with("checkpoint", "every_steps", "ten");
  EXPECT_HAS(m, "checkpoint.every_steps");
  EXPECT_HAS(m, "expected an integer");
  m = error_with("box", "periodic", "maybe");
  EXPECT_HAS(m, "box.periodic");
  EXPECT_HAS(m, "expected true or false, got 'maybe'");
  m = error_with("ics", "file", "[a.hdf5, b.hdf5]");
  EXPECT_HAS(m, "ics.file");
  EXPECT_HAS(m, "expected a string");
  m = error_with("ics", "file", "{name: a}");
  EXPECT_HAS(m, "ics.file");
  EXPECT_HAS(m, "got a mapping");
  m = error_with("box", "size", "[1, 2]");
  EXPECT_HAS(m, "box.size");
  EXPECT_HAS(m, "got a list of 2");
  m = error_with("output", "times", "[1, two]");
  EXPECT_HAS(m, "output.times");
  EXPECT_HAS(m, "entry 1 is not a number");
  m = error_with("output", "times", "{a: 1}");
  EXPECT_HAS(m, "output.times");
  EXPECT_HAS(m, "expected a list of numbers");
}

TEST(Validate, OutOfRange) {
  std::string m = error_with("time", "dt", "0");
  EXPECT_HAS(m, "time.dt");
  EXPECT_HAS(m, "must be > 0, got 0");
  m = error_with("time", "dt", "-0.1");
  EXPECT_HAS(m, "time.dt");
  EXPECT_HAS(m, "must be > 0");
  m = error_with("gravity", "softening", "-1");
  EXPECT_HAS(m, "gravity.softening");
  EXPECT_HAS(m, "must be >= 0, got -1");
  m = error_with("gravity", "opening_angle", "2.5");
  EXPECT_HAS(m, "gravity.opening_angle");
  EXPECT_HAS(m, "must be <= 2, got 2.5");
  m = error_with("checkpoint", "keep", "0");
  EXPECT_HAS(m, "checkpoint.keep");
  EXPECT_HAS(m, "must be >= 1");
  m = error_with("", "threads", "5000");
  EXPECT_HAS(m, "threads");
  EXPECT_HAS(m, "must be <= 4096");
  m = error_with("box", "size", "[1, 0, 1]");
  EXPECT_HAS(m, "box.size");
  EXPECT_HAS(m, "entry 1 must be > 0");
  m = error_with("box", "size", "-3");
  EXPECT_HAS(m, "box.size");
  EXPECT_HAS(m, "must be > 0");
  // Boundaries themselves: softening 0 is allowed (>= 0), opening angle 2 is allowed (<= 2).
  YAML::Node root = minimal();
  root["gravity"]["softening"] = 0;
  root["gravity"]["opening_angle"] = 2;
  EXPECT_NO_THROW(cfg::validate(mz::run::run_schema(), root, "run.yaml"));
}

TEST(Validate, NonFiniteNumbersAreRejected) {
  for (const char* v : {".nan", ".NaN", ".inf", "-.inf"}) {
    const std::string m = error_with("time", "end", v);
    EXPECT_HAS(m, "time.end");
    EXPECT_HAS(m, "must be finite");
  }
  std::string m = error_with("output", "times", "[0.5, .nan]");
  EXPECT_HAS(m, "output.times");
  EXPECT_HAS(m, "entry 1 must be finite");
  m = error_with("box", "size", ".inf");
  EXPECT_HAS(m, "box.size");
  EXPECT_HAS(m, "must be finite");
}

TEST(Validate, MissingRequiredKey) {
  std::string m = validate_error("ics: {file: a.hdf5}\ntime: {end: 1}\n");
  EXPECT_HAS(m, "run.yaml: time.dt");
  EXPECT_HAS(m, "required key is missing");
  m = validate_error("time: {end: 1, dt: 0.1}\n");
  EXPECT_HAS(m, "ics.file");
  EXPECT_HAS(m, "required key is missing");
  // An explicit null counts as missing.
  m = validate_error("ics: {file: a.hdf5}\ntime: {end: 1, dt: ~}\n");
  EXPECT_HAS(m, "time.dt");
  EXPECT_HAS(m, "required key is missing");
  // An empty document has every required key missing; the first is named.
  m = validate_error("");
  EXPECT_HAS(m, "required key is missing");
}

// ---------------------------------------------------------------------------------------------
// --set overrides

TEST(Override, ParseOverride) {
  auto [path, value] = cfg::parse_override("time.dt=0.5");
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path[0], "time");
  EXPECT_EQ(path[1], "dt");
  EXPECT_EQ(value.as<double>(), 0.5);
  auto [p2, v2] = cfg::parse_override("output.times=[1, 2.5]");
  ASSERT_TRUE(v2.IsSequence());
  EXPECT_EQ(v2[1].as<double>(), 2.5);
  auto [p3, v3] = cfg::parse_override("threads=4");
  ASSERT_EQ(p3.size(), 1u);
  EXPECT_EQ(p3[0], "threads");
  // '=' inside the value belongs to the value.
  auto [p4, v4] = cfg::parse_override("ics.file=a=b.hdf5");
  EXPECT_EQ(v4.as<std::string>(), "a=b.hdf5");
}

TEST(Override, GoodOverridesAreAppliedAndValidated) {
  const YAML::Node v = cfg::validate(mz::run::run_schema(), minimal(), "run.yaml",
                                     {"time.dt=0.5", "output.times=[0.2, 0.4]", "threads=4",
                                      "box.periodic=true", "checkpoint.keep=5"});
  EXPECT_EQ(v["time"]["dt"].as<double>(), 0.5);
  EXPECT_EQ(v["output"]["times"][1].as<double>(), 0.4);
  EXPECT_EQ(v["threads"].as<int>(), 4);
  EXPECT_TRUE(v["box"]["periodic"].as<bool>());
  EXPECT_EQ(v["checkpoint"]["keep"].as<int>(), 5);
  // Later overrides win; overrides can supply a missing required key.
  const YAML::Node w = cfg::validate(mz::run::run_schema(), YAML::Load("ics: {file: a}"),
                                     "run.yaml", {"time.end=2", "time.dt=0.1", "time.dt=0.2"});
  EXPECT_EQ(w["time"]["dt"].as<double>(), 0.2);
  EXPECT_EQ(w["time"]["end"].as<double>(), 2.0);
}

TEST(Override, OverriddenValuesAreTypeAndRangeChecked) {
  std::string m = override_error("time.dt=-1");
  EXPECT_HAS(m, "time.dt");
  EXPECT_HAS(m, "must be > 0");
  m = override_error("threads=many");
  EXPECT_HAS(m, "threads");
  EXPECT_HAS(m, "expected an integer");
}

TEST(Override, Malformed) {
  std::string m = override_error("time.dt");
  EXPECT_HAS(m, "--set 'time.dt'");
  EXPECT_HAS(m, "expected section.key=value");
  m = override_error("=5");
  EXPECT_HAS(m, "--set '=5'");
  m = override_error("time.dt=");
  EXPECT_HAS(m, "--set 'time.dt='");
  EXPECT_HAS(m, "missing value");
  m = override_error("time..dt=1");
  EXPECT_HAS(m, "empty name");
  m = override_error(".dt=1");
  EXPECT_HAS(m, "empty name");
  m = override_error("time.dt.x=1");
  EXPECT_HAS(m, "--set 'time.dt.x=1'");
  EXPECT_HAS(m, "nested too deeply");
  m = override_error("time.dt=[1,");
  EXPECT_HAS(m, "--set 'time.dt=[1,'");
  EXPECT_HAS(m, "not valid YAML");
  m = override_error("time.dt={a: [}");
  EXPECT_HAS(m, "not valid YAML");
}

TEST(Override, UnknownNames) {
  std::string m = override_error("time.dtt=0.1");
  EXPECT_HAS(m, "--set 'time.dtt=0.1'");
  EXPECT_HAS(m, "unknown key 'time.dtt'");
  EXPECT_HAS(m, "did you mean 'dt'?");
  m = override_error("gravity.softning=0.1");
  EXPECT_HAS(m, "unknown key 'gravity.softning'");
  EXPECT_HAS(m, "did you mean 'softening'?");
  m = override_error("tme.dt=0.1");
  EXPECT_HAS(m, "unknown section 'tme'");
  EXPECT_HAS(m, "did you mean 'time'?");
  m = override_error("thread=2");
  EXPECT_HAS(m, "unknown key 'thread'");
  EXPECT_HAS(m, "did you mean 'threads'?");
  // A section name used as a top-level key.
  m = override_error("time=1");
  EXPECT_HAS(m, "unknown key 'time'");
}

TEST(Override, IntoASectionThatIsNotAMapping) {
  const std::string m = input_error([] {
    cfg::validate(mz::run::run_schema(), YAML::Load("ics: {file: a}\ntime: 5\n"), "run.yaml",
                  {"time.dt=0.1"});
  });
  EXPECT_HAS(m, "--set 'time.dt=0.1'");
  EXPECT_HAS(m, "section 'time'");
  EXPECT_HAS(m, "not a mapping");
}

// ---------------------------------------------------------------------------------------------
// Files and the schema itself

TEST(Files, LoadFileErrorsNameTheFile) {
  const fs::path d = temp_dir("load");
  std::string m = input_error([&] { cfg::load_file(d / "missing.yaml"); });
  EXPECT_HAS(m, (d / "missing.yaml").string());
  EXPECT_HAS(m, "not found");
  m = input_error([&] { cfg::load_file(d); });
  EXPECT_HAS(m, "is a directory");
  std::ofstream(d / "bad.yaml") << "time:\n  dt: [1, 2\n";
  m = input_error([&] { cfg::load_file(d / "bad.yaml"); });
  EXPECT_HAS(m, (d / "bad.yaml").string());
  EXPECT_HAS(m, "not valid YAML");
  EXPECT_HAS(m, "line");
  std::ofstream(d / "list.yaml") << "- 1\n- 2\n";
  m = input_error([&] { cfg::load_file(d / "list.yaml"); });
  EXPECT_HAS(m, "mapping of sections");
  std::ofstream(d / "empty.yaml") << "";
  const YAML::Node e = cfg::load_file(d / "empty.yaml");
  EXPECT_TRUE(e.IsMap());
  EXPECT_EQ(e.size(), 0u);
  fs::remove_all(d);
}

TEST(Files, WriteYamlRoundTripsAndLeavesNoTemporary) {
  const fs::path d = temp_dir("write");
  const YAML::Node v = cfg::validate(mz::run::run_schema(), minimal(), "run.yaml",
                                     {"output.times=[0.1, 0.30000000000000004]"});
  cfg::write_yaml(v, d / "used.yaml");
  const YAML::Node back = cfg::load_file(d / "used.yaml");
  EXPECT_EQ(back["time"]["dt"].as<double>(), 0.01);
  EXPECT_EQ(back["output"]["times"][1].as<double>(), 0.30000000000000004);
  EXPECT_EQ(back["gravity"]["opening_angle"].as<double>(), 0.8);
  EXPECT_FALSE(fs::exists(d / "used.yaml.tmp"));
  // Validating what was written again gives the same tree (defaults are idempotent).
  const YAML::Node again = cfg::validate(mz::run::run_schema(), back, "used.yaml");
  EXPECT_EQ(YAML::Dump(again), YAML::Dump(back));
  EXPECT_THROW(cfg::write_yaml(v, d / "no" / "such" / "dir.yaml"), mz::RunError);
  fs::remove_all(d);
}

TEST(Schema, AddMergesSectionsOfTheSameName) {
  cfg::Schema s;
  cfg::Key a;
  a.name = "a";
  cfg::Key b;
  b.name = "b";
  s.add({"sec", {a}});
  s.add({"other", {a}});
  s.add({"sec", {b}});
  ASSERT_EQ(s.sections.size(), 2u);
  ASSERT_EQ(s.sections[0].keys.size(), 2u);
  EXPECT_EQ(s.sections[0].keys[1].name, "b");
}

TEST(Schema, DocumentListsEveryKey) {
  const std::string doc = cfg::document(mz::run::run_schema());
  for (const char* k : {"`ics.file`", "`time.dt`", "`gravity.softening`", "`checkpoint.keep`",
                        "`threads`", "`box.size`"})
    EXPECT_HAS(doc, k);
  EXPECT_HAS(doc, "required");
  EXPECT_HAS(doc, "> 0");
}

TEST(Schema, DocumentFormatsSectionsRangesAndLinks) {
  using cfg::Kind;
  cfg::Schema s;
  s.add({"sec",
         {cfg::key("a", Kind::Double, "0.5", "|x| < 1, docs/sph.md#ghost-particles", 0.0, 1.0),
          cfg::key("b", Kind::Int, "1", "at least one", 1.0),
          cfg::key("c", Kind::Double, std::nullopt, "absent: none", 0.0, 2.0, true),
          cfg::required_key("d", Kind::String, "see docs/io.md. (not notdocs/io.md, docs/.md)"),
          cfg::key("e", Kind::String, "\"out\"", "a folder"),
          cfg::key("f", Kind::Triple, "[0, 0, 0]", "a vector", -INFINITY, 9.0e18),
          cfg::key("g", Kind::DoubleList, std::nullopt, "numbers", -1.0, INFINITY, true)}});
  s.add({"", {cfg::key("t", Kind::Bool, "true", "top")}});
  EXPECT_EQ(
      cfg::document(s),
      "### `sec`\n"
      "\n"
      "| key | type | default | range | meaning |\n"
      "|---|---|---|---|---|\n"
      "| `sec.a` | number | `0.5` | 0 to 1 | \\|x\\| < 1, "
      "[sph.md](sph.md#ghost-particles) |\n"
      "| `sec.b` | integer | `1` | >= 1 | at least one |\n"
      "| `sec.c` | number | (none) | > 0, <= 2 | absent: none |\n"
      "| `sec.d` | string | required |  | see [io.md](io.md). (not notdocs/io.md, docs/.md) |\n"
      "| `sec.e` | string | `out` |  | a folder |\n"
      "| `sec.f` | number or list of 3 | `[0, 0, 0]` | <= 9e18 | a vector |\n"
      "| `sec.g` | list of numbers | (none) | > -1 | numbers |\n"
      "\n"
      "### top-level keys\n"
      "\n"
      "| key | type | default | range | meaning |\n"
      "|---|---|---|---|---|\n"
      "| `t` | bool | `true` |  | top |\n"
      "\n");
}

namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

// docs/configuration.md holds, between its two markers, exactly what `multizoom docs
// configuration` prints now: the page cannot drift from the schema.
TEST(Schema, ConfigurationPageMatchesTheSchema) {
  const fs::path page = fs::path(MULTIZOOM_SOURCE_DIR) / "docs" / "configuration.md";
  std::ifstream in(page);
  ASSERT_TRUE(in) << page.string() << ": cannot read the page";
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<std::string> lines = split_lines(text.str());
  std::vector<std::size_t> begin, end;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] == mz::app::kConfigurationBegin) begin.push_back(i);
    if (lines[i] == mz::app::kConfigurationEnd) end.push_back(i);
  }
  ASSERT_EQ(begin.size(), 1u) << page.string() << " must hold the line '"
                              << mz::app::kConfigurationBegin << "' once";
  ASSERT_EQ(end.size(), 1u) << page.string() << " must hold the line '"
                            << mz::app::kConfigurationEnd << "' once";
  ASSERT_LT(begin[0], end[0]) << page.string() << ": the END marker comes before the BEGIN one";

  const std::vector<std::string> want = split_lines(mz::app::configuration_reference());
  const std::vector<std::string> have(lines.begin() + static_cast<std::ptrdiff_t>(begin[0]) + 1,
                                      lines.begin() + static_cast<std::ptrdiff_t>(end[0]));
  for (std::size_t i = 0; i < std::max(want.size(), have.size()); ++i) {
    const std::string page_line = i < have.size() ? "'" + have[i] + "'" : "(the END marker)";
    const std::string schema_line = i < want.size() ? "'" + want[i] + "'" : "(the END marker)";
    if (i < want.size() && i < have.size() && want[i] == have[i]) continue;
    FAIL() << page.string() << ":" << begin[0] + 2 + i
           << ": the generated block differs from the schema (the page is stale)\n"
           << "  page:   " << page_line << "\n"
           << "  schema: " << schema_line << "\n"
           << "Run scripts/gen-config-docs (after building build/multizoom) to rewrite the block "
              "from `multizoom docs configuration`.";
  }
}

TEST(Schema, AccelSchemaRequiresNothing) {
  const YAML::Node v = cfg::validate(mz::run::accel_schema(), YAML::Node(), "accel.yaml");
  EXPECT_TRUE(v["gravity"]["enabled"].as<bool>());
  EXPECT_FALSE(v["time"]["dt"]);
}

// ---------------------------------------------------------------------------------------------
// parse_run_config: cross-key checks and derived values

namespace {
mz::run::RunConfig parse(const YAML::Node& root, const std::vector<std::string>& overrides = {}) {
  return mz::run::parse_run_config(root, "run.yaml", "/base/dir", overrides);
}
std::string parse_error(const std::vector<std::string>& overrides, YAML::Node root = minimal()) {
  return input_error([&] { parse(root, overrides); });
}
}  // namespace

TEST(RunConfig, MinimalDerivedValues) {
  const auto c = parse(minimal());
  EXPECT_EQ(c.origin, "run.yaml");
  EXPECT_EQ(c.ics_file, fs::path("/base/dir/ic.hdf5"));
  EXPECT_EQ(c.out_dir, fs::path("/base/dir/out"));
  EXPECT_FALSE(c.box.has_value());
  EXPECT_FALSE(c.periodic);
  EXPECT_FALSE(c.units.physical);
  EXPECT_EQ(c.units.G, 1.0);
  EXPECT_EQ(c.gravity.G, 1.0);
  EXPECT_EQ(c.gravity.softening, 0.05);
  EXPECT_EQ(c.t_begin, 0.0);
  EXPECT_EQ(c.t_end, 1.0);
  EXPECT_EQ(c.dt, 0.01);
  ASSERT_EQ(c.out_times.size(), 1u);  // default: one snapshot at the end
  EXPECT_EQ(c.out_times[0], 1.0);
  EXPECT_EQ(c.timeline_every, 1);
  EXPECT_EQ(c.checkpoint_every, 1000);
  EXPECT_EQ(c.checkpoint_keep, 2);
  EXPECT_EQ(c.threads, 0);
  // The used tree records resolved paths and G.
  EXPECT_EQ(c.used["ics"]["file"].as<std::string>(), "/base/dir/ic.hdf5");
  EXPECT_EQ(c.used["output"]["dir"].as<std::string>(), "/base/dir/out");
  EXPECT_EQ(c.used["units"]["G"].as<double>(), 1.0);
}

TEST(RunConfig, PathsBoxTimesAndUnits) {
  const auto c =
      parse(minimal(), {"ics.file=/abs/ic.hdf5", "output.dir=../run1", "box.size=[1, 2, 3]",
                        "output.times=[0.5, 0.25, 1.0]", "units.G=43007.1"});
  EXPECT_EQ(c.ics_file, fs::path("/abs/ic.hdf5"));
  EXPECT_EQ(c.out_dir, fs::path("/base/run1"));
  ASSERT_TRUE(c.box.has_value());
  EXPECT_EQ((*c.box)[0], 1.0);
  EXPECT_EQ((*c.box)[2], 3.0);
  EXPECT_EQ(c.out_times, (std::vector<double>{0.25, 0.5, 1.0}));  // sorted
  EXPECT_EQ(c.units.G, 43007.1);
  EXPECT_EQ(c.gravity.G, 43007.1);
  const auto s = parse(minimal(), {"box.size=20", "output.times=0.5"});
  EXPECT_EQ(*s.box, (std::array<double, 3>{20, 20, 20}));
  EXPECT_EQ(s.out_times, std::vector<double>{0.5});
}

TEST(RunConfig, PhysicalUnits) {
  const auto c = parse(minimal(), {"units.length_in_cm=3.085678e21", "units.mass_in_g=1.989e43",
                                   "units.velocity_in_cm_per_s=1e5"});
  EXPECT_TRUE(c.units.physical);
  // G derived from the CODATA G_cgs (see test_core): 43021.93 within the 7 given digits.
  EXPECT_NEAR(c.units.G, 43021.93, 1e-6 * 43021.93);
  EXPECT_EQ(c.gravity.G, c.units.G);
  EXPECT_EQ(c.used["units"]["G"].as<double>(), c.units.G);
  // An explicit G within 1% of the derived one overrides it (GADGET's G = 6.672e-8 gives
  // 43007.1 in these units), so runs can match GADGET's constant exactly.
  const auto g = parse(minimal(), {"units.length_in_cm=3.085678e21", "units.mass_in_g=1.989e43",
                                   "units.velocity_in_cm_per_s=1e5", "units.G=43007.1"});
  EXPECT_EQ(g.units.G, 43007.1);
  EXPECT_EQ(g.gravity.G, 43007.1);
}

TEST(RunConfig, UnitsPartlyGiven) {
  std::string m = parse_error({"units.length_in_cm=3.085678e21"});
  EXPECT_HAS(m, "run.yaml");
  EXPECT_HAS(m, "units");
  EXPECT_HAS(m, "give all three");
  m = parse_error({"units.length_in_cm=3.085678e21", "units.mass_in_g=1.989e43"});
  EXPECT_HAS(m, "velocity_in_cm_per_s");
}

TEST(RunConfig, UnitsContradictingG) {
  const std::string m = parse_error({"units.length_in_cm=3.085678e21", "units.mass_in_g=1.989e43",
                                     "units.velocity_in_cm_per_s=1e5", "units.G=43.0071"});
  EXPECT_HAS(m, "units.G");
  EXPECT_HAS(m, "contradicts");
}

TEST(RunConfig, EndNotAfterBegin) {
  std::string m = parse_error({"time.begin=1.0"});  // end = 1.0 too
  EXPECT_HAS(m, "time.end");
  EXPECT_HAS(m, "time.begin");
  m = parse_error({"time.begin=2", "time.end=1"});
  EXPECT_HAS(m, "time.end (1) must be greater than time.begin (2)");
  EXPECT_NO_THROW(parse(minimal(), {"time.begin=-1", "time.end=-0.5"}));
}

TEST(RunConfig, OutputTimes) {
  std::string m = parse_error({"time.begin=0.5", "output.times=[0.6, 0.4]"});
  EXPECT_HAS(m, "output.times");
  EXPECT_HAS(m, "0.4 is before time.begin");
  m = parse_error({"output.times=[0.5, 0.25, 0.5]"});
  EXPECT_HAS(m, "output.times");
  EXPECT_HAS(m, "twice");
  // An output exactly at time.begin is allowed (a snapshot of the ICs).
  EXPECT_NO_THROW(parse(minimal(), {"time.begin=0.5", "output.times=[0.5, 1]"}));
}

TEST(RunConfig, GravityNeedsSoftening) {
  YAML::Node root = minimal();
  root["gravity"].remove("softening");
  std::string m = parse_error({}, root);
  EXPECT_HAS(m, "gravity.softening");
  EXPECT_HAS(m, "required");
  // Without gravity, no softening is needed.
  const auto c = parse(root, {"gravity.enabled=false"});
  EXPECT_FALSE(c.gravity.enabled);
  // A periodic box without gravity is fine; periodic gravity in a box that is not a cube is not.
  const auto p =
      parse(minimal(), {"box.periodic=true", "gravity.enabled=false", "box.size=[1, 2, 3]"});
  EXPECT_TRUE(p.periodic);
  m = parse_error({"box.periodic=true", "box.size=[1, 2, 3]"});
  EXPECT_HAS(m, "run.yaml: box.");
}

TEST(RunConfig, LoadRunConfigResolvesAgainstTheFileFolder) {
  const fs::path d = temp_dir("load_run");
  std::ofstream(d / "run.yaml") << kMinimal;
  const auto c = mz::run::load_run_config(d / "run.yaml", {"time.dt=0.02"});
  EXPECT_EQ(c.ics_file, (fs::absolute(d) / "ic.hdf5").lexically_normal());
  EXPECT_EQ(c.out_dir, (fs::absolute(d) / "out").lexically_normal());
  EXPECT_EQ(c.dt, 0.02);
  EXPECT_HAS(c.origin, "run.yaml");
  // Errors name the file.
  std::ofstream(d / "bad.yaml") << kMinimal << "box:\n  periodc: true\n";
  const std::string m = input_error([&] { mz::run::load_run_config(d / "bad.yaml", {}); });
  EXPECT_HAS(m, (d / "bad.yaml").string());
  EXPECT_HAS(m, "did you mean 'periodic'?");
  fs::remove_all(d);
}
