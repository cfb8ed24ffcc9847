#pragma once
// Internals shared by the config sources: the parsed tree, where its nodes came from and which
// keys the program read.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "sigtrack/config/config.hpp"

namespace sigtrack::config::detail {

// Deeper than this is a mistake (or a recursive alias, which yaml-cpp turns into a cycle).
inline constexpr int kMaxDepth = 64;

struct Location {
  std::string file;
  int line = 0;    // 1-based, 0 unknown
  int column = 0;  // 1-based, 0 unknown
};

ConfigError make_error(const Location& where, std::string key, std::string detail);

struct DocumentState {
  YAML::Node root;  // always a mapping
  std::string source_name;
  std::filesystem::path base_dir;
  // Paths read: true = read as a section (its keys are checked), false = read as a whole value.
  std::map<std::string, bool, std::less<>> used;
  // Paths the program asked for that were absent: the candidates for "did you mean".
  std::set<std::string, std::less<>> requested_absent;
  // Override keys in the order applied, and the mappings created only to hold them.
  std::vector<std::string> override_keys;
  std::set<std::string, std::less<>> created_by_override;

  bool from_command_line(std::string_view path) const;
  // Where the node at `path` was written (mark: yaml-cpp's, 0-based, may be null).
  Location locate(std::string_view path, const YAML::Mark& mark) const;
  void mark_used(const std::string& path, bool as_section) {
    used[path] = used[path] || as_section;
  }
};

struct SectionNode {
  YAML::Node node;  // a mapping, or null for an empty section
  std::string path;
  YAML::Mark mark = YAML::Mark::null_mark();  // of the key introducing it (null: top level)
};

// One key of a section as found (or not) in the tree.
struct Entry {
  bool present = false;  // the key is in the mapping (maybe with a null value)
  YAML::Node key_node;
  YAML::Node value;
  std::string path;
};

// The key `key` of mapping `section` (no bookkeeping).
Entry find_entry(const SectionNode& section, std::string_view key);

std::string join_path(std::string_view prefix, std::string_view key);
std::string index_path(std::string_view prefix, std::size_t index);
// "a mapping", "a list", "null", "'abc'", "the quoted string '7'".
std::string describe(const YAML::Node& node);
// Small edit distance for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);
bool close_enough(std::string_view typed, std::string_view wanted);
// Rejects duplicate keys, non-scalar keys, keys with '.', '[', ']' or '=' and deep nesting.
void validate_tree(const YAML::Node& node, const std::string& path, int depth,
                   const DocumentState& doc);

}  // namespace sigtrack::config::detail
