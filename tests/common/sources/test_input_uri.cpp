#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "sigtrack/sources/input_uri.hpp"
#include "source_test_support.hpp"

namespace sigtrack::sources {
namespace {

using testing::TempDir;
using testing::throws_with;
using Scheme = InputUri::Scheme;

void touch(const std::filesystem::path& p) { std::ofstream(p) << "x"; }

TEST(InputUri, ExplicitSchemesKeepTheirTarget) {
  struct Case {
    const char* text;
    Scheme scheme;
    const char* target;
  };
  const Case cases[] = {
      {"alsa:default", Scheme::kAlsa, "default"},
      // Only the first colon separates the scheme: ALSA names have their own.
      {"alsa:hw:1,0", Scheme::kAlsa, "hw:1,0"},
      {"file:talk.wav", Scheme::kFile, "talk.wav"},
      {"file:/no/such/dir/x.avi", Scheme::kFile, "/no/such/dir/x.avi"},
      {"v4l2:/dev/video0", Scheme::kV4l2, "/dev/video0"},
      {"camera:0", Scheme::kCamera, "0"},
      {"camera:12", Scheme::kCamera, "12"},
      {"images:frames/", Scheme::kImages, "frames/"},
      {"sim:scene.yaml", Scheme::kSim, "scene.yaml"},
      {"log:run.siglog", Scheme::kLog, "run.siglog"},
      {"log:events.jsonl", Scheme::kLog, "events.jsonl"},
      {"file:///tmp/a.wav", Scheme::kFile, "/tmp/a.wav"},
      {"file://localhost/tmp/a.wav", Scheme::kFile, "/tmp/a.wav"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const auto uri = parse_input_uri(c.text);
    EXPECT_EQ(uri.scheme, c.scheme);
    EXPECT_EQ(uri.target, c.target);
    EXPECT_EQ(uri.text, std::string(scheme_name(c.scheme)) + ":" + c.target);
    EXPECT_TRUE(uri.parts.empty());
  }
}

TEST(InputUri, BarePathsResolveByWhatTheyAre) {
  TempDir dir;
  touch(dir / "talk.wav");
  touch(dir / "run.siglog");
  touch(dir / "events.jsonl");
  std::filesystem::create_directory(dir / "frames");

  const auto wav = parse_input_uri((dir / "talk.wav").string());
  EXPECT_EQ(wav.scheme, Scheme::kFile);
  EXPECT_EQ(wav.target, (dir / "talk.wav").string());
  EXPECT_EQ(wav.text, "file:" + (dir / "talk.wav").string());

  EXPECT_EQ(parse_input_uri((dir / "frames").string()).scheme, Scheme::kImages);
  EXPECT_EQ(parse_input_uri((dir / "run.siglog").string()).scheme, Scheme::kLog);
  EXPECT_EQ(parse_input_uri((dir / "events.jsonl").string()).text,
            "log:" + (dir / "events.jsonl").string());
}

TEST(InputUri, BarePathWithAColonThatExistsIsAPath) {
  TempDir dir;
  const auto odd = dir / "take:2.wav";
  touch(odd);
  EXPECT_EQ(parse_input_uri(odd.string()).scheme, Scheme::kFile);
}

TEST(InputUri, MissingBarePathIsAnError) {
  TempDir dir;
  EXPECT_TRUE(throws_with<std::invalid_argument>(
      [&] { parse_input_uri((dir / "nothing.wav").string()); }, "does not exist"));
  // The message also says what a URI may be.
  EXPECT_TRUE(throws_with<std::invalid_argument>(
      [&] { parse_input_uri((dir / "nothing.wav").string()); }, "images:DIR"));
}

TEST(InputUri, SideBySideWrapsOneCameraInput) {
  TempDir dir;
  touch(dir / "rig.avi");
  const auto uri = parse_input_uri("sbs:" + (dir / "rig.avi").string());
  EXPECT_EQ(uri.scheme, Scheme::kSideBySide);
  ASSERT_EQ(uri.parts.size(), 1u);
  EXPECT_EQ(uri.parts[0], "file:" + (dir / "rig.avi").string());
  EXPECT_EQ(uri.text, "sbs:" + uri.parts[0]);
  EXPECT_EQ(parse_input_uri("sbs:camera:2").parts[0], "camera:2");
  EXPECT_TRUE(throws_with<std::invalid_argument>([&] { parse_input_uri("sbs:sim:x.yaml"); },
                                                 "is not a camera input"));
}

TEST(InputUri, PairHasTwoCanonicalParts) {
  TempDir dir;
  touch(dir / "left.avi");
  std::filesystem::create_directory(dir / "right");
  const auto text = "pair:" + (dir / "left.avi").string() + "," + (dir / "right").string();
  const auto uri = parse_input_uri(text);
  EXPECT_EQ(uri.scheme, Scheme::kPair);
  ASSERT_EQ(uri.parts.size(), 2u);
  EXPECT_EQ(uri.parts[0], "file:" + (dir / "left.avi").string());
  EXPECT_EQ(uri.parts[1], "images:" + (dir / "right").string());
  EXPECT_EQ(uri.text, "pair:" + uri.parts[0] + "," + uri.parts[1]);

  const auto cams = parse_input_uri("pair:camera:0,camera:1");
  ASSERT_EQ(cams.parts.size(), 2u);
  EXPECT_EQ(cams.parts[0], "camera:0");
  EXPECT_EQ(cams.parts[1], "camera:1");
}

TEST(InputUri, BadUrisSayWhatWasExpected) {
  struct Case {
    const char* text;
    const char* needle;
  };
  const Case cases[] = {
      {"", "expected alsa:DEVICE"},
      {"mic:front", "unknown input scheme 'mic:'"},
      {"alsa:", "alsa: needs a device name"},
      {"file:", "file: needs a path"},
      {"images:", "images: needs a path"},
      {"v4l2:", "v4l2:/dev/video0"},
      {"camera:front", "camera: expects a camera index"},
      {"camera:-1", "camera: expects a camera index"},
      {"log:run.txt", "log: expects a .siglog or .jsonl file"},
      {"file://example.org/x.wav", "only local paths"},
      {"pair:a.avi", "two inputs separated by one comma"},
      {"pair:file:a.avi,file:b.avi,file:c.avi", "two inputs separated by one comma"},
      {"pair:,file:b.avi", "left side is empty"},
      {"pair:file:a.avi,", "right side is empty"},
      {"pair:file:a.avi,alsa:default", "is not a camera input"},
      {"pair:file:a.avi,/no/such/right", "right side: input '/no/such/right' does not exist"},
  };
  for (const auto& c : cases) {
    EXPECT_TRUE(throws_with<std::invalid_argument>([&] { parse_input_uri(c.text); }, c.needle))
        << "input: '" << c.text << "'";
  }
}

TEST(Pace, ParsesBothNamesAndRejectsOthers) {
  EXPECT_EQ(parse_pace("realtime"), Pace::kRealtime);
  EXPECT_EQ(parse_pace("fast"), Pace::kFast);
  EXPECT_EQ(pace_name(Pace::kRealtime), "realtime");
  EXPECT_EQ(pace_name(Pace::kFast), "fast");
  EXPECT_TRUE(throws_with<std::invalid_argument>([] { parse_pace("slow"); },
                                                 "--pace expects 'realtime' or 'fast'"));
  EXPECT_TRUE(throws_with<std::invalid_argument>([] { parse_pace("Fast"); }, "got 'Fast'"));
}

}  // namespace
}  // namespace sigtrack::sources
