#pragma once
// Reads the `attention:` section of config/attention.yaml into AttentionConfig. Errors are
// config::ConfigErrors naming file, line and key (a priority list that is not a permutation of
// sound/associated/visual, a negative time, ...).

#include "sigtrack/attention/types.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::attention {

AttentionConfig load_attention_config(const config::Section& attention);

// "sound" / "associated" / "visual" -> the class; std::nullopt for anything else.
std::optional<FocusClass> parse_focus_class(std::string_view word);

}  // namespace sigtrack::attention
