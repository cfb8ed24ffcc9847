// Command-line overrides: parsing `--key value`, precedence over the file, and errors that say
// "command line" for what came from there.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config_test_util.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::config {
namespace {

using testing::error_of;
using ::testing::HasSubstr;
using testing::TempDir;

constexpr std::string_view kFile = R"(transport:
  max_queue_frames: 256
  peers: [a, b]
node:
  name: sound
  count: 5
)";

ConfigDocument doc_of(std::string_view text) {
  return ConfigDocument::from_string(text, "test.yaml");
}

TEST(ParseOverrides, SpaceAndEqualsForms) {
  const auto overrides =
      parse_overrides({"--a.b", "value", "--c=3", "--offset_deg", "-5", "--list=[x, y]", "--e="});
  const std::vector<Override> expected{
      {"a.b", "value"}, {"c", "3"}, {"offset_deg", "-5"}, {"list", "[x, y]"}, {"e", ""}};
  EXPECT_EQ(overrides, expected);
  EXPECT_TRUE(parse_overrides({}).empty());
}

TEST(ParseOverrides, DanglingKeyIsAnError) {
  auto e = error_of([] { (void)parse_overrides({"--a.b", "1", "--port"}); });
  EXPECT_EQ(e.file(), "command line");
  EXPECT_EQ(e.key(), "port");
  EXPECT_STREQ(e.what(),
               "command line: key 'port': missing value (write --port VALUE or --port=VALUE)");
  // Followed by another option, the key has no value either.
  e = error_of([] { (void)parse_overrides({"--port", "--host", "x"}); });
  EXPECT_EQ(e.key(), "port");
}

TEST(ParseOverrides, PositionalArgumentsAndBadKeysAreErrors) {
  auto e = error_of([] { (void)parse_overrides({"--a", "1", "stray"}); });
  EXPECT_STREQ(e.what(),
               "command line: unexpected argument 'stray' (settings are given as --key value or "
               "--key=value)");
  e = error_of([] { (void)parse_overrides({"-v"}); });
  EXPECT_THAT(e.what(), HasSubstr("unexpected argument '-v'"));
  e = error_of([] { (void)parse_overrides({"--"}); });
  EXPECT_THAT(e.what(), HasSubstr("unexpected argument '--'"));
  for (const char* bad : {"--a..b=1", "--.a=1", "--a.=1", "--a[0]=1", "--=1"}) {
    e = error_of([&] { (void)parse_overrides({bad}); });
    EXPECT_THAT(e.what(), HasSubstr("not a dotted key")) << bad;
    EXPECT_EQ(e.file(), "command line") << bad;
  }
}

TEST(Overrides, TakePrecedenceOverTheFile) {
  auto doc = doc_of(kFile);
  doc.apply_overrides(parse_overrides(
      {"--transport.max_queue_frames", "500", "--transport.peers", "[c]", "--node.name=face"}));
  const Section root = doc.root();
  const Section transport = root.section("transport");
  EXPECT_EQ(transport.required<std::uint32_t>("max_queue_frames"), 500u);
  EXPECT_EQ(transport.required<std::vector<std::string>>("peers"), std::vector<std::string>{"c"});
  const Section node = root.section("node");
  EXPECT_EQ(node.required<std::string>("name"), "face");
  EXPECT_EQ(node.required<int>("count"), 5);  // untouched
  EXPECT_NO_THROW(doc.check_all_keys_used());
}

TEST(Overrides, LaterOverrideOfTheSameKeyWins) {
  auto doc = doc_of(kFile);
  apply_override(doc, "node.count", "6");
  apply_override(doc, "node.count", "7");
  EXPECT_EQ(doc.root().section("node").required<int>("count"), 7);
}

TEST(Overrides, CreateKeysAndSections) {
  auto doc = doc_of(kFile);
  apply_override(doc, "transport.heartbeat_interval_ms", "250");
  apply_override(doc, "audition.peaks.min_hz", "80");
  apply_override(doc, "flow", "{a: 1, b: [2, 3]}");
  apply_override(doc, "quoted", "'007'");
  const Section root = doc.root();
  EXPECT_EQ(root.section("transport").get<int>("heartbeat_interval_ms", 500), 250);
  EXPECT_EQ(root.section("audition").section("peaks").required<int>("min_hz"), 80);
  const Section flow = root.section("flow");
  EXPECT_EQ(flow.required<int>("a"), 1);
  EXPECT_EQ(flow.required<std::vector<int>>("b"), (std::vector<int>{2, 3}));
  EXPECT_EQ(root.required<std::string>("quoted"), "007");
}

