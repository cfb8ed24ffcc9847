// Loading documents, sections, overrides and the unknown-key check.

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <system_error>
#include <utility>

#include "document_state.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::config {

namespace {

std::string format_message(const std::string& file, int line, int column, const std::string& key,
                           const std::string& detail) {
  std::string out = file;
  if (line > 0) {
    out += fmt::format(":{}", line);
    if (column > 0) out += fmt::format(":{}", column);
  }
  out += ": ";
  if (!key.empty()) out += fmt::format("key '{}': ", key);
  out += detail;
  return out;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, int column, std::string key,
                         std::string detail)
    : ConfigError(file, line, column, key, detail,
                  format_message(file, line, column, key, detail)) {}

ConfigError::ConfigError(std::string file, int line, int column, std::string key,
                         std::string detail, std::string full_message)
    : std::runtime_error(full_message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      detail_(std::move(detail)) {}

namespace detail {

ConfigError make_error(const Location& where, std::string key, std::string detail) {
  return ConfigError(where.file, where.line, where.column, std::move(key), std::move(detail));
}

namespace {

bool starts_with_at_boundary(std::string_view path, std::string_view prefix) {
  if (path.size() <= prefix.size() || path.substr(0, prefix.size()) != prefix) return false;
  const char next = path[prefix.size()];
  return next == '.' || next == '[';
}

Location from_mark(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

}  // namespace

bool DocumentState::from_command_line(std::string_view path) const {
  if (created_by_override.count(path) != 0) return true;
  return std::any_of(override_keys.begin(), override_keys.end(), [&](const std::string& key) {
    return path == key || starts_with_at_boundary(path, key);
  });
}

Location DocumentState::locate(std::string_view path, const YAML::Mark& mark) const {
  if (from_command_line(path)) return {std::string(kCommandLine), 0, 0};
  return from_mark(source_name, mark);
}

std::string join_path(std::string_view prefix, std::string_view key) {
  if (prefix.empty()) return std::string(key);
  return fmt::format("{}.{}", prefix, key);
}

std::string index_path(std::string_view prefix, std::size_t index) {
  return fmt::format("{}[{}]", prefix, index);
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      break;
  }
  std::string text = node.Scalar();
  constexpr std::size_t kShown = 40;
  if (text.size() > kShown) text = text.substr(0, kShown) + "...";
  if (node.Tag() == "?") return fmt::format("'{}'", text);
  if (node.Tag() == "!") return fmt::format("the quoted string '{}'", text);
  return fmt::format("'{}' tagged {}", text, node.Tag());
}

// Optimal string alignment distance: insertions, deletions, substitutions and transpositions of
// neighbours ("prot" -> "port") each count one.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t width = b.size() + 1;
  std::vector<std::size_t> d((a.size() + 1) * width);
  const auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * width + j]; };
  for (std::size_t i = 0; i <= a.size(); ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= b.size(); ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
      }
    }
  }
  return at(a.size(), b.size());
}

bool close_enough(std::string_view typed, std::string_view wanted) {
  // One slip per four characters (at least one, at most three), and less than half the word:
  // catches typos, not other short names.
  const std::size_t allowed = std::clamp<std::size_t>(wanted.size() / 4, 1, 3);
  const std::size_t distance = edit_distance(typed, wanted);
  return distance <= allowed && 2 * distance < std::min(typed.size(), wanted.size());
}

