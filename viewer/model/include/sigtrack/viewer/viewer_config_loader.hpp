#pragma once
// Reads config/viewer.yaml's `viewer` and `output` sections into the plain structs of
// viewer_config.hpp. Errors are config::ConfigErrors naming file, line and key.

#include "sigtrack/config/config.hpp"
#include "sigtrack/viewer/viewer_config.hpp"

namespace sigtrack::viewer {

ViewerConfig load_viewer_config(const config::Section& viewer);
OutputSettings load_output_settings(const config::Section& output);
// "#rrggbb" (or "rrggbb"); throws the section's error at `key` for anything else.
Colour parse_colour(const config::Section& section, std::string_view key, Colour default_value);

}  // namespace sigtrack::viewer