TEST(Overrides, BadValueIsReportedAsCommandLine) {
  auto doc = doc_of(kFile);
  apply_override(doc, "transport.max_queue_frames", "abc");
  const Section transport = doc.root().section("transport");
  const auto e = error_of([&] { (void)transport.required<std::uint32_t>("max_queue_frames"); });
  EXPECT_EQ(e.file(), "command line");
  EXPECT_EQ(e.line(), 0);
  EXPECT_STREQ(e.what(),
               "command line: key 'transport.max_queue_frames': expected a non-negative integer, "
               "got 'abc'");
  // A value next to it still comes from the file.
  apply_override(doc, "node.count", "5");
  const auto f = error_of([&] { (void)transport.required<int>("peers"); });
  EXPECT_STREQ(f.what(), "test.yaml:3:3: key 'transport.peers': expected an integer, got a list");
}

TEST(Overrides, InvalidYamlValue) {
  auto doc = doc_of(kFile);
  const auto e = error_of([&] { apply_override(doc, "transport.peers", "[a, b"); });
  EXPECT_EQ(e.file(), "command line");
  EXPECT_EQ(e.key(), "transport.peers");
  EXPECT_THAT(e.what(), HasSubstr("value '[a, b' is not valid YAML"));
  const auto dup = error_of([&] { apply_override(doc, "x", "{a: 1, a: 2}"); });
  EXPECT_STREQ(dup.what(), "command line: key 'x.a': duplicate key");
}

TEST(Overrides, ThroughAScalarIsAnError) {
  auto doc = doc_of(kFile);
  const auto e = error_of([&] { apply_override(doc, "node.name.first", "x"); });
  EXPECT_STREQ(e.what(),
               "command line: key 'node.name.first': 'node.name' is 'sound' (test.yaml:5), not a "
               "section");
}

TEST(Overrides, UnknownOverrideKeyIsReportedAsCommandLine) {
  auto doc = doc_of(kFile);
  doc.apply_overrides(parse_overrides({"--transport.max_queu_frames", "5"}));
  const Section transport = doc.root().section("transport");
  (void)transport.required<int>("max_queue_frames");
  (void)transport.required<std::vector<std::string>>("peers");
  (void)transport.get<int>("heartbeat_interval_ms", 500);
  const Section node = doc.root().section("node");
  (void)node.required<std::string>("name");
  (void)node.required<int>("count");
  const auto e = error_of([&] { doc.check_all_keys_used(); });
  EXPECT_EQ(e.file(), "command line");
  EXPECT_EQ(e.key(), "transport.max_queu_frames");
  EXPECT_THAT(e.what(), HasSubstr("command line: key 'transport.max_queu_frames': unknown key"));
}

TEST(Overrides, UnknownOverrideSectionNamesTheKeyTyped) {
  auto doc = doc_of("a: 1\n");
  apply_override(doc, "nosuch.deep.key", "1");
  (void)doc.root().required<int>("a");
  EXPECT_EQ(doc.unknown_keys(), std::vector<std::string>{"nosuch.deep.key"});
  const auto e = error_of([&] { doc.check_all_keys_used(); });
  EXPECT_STREQ(e.what(),
               "command line: key 'nosuch.deep.key': unknown key (this program does not read it)");
}

TEST(Overrides, SuggestsTheKeyTheProgramAskedFor) {
  auto doc = doc_of("node: {name: sound}\n");
  apply_override(doc, "node.cycle_sm", "30");
  const Section node = doc.root().section("node");
  (void)node.required<std::string>("name");
  EXPECT_EQ(node.get<int>("cycle_ms", 40), 40);  // the typo did not set it
  const auto e = error_of([&] { doc.check_all_keys_used(); });
  EXPECT_THAT(e.what(), HasSubstr("did you mean 'cycle_ms'?"));
}

TEST(Overrides, MissingValueInASectionMadeOnTheCommandLine) {
  auto doc = doc_of("a: 1\n");
  apply_override(doc, "extra.x", "1");
  const Section extra = doc.root().section("extra");
  const auto e = error_of([&] { (void)extra.required<int>("y"); });
  EXPECT_STREQ(e.what(), "command line: key 'extra.y': required value missing");
}

TEST(Overrides, RelativePathOnTheCommandLineIsRelativeToTheCurrentDirectory) {
  TempDir dir;
  auto doc = load_config_file(dir.write("conf/node.yaml", "db: faces.db\nother: o.db\n"));
  apply_override(doc, "db", "mine.db");
  EXPECT_EQ(doc.root().required_path("db"), std::filesystem::path("mine.db"));
  EXPECT_EQ(doc.root().required_path("other"), dir.path() / "conf" / "o.db");
}

TEST(Overrides, DoNotWriteThroughAnAlias) {
  auto doc = doc_of("base: &b 5\ncopy: *b\n");
  apply_override(doc, "copy", "6");
  EXPECT_EQ(doc.root().required<int>("base"), 5);
  EXPECT_EQ(doc.root().required<int>("copy"), 6);
}

}  // namespace
}  // namespace sigtrack::config