namespace {

// yaml-cpp expands aliases by sharing nodes, so a small text can describe a huge (or cyclic) tree.
constexpr std::size_t kMaxNodes = 1'000'000;

using Locator = std::function<Location(const std::string& path, const YAML::Mark& mark)>;

void validate_node(const YAML::Node& node, const std::string& path, int depth,
                   const Locator& locate, std::size_t& visited) {
  if (++visited > kMaxNodes) {
    throw make_error(
        locate(path, node.Mark()), path,
        fmt::format("the document expands to more than {} nodes (aliases?)", kMaxNodes));
  }
  if (depth > kMaxDepth) {
    throw make_error(locate(path, node.Mark()), path,
                     fmt::format("nested deeper than {} levels (a recursive alias?)", kMaxDepth));
  }
  if (node.IsMap()) {
    std::map<std::string, int, std::less<>> seen;  // key -> line (1-based)
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;  // a copy: `it->` yields a temporary
      if (!key.IsScalar()) {
        throw make_error(locate(path, key.Mark()), path,
                         fmt::format("a key must be a plain name, got {}", describe(key)));
      }
      const std::string& name = key.Scalar();
      const std::string child = join_path(path, name);
      if (name.empty() || name.find_first_of(".[]=") != std::string::npos) {
        throw make_error(locate(child, key.Mark()), child,
                         "a key must be a non-empty name without '.', '[', ']' or '=' (the dotted "
                         "override syntax could not address it)");
      }
      const int line = locate(child, key.Mark()).line;
      if (const auto first = seen.find(name); first != seen.end()) {
        throw make_error(locate(child, key.Mark()), child,
                         first->second > 0 ? fmt::format("duplicate key (first written on line {})",
                                                         first->second)
                                           : std::string("duplicate key"));
      }
      seen.emplace(name, line);
      validate_node(it->second, child, depth + 1, locate, visited);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      validate_node(node[i], index_path(path, i), depth + 1, locate, visited);
    }
  }
}

}  // namespace

void validate_tree(const YAML::Node& node, const std::string& path, int depth,
                   const DocumentState& doc) {
  std::size_t visited = 0;
  validate_node(
      node, path, depth,
      [&doc](const std::string& p, const YAML::Mark& m) { return doc.locate(p, m); }, visited);
}

Entry find_entry(const SectionNode& section, std::string_view key) {
  Entry entry;
  entry.path = join_path(section.path, key);
  if (!section.node.IsMap()) return entry;
  for (auto it = section.node.begin(); it != section.node.end(); ++it) {
    if (it->first.Scalar() == key) {
      entry.present = true;
      entry.key_node.reset(it->first);
      entry.value.reset(it->second);
      break;
    }
  }
  return entry;
}

namespace {

// Where errors about an entry's value go: a scalar's own position, else the key's line.
YAML::Mark value_mark(const Entry& entry) {
  if (entry.value.IsScalar() && !entry.value.Mark().is_null()) return entry.value.Mark();
  return entry.key_node.Mark();
}

}  // namespace

}  // namespace detail

using detail::Entry;

// ---------------------------------------------------------------------------------------------
// Section

Section::Section(std::shared_ptr<detail::DocumentState> doc,
                 std::shared_ptr<const detail::SectionNode> node)
    : doc_(std::move(doc)), node_(std::move(node)) {}

Entry Section::lookup(std::string_view key) const {
  Entry entry = detail::find_entry(*node_, key);
  if (!entry.present || entry.value.IsNull()) doc_->requested_absent.insert(entry.path);
  return entry;
}

void Section::throw_missing(std::string_view key, const Entry& entry) const {
  if (entry.present) {
    throw detail::make_error(doc_->locate(entry.path, entry.key_node.Mark()), entry.path,
                             "required value missing (the key has no value)");
  }
  std::string detail_text = "required value missing";
  // A typo of this key is likely sitting in the same section, not yet read by anything.
  if (node_->node.IsMap()) {
    std::string best;
    std::size_t best_distance = 0;
    int best_line = 0;
    for (auto it = node_->node.begin(); it != node_->node.end(); ++it) {
      const std::string name = it->first.Scalar();
      const std::string path = detail::join_path(node_->path, name);
      if (doc_->used.count(path) != 0 || !detail::close_enough(name, key)) continue;
      const std::size_t distance = detail::edit_distance(name, key);
      if (best.empty() || distance < best_distance) {
        best = name;
        best_distance = distance;
        best_line = doc_->locate(path, it->first.Mark()).line;
      }
    }
    if (!best.empty()) {
      detail_text += best_line > 0 ? fmt::format(" (is '{}' on line {} a typo?)", best, best_line)
                                   : fmt::format(" (is '{}' a typo?)", best);
    }
  }
  throw detail::make_error(doc_->locate(node_->path, node_->mark), entry.path, detail_text);
}

