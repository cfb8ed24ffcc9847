// Reading YAML documents: types, sections, lists, and errors that name file, line and key.
// Line and column numbers are counted by hand in the texts below (first line of a text = 1).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::config {
namespace {

using testing::error_of;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::TempDir;

ConfigDocument doc_of(std::string_view text) {
  return ConfigDocument::from_string(text, "test.yaml");
}

TEST(ConfigValues, ReadsEveryScalarType) {
  const auto doc = doc_of(R"(flag: true
off: False
count: -42
big: -9223372036854775808
frames: 4294967295
bytes: 18446744073709551615
hex: 0x1F
octal: 0o17
gain: 2.5
tiny: -1.5e-3
whole: 3
far: .inf
name: sound
quoted: "007"
)");
  const Section s = doc.root();
  EXPECT_TRUE(s.required<bool>("flag"));
  EXPECT_FALSE(s.required<bool>("off"));
  EXPECT_EQ(s.required<int>("count"), -42);
  EXPECT_EQ(s.required<std::int64_t>("big"), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(s.required<std::uint32_t>("frames"), 4294967295u);
  EXPECT_EQ(s.required<std::uint64_t>("bytes"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(s.required<int>("hex"), 31);
  EXPECT_EQ(s.required<int>("octal"), 15);
  EXPECT_DOUBLE_EQ(s.required<double>("gain"), 2.5);
  EXPECT_DOUBLE_EQ(s.required<double>("tiny"), -0.0015);
  EXPECT_DOUBLE_EQ(s.required<double>("whole"), 3.0);  // an integer is a fine double
  EXPECT_TRUE(std::isinf(s.required<double>("far")));
  EXPECT_EQ(s.required<std::string>("name"), "sound");
  EXPECT_EQ(s.required<std::string>("quoted"), "007");  // quoting keeps the leading zeros
  EXPECT_NO_THROW(doc.check_all_keys_used());
}

TEST(ConfigValues, NestedSectionsAndLists) {
  const auto doc = doc_of(R"(audition:
  peaks:
    min_hz: 90
    max_hz: 3000
  azimuths_deg: [-90, 0, 90]
  names:
    - left
    - right
  empty: []
)");
  const Section audition = doc.root().section("audition");
  EXPECT_EQ(audition.path(), "audition");
  const Section peaks = audition.section("peaks");
  EXPECT_EQ(peaks.path(), "audition.peaks");
  EXPECT_EQ(peaks.required<int>("min_hz"), 90);
  EXPECT_EQ(peaks.required<int>("max_hz"), 3000);
  EXPECT_EQ(audition.required<std::vector<int>>("azimuths_deg"), (std::vector<int>{-90, 0, 90}));
  EXPECT_EQ(audition.required<std::vector<std::string>>("names"),
            (std::vector<std::string>{"left", "right"}));
  EXPECT_TRUE(audition.required<std::vector<double>>("empty").empty());
  EXPECT_EQ(audition.keys(), (std::vector<std::string>{"peaks", "azimuths_deg", "names", "empty"}));
  EXPECT_NO_THROW(doc.check_all_keys_used());
}

TEST(ConfigValues, SectionListsHaveIndexedPaths) {
  const auto doc = doc_of(R"(people:
  - {name: a, height_m: 1.8}
  - name: b
    heigth_m: 1.6
)");
  const auto people = doc.root().section_list("people");
  ASSERT_EQ(people.size(), 2u);
  EXPECT_EQ(people[1].path(), "people[1]");
  EXPECT_EQ(people[0].required<std::string>("name"), "a");
  EXPECT_DOUBLE_EQ(people[0].required<double>("height_m"), 1.8);
  EXPECT_EQ(people[1].required<std::string>("name"), "b");
  EXPECT_DOUBLE_EQ(people[1].get<double>("height_m", 1.7), 1.7);
  // The typo in the second element is found inside the list.
  const auto e = error_of([&] { doc.check_all_keys_used(); });
  EXPECT_EQ(e.key(), "people[1].heigth_m");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.column(), 5);
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'height_m'?"));
}

TEST(ConfigValues, DefaultsOptionalsAndNullMeanAbsent) {
  const auto doc = doc_of(R"(a:
b: ~
c: 7
)");
  const Section s = doc.root();
  EXPECT_EQ(s.get<int>("a", 5), 5);  // written without a value
  EXPECT_EQ(s.get<int>("b", 6), 6);  // explicit null
  EXPECT_EQ(s.get<int>("c", 0), 7);
  EXPECT_EQ(s.get<int>("missing", 8), 8);
  EXPECT_EQ(s.get("name", "fallback"), "fallback");
  EXPECT_FALSE(s.optional<double>("b").has_value());
  EXPECT_EQ(s.optional<int>("c"), 7);
  EXPECT_FALSE(s.has("a"));
  EXPECT_TRUE(s.has("c"));
  EXPECT_FALSE(s.optional_section("nothing").has_value());
  // `a:` with no value, read as a section, is an empty section.
  EXPECT_TRUE(s.section("a").keys().empty());
  EXPECT_NO_THROW(doc.check_all_keys_used());
}

TEST(ConfigErrors, UnknownKeyNamesFileLineKeyAndSuggestion) {
  const auto doc = doc_of(R"(node:
  name: sound
audition:
  peak_min_hz: 90
  peak_mx_hz: 3000
)");
  const Section root = doc.root();
  EXPECT_EQ(root.section("node").required<std::string>("name"), "sound");
  const Section audition = root.section("audition");
  EXPECT_EQ(audition.required<int>("peak_min_hz"), 90);
  EXPECT_EQ(audition.get<int>("peak_max_hz", 3000), 3000);
  EXPECT_EQ(doc.unknown_keys(), std::vector<std::string>{"audition.peak_mx_hz"});
  const auto e = error_of([&] { doc.check_all_keys_used(); });
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.column(), 3);
  EXPECT_EQ(e.key(), "audition.peak_mx_hz");
  EXPECT_STREQ(e.what(),
               "test.yaml:5:3: key 'audition.peak_mx_hz': unknown key (this program does not "
               "read it); did you mean 'peak_max_hz'?");
}

TEST(ConfigErrors, EveryUnknownKeyIsListedAndUnreadSectionsAreUnknownAsAWhole) {
  const auto doc = doc_of(R"(used: 1
extra: 2
viewr:
  width: 3
inner:
  known: 4
  stray: 5
)");
  const Section root = doc.root();
  (void)root.required<int>("used");
  (void)root.section("inner").required<int>("known");
  EXPECT_EQ(doc.unknown_keys(), (std::vector<std::string>{"extra", "viewr", "inner.stray"}));
  const auto e = error_of([&] { doc.check_all_keys_used(); });
  EXPECT_EQ(e.line(), 2);  // the first one
  EXPECT_EQ(e.key(), "extra");
  EXPECT_THAT(e.what(), HasSubstr("test.yaml:3:1: key 'viewr'"));
  EXPECT_THAT(e.what(), HasSubstr("test.yaml:7:3: key 'inner.stray'"));
}

TEST(ConfigErrors, WrongTypeNamesTheLineOfTheValue) {
  const auto doc = doc_of(R"(audition:
  rate: abc
  count: 1.5
  frames: -3
  flag: yes
  port: "7101"
  small: 3000000000
  peers: [1, two]
  sub:
    x: 1
  list: 5
  name: [a, b]
  huge: 1e999
  nan: .nan
)");
  const Section s = doc.root().section("audition");
  auto e = error_of([&] { (void)s.required<double>("rate"); });
  EXPECT_STREQ(e.what(), "test.yaml:2:9: key 'audition.rate': expected a number, got 'abc'");
  EXPECT_EQ(e.detail(), "expected a number, got 'abc'");

  e = error_of([&] { (void)s.required<int>("count"); });
  EXPECT_STREQ(e.what(), "test.yaml:3:10: key 'audition.count': expected an integer, got '1.5'");

  e = error_of([&] { (void)s.required<std::uint32_t>("frames"); });
  EXPECT_STREQ(e.what(),
               "test.yaml:4:11: key 'audition.frames': expected a non-negative integer, got '-3'");

  e = error_of([&] { (void)s.required<bool>("flag"); });
  EXPECT_STREQ(e.what(), "test.yaml:5:9: key 'audition.flag': expected true or false, got 'yes'");

  e = error_of([&] { (void)s.required<int>("port"); });
  EXPECT_EQ(e.line(), 6);
  EXPECT_THAT(e.what(), HasSubstr("expected an integer, got the quoted string '7101'"));

  e = error_of([&] { (void)s.required<int>("small"); });
  EXPECT_EQ(e.line(), 7);
  EXPECT_THAT(e.what(), HasSubstr("expected an integer in [-2147483648, 2147483647], got "
                                  "'3000000000'"));

  e = error_of([&] { (void)s.required<std::vector<int>>("peers"); });
  EXPECT_STREQ(e.what(), "test.yaml:8:14: key 'audition.peers[1]': expected an integer, got 'two'");

  e = error_of([&] { (void)s.required<double>("sub"); });
  EXPECT_STREQ(e.what(), "test.yaml:9:3: key 'audition.sub': expected a number, got a mapping");

  e = error_of([&] { (void)s.required<std::vector<int>>("list"); });
  EXPECT_EQ(e.line(), 11);
  EXPECT_THAT(e.what(), HasSubstr("expected a list of integers, got '5' (write [5]"));

  e = error_of([&] { (void)s.required<std::string>("name"); });
  EXPECT_EQ(e.line(), 12);
  EXPECT_THAT(e.what(), HasSubstr("expected a string, got a list"));

  e = error_of([&] { (void)s.required<double>("huge"); });
  EXPECT_EQ(e.line(), 13);
  EXPECT_THAT(e.what(), HasSubstr("range"));

  e = error_of([&] { (void)s.required<double>("nan"); });
  EXPECT_EQ(e.line(), 14);
  EXPECT_THAT(e.what(), HasSubstr("NaN"));

  // A section where a scalar was expected, and the other way round.
  e = error_of([&] { (void)s.section("rate"); });
  EXPECT_STREQ(e.what(),
               "test.yaml:2:9: key 'audition.rate': expected a section (a mapping of keys), got "
               "'abc'");
}

TEST(ConfigErrors, MissingRequiredValue) {
  const auto doc = doc_of(R"(node:
  name: sound
audition:
  peak_mn_hz: 90
  peak_max_hz:
)");
  const Section root = doc.root();
  const Section audition = root.section("audition");
  // Placed at the section that lacks it, with a hint at the likely typo.
  auto e = error_of([&] { (void)audition.required<int>("peak_min_hz"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "audition.peak_min_hz");
  EXPECT_STREQ(e.what(),
               "test.yaml:3:1: key 'audition.peak_min_hz': required value missing (is "
               "'peak_mn_hz' on line 4 a typo?)");
  // Written without a value: placed at the key.
  e = error_of([&] { (void)audition.required<int>("peak_max_hz"); });
  EXPECT_STREQ(e.what(),
               "test.yaml:5:3: key 'audition.peak_max_hz': required value missing (the key has no "
               "value)");
  // At the top level there is no line to point at.
  e = error_of([&] { (void)root.section("transport"); });
  EXPECT_STREQ(e.what(), "test.yaml: key 'transport': required value missing");
  EXPECT_EQ(e.line(), 0);
}

TEST(ConfigErrors, OutOfRange) {
  const auto doc = doc_of(R"(nodes:
  sound: {port: 70000, gain: 1.5}
)");
  const Section sound = doc.root().section("nodes").section("sound");
  auto e = error_of([&] { (void)sound.required_in_range<int>("port", 1, 65535); });
  EXPECT_STREQ(e.what(),
               "test.yaml:2:17: key 'nodes.sound.port': expected a value in [1, 65535], got 70000");
  e = error_of([&] { (void)sound.get_in_range<double>("gain", 0.5, 0.0, 1.0); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.column(), 30);
  EXPECT_THAT(e.what(), HasSubstr("expected a value in [0, 1], got 1.5"));
  // A default is not range-checked against the file: it is the program's own.
  EXPECT_DOUBLE_EQ(sound.get_in_range<double>("absent", 0.25, 0.0, 1.0), 0.25);
}

TEST(ConfigErrors, Choices) {
  const auto doc = doc_of("statistic: mean\n");
  const Section s = doc.root();
  const auto e = error_of([&] { (void)s.required_choice("statistic", {"median", "mode"}); });
  EXPECT_STREQ(e.what(),
               "test.yaml:1:12: key 'statistic': expected one of median, mode; got 'mean'");
  EXPECT_EQ(s.get_choice("other", "median", {"median", "mode"}), "median");
}

TEST(ConfigErrors, YamlSyntaxErrorNamesFileAndLine) {
  TempDir dir;
  const auto file = dir.write("broken.yaml", "a: 1\nb:\n  c: 2\n d: 3\n");
  const auto e = error_of([&] { (void)load_config_file(file); });
  EXPECT_EQ(e.file(), file.string());
  EXPECT_EQ(e.line(), 4);
  EXPECT_THAT(e.what(), StartsWith(file.string() + ":4:"));
  EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));

  const auto flow = error_of([] { (void)doc_of("x: [1, 2\n"); });
  EXPECT_EQ(flow.file(), "test.yaml");
  EXPECT_GE(flow.line(), 1);
  EXPECT_THAT(flow.what(), HasSubstr("YAML syntax error"));
}

TEST(ConfigErrors, MissingFileNamesThePath) {
  TempDir dir;
  const auto missing = dir.path() / "nope.yaml";
  const auto e = error_of([&] { (void)load_config_file(missing); });
  EXPECT_EQ(e.file(), missing.string());
  EXPECT_STREQ(e.what(), (missing.string() + ": config file not found").c_str());
  const auto d = error_of([&] { (void)load_config_file(dir.path()); });
  EXPECT_THAT(d.what(), HasSubstr("is a directory"));
}

TEST(ConfigErrors, DocumentShape) {
  auto e = error_of([] { (void)doc_of("a: 1\nb: 2\na: 3\n"); });
  EXPECT_STREQ(e.what(), "test.yaml:3:1: key 'a': duplicate key (first written on line 1)");
  e = error_of([] { (void)doc_of("outer:\n  host.name: x\n"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "outer.host.name");
  EXPECT_THAT(e.what(), HasSubstr("without '.'"));
  e = error_of([] { (void)doc_of("- a\n- b\n"); });
  EXPECT_THAT(e.what(), HasSubstr("the top level must be a mapping of keys, got a list"));
  e = error_of([] { (void)doc_of("a: 1\n---\nb: 2\n"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_THAT(e.what(), HasSubstr("holds more than one YAML document"));
  e = error_of([] { (void)doc_of("? [a, b]\n: 1\n"); });
  EXPECT_THAT(e.what(), HasSubstr("a key must be a plain name, got a list"));
}

TEST(ConfigErrors, StrayCommaIsASyntaxErrorNotAHangOrAnEmptyFile) {
  // yaml-cpp 0.7's LoadAll() loops forever on these, and Load() returns the part before the ','.
  for (const char* text : {",\n", "# comment\n, x: 1\n", "a: 1\n,\n"}) {
    auto result =
        std::async(std::launch::async, [text] { return error_of([text] { (void)doc_of(text); }); });
    ASSERT_EQ(result.wait_for(std::chrono::seconds(10)), std::future_status::ready) << text;
    const ConfigError e = result.get();
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error")) << text;
    EXPECT_GE(e.line(), 1) << text;
  }
}

TEST(ConfigErrors, RecursiveAliasIsAnErrorNotAHang) {
  // yaml-cpp resolves this alias to the mapping that contains it: a cycle.
  auto result = std::async(std::launch::async,
                           [] { return error_of([] { (void)doc_of("a: &x\n  b: *x\n"); }); });
  ASSERT_EQ(result.wait_for(std::chrono::seconds(10)), std::future_status::ready);
  EXPECT_THAT(result.get().what(), HasSubstr("nested deeper than"));
}

TEST(ConfigDocument, EmptyDocumentIsAnEmptyMapping) {
  const auto doc = doc_of("# nothing but a comment\n");
  EXPECT_TRUE(doc.root().keys().empty());
  EXPECT_EQ(doc.root().get<int>("x", 3), 3);
  EXPECT_NO_THROW(doc.check_all_keys_used());
}

TEST(ConfigDocument, RelativePathsResolveAgainstTheFilesFolder) {
  TempDir dir;
  const auto file = dir.write("sub/node.yaml", "db: faces.db\nabs: /var/lib/x.db\n");
  const auto doc = load_config_file(file);
  EXPECT_EQ(doc.base_dir(), dir.path() / "sub");
  EXPECT_EQ(doc.root().required_path("db"), dir.path() / "sub" / "faces.db");
  EXPECT_EQ(doc.root().required_path("abs"), std::filesystem::path("/var/lib/x.db"));
  EXPECT_FALSE(doc.root().optional_path("none").has_value());
  EXPECT_NO_THROW(doc.check_all_keys_used());
}

TEST(ConfigDocument, SectionsOutliveTheirDocument) {
  std::optional<Section> s;
  {
    const auto doc = doc_of("a: {b: 2}\n");
    s = doc.root().section("a");
  }
  EXPECT_EQ(s->required<int>("b"), 2);
}

}  // namespace
}  // namespace sigtrack::config
