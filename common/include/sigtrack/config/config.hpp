#pragma once
// Configuration: YAML files in config/ read through a Section that remembers where every value was
// written and which keys the program read. Unknown keys, wrong types and missing values are
// ConfigErrors that name the file, the line and the dotted key; `--key value` command-line
// overrides go into the same document and are reported as coming from "command line"
// (DESIGN.md, "Command lines"). yaml-cpp stays behind this header.
//
// Typical use in a node's main:
//
//   auto doc = config::load_config_file(config_path);
//   doc.apply_overrides(config::parse_overrides(leftover_args));
//   const config::Section root = doc.root();
//   const auto node = root.section("node");
//   const auto cycle_ms = node.required_in_range<std::uint32_t>("cycle_ms", 1, 60'000);
//   ...read everything the program uses...
//   doc.check_all_keys_used();  // a typo in the file or on the command line is an error

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace sigtrack::config {

// The "file" of errors about values given as `--key value`.
inline constexpr std::string_view kCommandLine = "command line";

// A configuration problem with its place: "file:line:column: key 'a.b': detail".
class ConfigError : public std::runtime_error {
 public:
  // line and column are 1-based, 0 when unknown; key is a dotted path or empty.
  ConfigError(std::string file, int line, int column, std::string key, std::string detail);
  // Same place and fields, but what() is `full_message` (used to list several problems at once).
  ConfigError(std::string file, int line, int column, std::string key, std::string detail,
              std::string full_message);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  int column() const noexcept { return column_; }
  const std::string& key() const noexcept { return key_; }
  // The message without its location prefix.
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
  std::string detail_;
};

// The types a configuration value can be read as: these scalars and lists of them.
template <class T>
inline constexpr bool kIsConfigScalar =
    std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, std::int64_t> ||
    std::is_same_v<T, std::uint32_t> || std::is_same_v<T, std::uint64_t> ||
    std::is_same_v<T, double> || std::is_same_v<T, std::string>;
template <class T>
struct IsConfigList : std::false_type {};
template <class T>
struct IsConfigList<std::vector<T>> : std::bool_constant<kIsConfigScalar<T>> {};
template <class T>
concept ConfigValue = kIsConfigScalar<T> || IsConfigList<T>::value;
template <class T>
concept ConfigNumber = kIsConfigScalar<T> && std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

namespace detail {
struct DocumentState;
struct SectionNode;
struct Entry;
}  // namespace detail

// A view of one mapping of a document, with its dotted path ("audition", "nodes.sound"; "" for
// the top level). Cheap to copy; stays valid after the ConfigDocument is gone.
//
// Conversions are strict: numbers and booleans must be plain (unquoted) YAML scalars; an integer
// type refuses "1.5", "1e3" and out-of-range values, an unsigned type refuses negatives, a bool is
// true or false (not yes/no), a string takes any scalar but not a list or mapping. A key written
// with no value (`key:` or `key: ~`) counts as absent. Reading a key marks it used.
class Section {
 public:
  template <ConfigValue T>
  T required(std::string_view key) const;
  template <ConfigValue T>
  T get(std::string_view key, const T& default_value) const;
  std::string get(std::string_view key, const char* default_value) const {
    return get<std::string>(key, std::string(default_value));
  }
  template <ConfigValue T>
  std::optional<T> optional(std::string_view key) const;

  // Inclusive range checks; the error names the range and the value given.
  template <ConfigNumber T>
  T required_in_range(std::string_view key, T min, T max) const;
  template <ConfigNumber T>
  T get_in_range(std::string_view key, T default_value, T min, T max) const;

  // A string that must be one of `choices` (an enum in the file: `statistic: median`).
  std::string required_choice(std::string_view key,
                              std::initializer_list<std::string_view> choices) const;
  std::string get_choice(std::string_view key, std::string_view default_value,
                         std::initializer_list<std::string_view> choices) const;

  // A file-system path. A relative path written in a file is relative to that file's folder;
  // one given on the command line is relative to the current directory.
  std::filesystem::path required_path(std::string_view key) const;
  std::optional<std::filesystem::path> optional_path(std::string_view key) const;

  // A nested mapping (`key:` with nothing under it is an empty section).
  Section section(std::string_view key) const;
  std::optional<Section> optional_section(std::string_view key) const;
  // A list of mappings (`nodes: [{...}, {...}]`); elements have paths "key[0]", "key[1]", ...
  std::vector<Section> section_list(std::string_view key) const;

  // True if the key is present with a value; does not mark it used.
  bool has(std::string_view key) const;
  // The keys of this mapping in file order; does not mark them used.
  std::vector<std::string> keys() const;

  // Dotted path of this section ("" for the top level) and of one of its keys.
  const std::string& path() const;
  std::string key_path(std::string_view key) const;
  // The document's name (its file path as given, or the name passed with a string).
  const std::string& source_name() const;

  // Errors for checks the reader does itself (cross-field rules), placed at the key's value if
  // present, else at this section; error_at_element() at element `index` of a list value.
  ConfigError error(std::string_view key, std::string_view detail) const;
  ConfigError error(std::string_view detail) const;
  ConfigError error_at_element(std::string_view key, std::size_t index,
                               std::string_view detail) const;

 private:
  friend class ConfigDocument;
  Section(std::shared_ptr<detail::DocumentState> doc,
          std::shared_ptr<const detail::SectionNode> node);

  detail::Entry lookup(std::string_view key) const;
  [[noreturn]] void throw_missing(std::string_view key, const detail::Entry& entry) const;

  std::shared_ptr<detail::DocumentState> doc_;
  std::shared_ptr<const detail::SectionNode> node_;
};

// One `--key value` from the command line.
struct Override {
  std::string key;
  std::string value;
  bool operator==(const Override&) const = default;
};

// A loaded YAML document (one file or one string) plus the overrides applied to it.
// Move-only: Sections share its state, copies would not.
class ConfigDocument {
 public:
  // An empty top-level mapping named `source_name`.
  explicit ConfigDocument(std::string source_name = "<empty>");
  ConfigDocument(ConfigDocument&&) noexcept;
  ConfigDocument& operator=(ConfigDocument&&) noexcept;
  ConfigDocument(const ConfigDocument&) = delete;
  ConfigDocument& operator=(const ConfigDocument&) = delete;
  ~ConfigDocument();

  // Throws ConfigError for a missing or unreadable file, a YAML syntax error (with its line), a
  // top level that is not a mapping, duplicate keys and keys the dotted syntax cannot address
  // (containing '.', '[', ']' or '=').
  static ConfigDocument from_file(const std::filesystem::path& path);
  // `base_dir` is where relative paths in the text are resolved (default: current directory).
  static ConfigDocument from_string(std::string_view yaml_text,
                                    std::string source_name = "<string>",
                                    std::filesystem::path base_dir = {});

  Section root() const;
  const std::string& source_name() const;
  // The folder of the file (empty for the current directory).
  const std::filesystem::path& base_dir() const;

  // Sets (or creates) a dotted key to `value` parsed as YAML ("500", "[a, b]", "{x: 1}", "'007'").
  // Apply overrides before reading; later overrides of the same key win.
  void apply_override(std::string_view dotted_key, std::string_view value);
  void apply_overrides(const std::vector<Override>& overrides);

  // Dotted paths of keys present in the document (file or command line) that nothing read, in
  // document order. A section that was read is searched; a value that was read is not.
  std::vector<std::string> unknown_keys() const;
  // Throws a ConfigError placed at the first unknown key whose what() lists every one
  // ("did you mean ...?" where a key the program asked for is close).
  void check_all_keys_used() const;

 private:
  std::shared_ptr<detail::DocumentState> state_;
};

ConfigDocument load_config_file(const std::filesystem::path& path);
ConfigDocument load_config_string(std::string_view yaml_text, std::string source_name = "<string>");
inline void apply_override(ConfigDocument& doc, std::string_view dotted_key,
                           std::string_view value) {
  doc.apply_override(dotted_key, value);
}

// Turns the arguments a program left over (`--a.b value --c=3`) into overrides. Throws a
// ConfigError ("command line") for a positional argument, a `--key` without a value (at the end,
// or followed by another `--option`) and a key that is not dotted names.
std::vector<Override> parse_overrides(const std::vector<std::string>& args);

}  // namespace sigtrack::config