Section Section::section(std::string_view key) const {
  const Entry entry = lookup(key);
  if (!entry.present) throw_missing(key, entry);
  if (!entry.value.IsNull() && !entry.value.IsMap()) {
    throw detail::make_error(doc_->locate(entry.path, detail::value_mark(entry)), entry.path,
                             fmt::format("expected a section (a mapping of keys), got {}",
                                         detail::describe(entry.value)));
  }
  doc_->mark_used(entry.path, true);
  auto node = std::make_shared<detail::SectionNode>();
  node->node.reset(entry.value);
  node->path = entry.path;
  node->mark = entry.key_node.Mark();
  return Section(doc_, std::move(node));
}

std::optional<Section> Section::optional_section(std::string_view key) const {
  if (!detail::find_entry(*node_, key).present) {
    doc_->requested_absent.insert(key_path(key));
    return std::nullopt;
  }
  return section(key);
}

std::vector<Section> Section::section_list(std::string_view key) const {
  const Entry entry = lookup(key);
  if (!entry.present) throw_missing(key, entry);
  doc_->mark_used(entry.path, true);
  std::vector<Section> out;
  if (entry.value.IsNull()) return out;
  if (!entry.value.IsSequence()) {
    throw detail::make_error(
        doc_->locate(entry.path, detail::value_mark(entry)), entry.path,
        fmt::format("expected a list of sections, got {}", detail::describe(entry.value)));
  }
  for (std::size_t i = 0; i < entry.value.size(); ++i) {
    const YAML::Node element = entry.value[i];
    const std::string path = detail::index_path(entry.path, i);
    if (!element.IsMap()) {
      const YAML::Mark mark = element.Mark().is_null() ? entry.key_node.Mark() : element.Mark();
      throw detail::make_error(
          doc_->locate(path, mark), path,
          fmt::format("expected a section (a mapping of keys), got {}", detail::describe(element)));
    }
    doc_->mark_used(path, true);
    auto node = std::make_shared<detail::SectionNode>();
    node->node.reset(element);
    node->path = path;
    node->mark = element.Mark();
    out.push_back(Section(doc_, std::move(node)));
  }
  return out;
}

bool Section::has(std::string_view key) const {
  const Entry entry = detail::find_entry(*node_, key);
  return entry.present && !entry.value.IsNull();
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (!node_->node.IsMap()) return out;
  for (auto it = node_->node.begin(); it != node_->node.end(); ++it) {
    out.push_back(it->first.Scalar());
  }
  return out;
}

const std::string& Section::path() const { return node_->path; }

std::string Section::key_path(std::string_view key) const {
  return detail::join_path(node_->path, key);
}

const std::string& Section::source_name() const { return doc_->source_name; }

ConfigError Section::error(std::string_view key, std::string_view detail_text) const {
  const Entry entry = detail::find_entry(*node_, key);
  if (!entry.present) {
    return detail::make_error(doc_->locate(node_->path, node_->mark), entry.path,
                              std::string(detail_text));
  }
  return detail::make_error(doc_->locate(entry.path, detail::value_mark(entry)), entry.path,
                            std::string(detail_text));
}

ConfigError Section::error(std::string_view detail_text) const {
  return detail::make_error(doc_->locate(node_->path, node_->mark), node_->path,
                            std::string(detail_text));
}

ConfigError Section::error_at_element(std::string_view key, std::size_t index,
                                      std::string_view detail_text) const {
  const Entry entry = detail::find_entry(*node_, key);
  if (!entry.present || !entry.value.IsSequence() || index >= entry.value.size()) {
    return error(key, detail_text);
  }
  const YAML::Node element = entry.value[index];
  const std::string path = detail::index_path(entry.path, index);
  const YAML::Mark mark = element.Mark().is_null() ? entry.key_node.Mark() : element.Mark();
  return detail::make_error(doc_->locate(path, mark), path, std::string(detail_text));
}

