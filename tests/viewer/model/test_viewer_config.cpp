// config/viewer.yaml loads; bad values are errors naming file, line and key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "sigtrack/viewer/viewer_config_loader.hpp"

namespace sigtrack::viewer {
namespace {

std::filesystem::path source_dir() {
  const char* d = std::getenv("SIGTRACK_SOURCE_DIR");
  return d != nullptr ? d : ".";
}

TEST(ViewerConfig, ShippedFileLoadsWithNoUnknownKeys) {
  auto doc = config::load_config_file(source_dir() / "config/viewer.yaml");
  const auto cfg = load_viewer_config(doc.root().section("viewer"));
  const auto out = load_output_settings(doc.root().section("output"));
  doc.root().section("node").get<double>("cycle_ms", 0);
  doc.root().section("node").get<double>("status_interval_ms", 0);
  doc.root().section("node").get("deployment", "");
  doc.root().section("node").get("name", "");
  EXPECT_NO_THROW(doc.check_all_keys_used());
  EXPECT_TRUE(cfg.show_radar);
  EXPECT_TRUE(cfg.show_stream_chart);
  EXPECT_GT(cfg.stream.association_line_px, cfg.stream.stream_line_px);
  EXPECT_EQ(out.video_fourcc.size(), 4u);
}

TEST(ViewerConfig, ColourParses) {
  auto doc = config::load_config_string("viewer:\n  colours:\n    focus: '#ff8000'\n");
  const auto cfg = load_viewer_config(doc.root().section("viewer"));
  EXPECT_EQ(cfg.colours.focus, (Colour{255, 128, 0}));
}

TEST(ViewerConfig, BadColourNamesFileLineAndKey) {
  auto doc = config::load_config_string("viewer:\n  colours:\n    focus: 'pink'\n", "v.yaml");
  try {
    load_viewer_config(doc.root().section("viewer"));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "viewer.colours.focus");
    EXPECT_NE(std::string(e.what()).find("v.yaml:3"), std::string::npos) << e.what();
  }
}

TEST(ViewerConfig, AssociationLineMustBeThickerThanAStreamLine) {
  auto doc = config::load_config_string(
      "viewer:\n  stream:\n    stream_line_px: 3\n    association_line_px: 3\n", "v.yaml");
  try {
    load_viewer_config(doc.root().section("viewer"));
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "viewer.stream.association_line_px");
    EXPECT_EQ(e.line(), 4);
  }
}

TEST(ViewerConfig, UnknownChartIsAnError) {
  auto doc = config::load_config_string("viewer:\n  charts: [radar, pie]\n", "v.yaml");
  EXPECT_THROW(load_viewer_config(doc.root().section("viewer")), config::ConfigError);
}

TEST(ViewerConfig, FourccMustHaveFourCharacters) {
  auto doc = config::load_config_string("output:\n  video_fourcc: mp4\n", "v.yaml");
  EXPECT_THROW(load_output_settings(doc.root().section("output")), config::ConfigError);
}

}  // namespace
}  // namespace sigtrack::viewer