std::string Section::required_choice(std::string_view key,
                                     std::initializer_list<std::string_view> choices) const {
  std::string value = required<std::string>(key);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    throw error(key, fmt::format("expected one of {}; got '{}'", fmt::join(choices, ", "), value));
  }
  return value;
}

std::string Section::get_choice(std::string_view key, std::string_view default_value,
                                std::initializer_list<std::string_view> choices) const {
  if (!has(key)) {
    (void)optional<std::string>(key);  // bookkeeping: asked for, and a null value is used
    return std::string(default_value);
  }
  return required_choice(key, choices);
}

std::optional<std::filesystem::path> Section::optional_path(std::string_view key) const {
  const auto text = optional<std::string>(key);
  if (!text) return std::nullopt;
  if (text->empty()) throw error(key, "expected a path, got an empty string");
  std::filesystem::path path(*text);
  // Relative to the file that says it; from the command line, relative to where the user is.
  if (path.is_relative() && !doc_->from_command_line(key_path(key))) path = doc_->base_dir / path;
  return path;
}

std::filesystem::path Section::required_path(std::string_view key) const {
  if (!has(key)) throw_missing(key, lookup(key));
  return *optional_path(key);
}

// ---------------------------------------------------------------------------------------------
// ConfigDocument

namespace {

// Counts the documents of a stream without building them.
class DocumentCounter final : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The one YAML document in `text` (null if there is none). For a syntax error or more than one
// document, calls `fail(mark, is_syntax_error, detail)`, which throws.
//
// yaml-cpp 0.7's LoadAll() never returns on some invalid input (a stray ',' where a node should
// start: jbeder/yaml-cpp#1319, fixed upstream in 2024), and Load() then quietly returns the part
// before it. So the documents are counted first, and a "document" that starts where the previous
// one did (the parser made no progress) is reported as the syntax error it is.
template <class Fail>
YAML::Node load_one_document(std::string_view text, const Fail& fail) {
  const std::string input(text);
  try {
    std::istringstream stream(input);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    while (counter.starts.size() < 3 && parser.HandleNextDocument(counter)) {
      const auto& starts = counter.starts;
      if (starts.size() >= 2 && starts[starts.size() - 1].pos == starts[starts.size() - 2].pos) {
        const YAML::Mark& at = starts.back();
        const auto pos = static_cast<std::size_t>(at.pos);
        fail(at, true,
             pos < input.size() ? fmt::format("unexpected '{}'", input[pos]) : std::string());
      }
    }
    if (counter.starts.size() > 1) {
      fail(counter.starts[1], false,
           "holds more than one YAML document ('---'); a config holds one");
    }
    return YAML::Load(input);
  } catch (const YAML::Exception& e) {
    fail(e.mark, true, e.msg);
  }
  return YAML::Node();  // not reached: fail() throws
}

std::shared_ptr<detail::DocumentState> parse_document(std::string_view text,
                                                      std::string source_name,
                                                      std::filesystem::path base_dir) {
  auto state = std::make_shared<detail::DocumentState>();
  state->source_name = std::move(source_name);
  state->base_dir = std::move(base_dir);
  const YAML::Node document =
      load_one_document(text, [&](const YAML::Mark& mark, bool syntax, const std::string& what) {
        throw detail::make_error(detail::from_mark(state->source_name, mark), "",
                                 syntax ? fmt::format("YAML syntax error: {}", what) : what);
      });
  if (document.IsNull()) {
    state->root.reset(YAML::Node(YAML::NodeType::Map));
  } else if (!document.IsMap()) {
    throw detail::make_error(
        detail::from_mark(state->source_name, document.Mark()), "",
        fmt::format("the top level must be a mapping of keys, got {}", detail::describe(document)));
  } else {
    state->root.reset(document);
  }
  detail::validate_tree(state->root, "", 0, *state);
  return state;
}

}  // namespace

ConfigDocument::ConfigDocument(std::string source_name)
    : state_(std::make_shared<detail::DocumentState>()) {
  state_->root.reset(YAML::Node(YAML::NodeType::Map));
  state_->source_name = std::move(source_name);
}

ConfigDocument::ConfigDocument(ConfigDocument&&) noexcept = default;
ConfigDocument& ConfigDocument::operator=(ConfigDocument&&) noexcept = default;
ConfigDocument::~ConfigDocument() = default;

ConfigDocument ConfigDocument::from_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw ConfigError(name, 0, 0, "", "config file not found");
  }
  if (std::filesystem::is_directory(status)) {
    throw ConfigError(name, 0, 0, "", "is a directory, not a config file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(name, 0, 0, "",
                      fmt::format("config file cannot be opened: {}", std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw ConfigError(name, 0, 0, "",
                      fmt::format("config file cannot be read: {}", std::strerror(errno)));
  }
  ConfigDocument doc;
  doc.state_ = parse_document(text.str(), name, path.parent_path());
  return doc;
}

ConfigDocument ConfigDocument::from_string(std::string_view yaml_text, std::string source_name,
                                           std::filesystem::path base_dir) {
  ConfigDocument doc;
  doc.state_ = parse_document(yaml_text, std::move(source_name), std::move(base_dir));
  return doc;
}

Section ConfigDocument::root() const {
  auto node = std::make_shared<detail::SectionNode>();
  node->node.reset(state_->root);
  state_->used[""] = true;
  return Section(state_, std::move(node));
}

const std::string& ConfigDocument::source_name() const { return state_->source_name; }
const std::filesystem::path& ConfigDocument::base_dir() const { return state_->base_dir; }

namespace {

[[noreturn]] void throw_command_line(std::string_view key, std::string detail) {
  throw ConfigError(std::string(kCommandLine), 0, 0, std::string(key), std::move(detail));
}

// "a.b.c" -> {"a", "b", "c"}; every part a non-empty name without '[', ']', '=' or spaces.
std::vector<std::string> split_dotted_key(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string_view part =
        key.substr(start, dot == std::string_view::npos ? key.size() - start : dot - start);
    if (part.empty() || part.find_first_of("[]= \t") != std::string_view::npos) {
      throw_command_line(key,
                         "not a dotted key (names separated by '.', like "
                         "transport.max_queue_frames)");
    }
    parts.emplace_back(part);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

}  // namespace

void ConfigDocument::apply_override(std::string_view dotted_key, std::string_view value) {
  const std::vector<std::string> parts = split_dotted_key(dotted_key);
  const std::string key(dotted_key);
  const YAML::Node parsed =
      load_one_document(value, [&](const YAML::Mark&, bool, const std::string& what) {
        throw_command_line(key, fmt::format("value '{}' is not valid YAML ({}); quote it to pass "
                                            "a string",
                                            value, what));
      });
  {
    std::size_t visited = 0;
    const auto command_line = [](const std::string&, const YAML::Mark&) {
      return detail::Location{std::string(kCommandLine), 0, 0};
    };
    detail::validate_node(parsed, key, 0, command_line, visited);
  }

  // Walk down, creating the sections the key needs. (An alias shares its node: overriding inside
  // an aliased mapping changes every alias of it, as editing the file would.)
  YAML::Node current;
  current.reset(state_->root);
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path = detail::join_path(path, parts[i]);
    const YAML::Node existing = static_cast<const YAML::Node&>(current)[parts[i]];
    if (!existing.IsDefined() || existing.IsNull()) {
      if (existing.IsDefined()) current.remove(parts[i]);
      current[parts[i]] = YAML::Node(YAML::NodeType::Map);
      state_->created_by_override.insert(path);
    } else if (!existing.IsMap()) {
      const auto where = state_->locate(path, existing.Mark());
      const std::string place = where.line > 0 ? fmt::format(" ({}:{})", where.file, where.line)
                                               : fmt::format(" ({})", where.file);
      throw_command_line(
          key, fmt::format("'{}' is {}{}, not a section", path, detail::describe(existing), place));
    }
    YAML::Node child = current[parts[i]];
    current.reset(child);
  }
  // Remove first so the key gets a node of its own (assigning would write through an alias).
  if (static_cast<const YAML::Node&>(current)[parts.back()].IsDefined()) {
    current.remove(parts.back());
  }
  current[parts.back()] = parsed;
  state_->override_keys.push_back(key);
}

void ConfigDocument::apply_overrides(const std::vector<Override>& overrides) {
  for (const auto& o : overrides) apply_override(o.key, o.value);
}

namespace {

struct Unknown {
  std::string path;
  YAML::Mark mark;
};

void collect_unknown(const detail::DocumentState& doc, const YAML::Node& node,
                     const std::string& path, std::vector<Unknown>& out) {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string child = detail::join_path(path, it->first.Scalar());
      const auto used = doc.used.find(child);
      if (used == doc.used.end()) {
        out.push_back({child, it->first.Mark()});
      } else if (used->second) {
        collect_unknown(doc, it->second, child, out);
      }
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string child = detail::index_path(path, i);
      const auto used = doc.used.find(child);
      if (used != doc.used.end() && used->second) collect_unknown(doc, node[i], child, out);
    }
  }
}

// For a key that exists only because an override created it, the key the user typed.
std::string reported_path(const detail::DocumentState& doc, const std::string& path) {
  for (const auto& key : doc.override_keys) {
    if (key == path || detail::starts_with_at_boundary(key, path)) return key;
  }
  return path;
}

std::vector<Unknown> find_unknown(const detail::DocumentState& doc) {
  std::vector<Unknown> out;
  collect_unknown(doc, doc.root, "", out);
  return out;
}

}  // namespace

std::vector<std::string> ConfigDocument::unknown_keys() const {
  std::vector<std::string> out;
  for (const auto& u : find_unknown(*state_)) {
    out.push_back(state_->from_command_line(u.path) ? reported_path(*state_, u.path) : u.path);
  }
  return out;
}

void ConfigDocument::check_all_keys_used() const {
  const auto unknown = find_unknown(*state_);
  if (unknown.empty()) return;
  std::vector<ConfigError> errors;
  for (const auto& u : unknown) {
    const bool command_line = state_->from_command_line(u.path);
    const std::string path = command_line ? reported_path(*state_, u.path) : u.path;
    std::string detail_text = "unknown key (this program does not read it)";
    // A close match among the keys the program asked for and did not find: a typo.
    const auto dot = path.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : path.substr(0, dot);
    const std::string name = dot == std::string::npos ? path : path.substr(dot + 1);
    std::string best;
    std::size_t best_distance = 0;
    for (const auto& wanted : state_->requested_absent) {
      const auto wdot = wanted.rfind('.');
      const std::string wparent = wdot == std::string::npos ? "" : wanted.substr(0, wdot);
      const std::string wname = wdot == std::string::npos ? wanted : wanted.substr(wdot + 1);
      if (wparent != parent || !detail::close_enough(name, wname)) continue;
      const std::size_t distance = detail::edit_distance(name, wname);
      if (best.empty() || distance < best_distance) {
        best = wname;
        best_distance = distance;
      }
    }
    if (!best.empty()) detail_text += fmt::format("; did you mean '{}'?", best);
    errors.push_back(detail::make_error(state_->locate(u.path, u.mark), path, detail_text));
  }
  std::string all;
  for (const auto& e : errors) {
    if (!all.empty()) all += '\n';
    all += e.what();
  }
  const ConfigError& first = errors.front();
  throw ConfigError(first.file(), first.line(), first.column(), first.key(), first.detail(), all);
}

ConfigDocument load_config_file(const std::filesystem::path& path) {
  return ConfigDocument::from_file(path);
}

ConfigDocument load_config_string(std::string_view yaml_text, std::string source_name) {
  return ConfigDocument::from_string(yaml_text, std::move(source_name));
}

}  // namespace sigtrack::config
