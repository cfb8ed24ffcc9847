// Strict conversion of YAML scalars to the configuration value types, and the Section readers.
// The YAML 1.2 core schema decides what a number or a boolean looks like; yaml-cpp's own as<T>()
// is laxer (it takes yes/no, "inf", and streams numbers), so the checks are ours.

#include <fmt/format.h>

#include <charconv>
#include <limits>
#include <utility>

#include "document_state.hpp"
#include "sigtrack/config/config.hpp"

namespace sigtrack::config {

namespace {

using detail::DocumentState;
using detail::Entry;

// The YAML value being converted, with what is needed to place an error.
struct ValueRef {
  const DocumentState& doc;
  YAML::Node node;
  std::string path;
  YAML::Mark fallback_mark;  // the key's position, for values without a useful one

  [[noreturn]] void fail(std::string detail_text) const {
    const YAML::Mark mark = node.IsScalar() && !node.Mark().is_null() ? node.Mark() : fallback_mark;
    throw detail::make_error(doc.locate(path, mark), path, std::move(detail_text));
  }
};

bool is_plain_or_tagged(const YAML::Node& node, std::string_view core_tag) {
  return node.Tag() == "?" || node.Tag() == core_tag;
}

template <class T>
constexpr std::string_view kind_name() {
  if constexpr (std::is_same_v<T, bool>) {
    return "true or false";
  } else if constexpr (std::is_same_v<T, double>) {
    return "a number";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return "a string";
  } else if constexpr (std::is_unsigned_v<T>) {
    return "a non-negative integer";
  } else {
    return "an integer";
  }
}

// The same, for "a list of ...".
template <class T>
constexpr std::string_view plural_kind_name() {
  if constexpr (std::is_same_v<T, bool>) {
    return "booleans (true or false)";
  } else if constexpr (std::is_same_v<T, double>) {
    return "numbers";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return "strings";
  } else if constexpr (std::is_unsigned_v<T>) {
    return "non-negative integers";
  } else {
    return "integers";
  }
}

enum class IntParse { kOk, kNotInteger, kOverflow };

// [-+]?[0-9]+ | 0x[0-9a-fA-F]+ | 0o[0-7]+  (YAML 1.2 core schema)
IntParse parse_integer(std::string_view text, bool& negative, std::uint64_t& magnitude) {
  negative = false;
  std::size_t i = 0;
  int base = 10;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
    negative = text[i] == '-';
    ++i;
  } else if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'o')) {
    base = text[1] == 'x' ? 16 : 8;
    i = 2;
  }
  const char* first = text.data() + i;
  const char* last = text.data() + text.size();
  if (first == last) return IntParse::kNotInteger;
  if (*first == '+' || *first == '-') return IntParse::kNotInteger;  // from_chars takes neither
  const auto [ptr, ec] = std::from_chars(first, last, magnitude, base);
  if (ptr != last) return IntParse::kNotInteger;
  if (ec == std::errc::result_out_of_range) return IntParse::kOverflow;
  if (ec != std::errc()) return IntParse::kNotInteger;
  return IntParse::kOk;
}

// [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?
bool is_yaml_float(std::string_view text) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t start = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
    return i - start;
  };
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  std::size_t mantissa = digits();
  if (i < text.size() && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    if (digits() == 0) return false;
  }
  return i == text.size();
}

template <class T>
T to_integer(const ValueRef& v) {
  const std::string& text = v.node.Scalar();
  if (!is_plain_or_tagged(v.node, "tag:yaml.org,2002:int")) {
    v.fail(fmt::format("expected {}, got {}", kind_name<T>(), detail::describe(v.node)));
  }
  bool negative = false;
  std::uint64_t magnitude = 0;
  const IntParse parsed = parse_integer(text, negative, magnitude);
  const auto out_of_range = [&] {
    v.fail(fmt::format("expected an integer in [{}, {}], got '{}'", std::numeric_limits<T>::min(),
                       std::numeric_limits<T>::max(), text));
  };
  if (parsed == IntParse::kNotInteger) {
    v.fail(fmt::format("expected {}, got {}", kind_name<T>(), detail::describe(v.node)));
  }
  if (negative && magnitude != 0 && std::is_unsigned_v<T>) {
    v.fail(fmt::format("expected {}, got '{}'", kind_name<T>(), text));
  }
  if (parsed == IntParse::kOverflow) out_of_range();
  if (!negative) {
    if (!std::in_range<T>(magnitude)) out_of_range();
    return static_cast<T>(magnitude);
  }
  constexpr std::uint64_t kMaxNegativeMagnitude =
      static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) + 1;
  if (magnitude > kMaxNegativeMagnitude) out_of_range();
  const std::int64_t value = magnitude == kMaxNegativeMagnitude
                                 ? std::numeric_limits<std::int64_t>::min()
                                 : -static_cast<std::int64_t>(magnitude);
  if (!std::in_range<T>(value)) out_of_range();
  return static_cast<T>(value);
}

double to_double(const ValueRef& v) {
  const std::string& text = v.node.Scalar();
  if (!is_plain_or_tagged(v.node, "tag:yaml.org,2002:float")) {
    v.fail(fmt::format("expected a number, got {}", detail::describe(v.node)));
  }
  std::string_view t = text;
  const bool negative = !t.empty() && t.front() == '-';
  if (!t.empty() && (t.front() == '-' || t.front() == '+')) t.remove_prefix(1);
  if (t == ".inf" || t == ".Inf" || t == ".INF") {
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (t == ".nan" || t == ".NaN" || t == ".NAN") {
    v.fail(fmt::format("expected a number, got '{}' (NaN is not a setting)", text));
  }
  if (!is_yaml_float(text)) {
    v.fail(fmt::format("expected a number, got {}", detail::describe(v.node)));
  }
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec == std::errc::result_out_of_range || ptr != t.data() + t.size()) {
    v.fail(fmt::format("expected a number within double precision's range, got '{}'", text));
  }
  return negative ? -value : value;
}

bool to_bool(const ValueRef& v) {
  const std::string& text = v.node.Scalar();
  if (is_plain_or_tagged(v.node, "tag:yaml.org,2002:bool")) {
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  v.fail(fmt::format("expected true or false, got {}", detail::describe(v.node)));
}

template <class T>
T convert(const ValueRef& v);

template <class T>
T convert_scalar(const ValueRef& v) {
  if (v.node.IsNull() || !v.node.IsScalar()) {
    v.fail(fmt::format("expected {}, got {}", kind_name<T>(), detail::describe(v.node)));
  }
  if constexpr (std::is_same_v<T, std::string>) {
    return v.node.Scalar();
  } else if constexpr (std::is_same_v<T, bool>) {
    return to_bool(v);
  } else if constexpr (std::is_same_v<T, double>) {
    return to_double(v);
  } else {
    return to_integer<T>(v);
  }
}

template <class T>
T convert(const ValueRef& v) {
  if constexpr (IsConfigList<T>::value) {
    using Element = typename T::value_type;
    if (!v.node.IsSequence()) {
      std::string hint;
      if (v.node.IsScalar()) hint = fmt::format(" (write [{}] for a list of one)", v.node.Scalar());
      v.fail(fmt::format("expected a list of {}, got {}{}", plural_kind_name<Element>(),
                         detail::describe(v.node), hint));
    }
    T out;
    out.reserve(v.node.size());
    for (std::size_t i = 0; i < v.node.size(); ++i) {
      const YAML::Node element = v.node[i];
      const YAML::Mark mark = element.Mark().is_null() ? v.fallback_mark : element.Mark();
      out.push_back(
          convert_scalar<Element>(ValueRef{v.doc, element, detail::index_path(v.path, i), mark}));
    }
    return out;
  } else {
    return convert_scalar<T>(v);
  }
}

template <class T>
T convert_entry(const DocumentState& doc, const Entry& entry) {
  return convert<T>(ValueRef{doc, entry.value, entry.path, entry.key_node.Mark()});
}

}  // namespace

template <ConfigValue T>
T Section::required(std::string_view key) const {
  const Entry entry = lookup(key);
  if (!entry.present || entry.value.IsNull()) throw_missing(key, entry);
  doc_->mark_used(entry.path, false);
  return convert_entry<T>(*doc_, entry);
}

template <ConfigValue T>
T Section::get(std::string_view key, const T& default_value) const {
  const Entry entry = lookup(key);
  if (entry.present) doc_->mark_used(entry.path, false);
  if (!entry.present || entry.value.IsNull()) return default_value;
  return convert_entry<T>(*doc_, entry);
}

template <ConfigValue T>
std::optional<T> Section::optional(std::string_view key) const {
  const Entry entry = lookup(key);
  if (entry.present) doc_->mark_used(entry.path, false);
  if (!entry.present || entry.value.IsNull()) return std::nullopt;
  return convert_entry<T>(*doc_, entry);
}

template <ConfigNumber T>
T Section::required_in_range(std::string_view key, T min, T max) const {
  const T value = required<T>(key);
  if (value < min || value > max) {
    throw error(key, fmt::format("expected a value in [{}, {}], got {}", min, max,
                                 detail::find_entry(*node_, key).value.Scalar()));
  }
  return value;
}

template <ConfigNumber T>
T Section::get_in_range(std::string_view key, T default_value, T min, T max) const {
  if (!has(key)) return get<T>(key, default_value);
  return required_in_range<T>(key, min, max);
}

#define SIGTRACK_CONFIG_VALUE(T)                                                                \
  template T Section::required<T>(std::string_view) const;                                      \
  template T Section::get<T>(std::string_view, const T&) const;                                 \
  template std::optional<T> Section::optional<T>(std::string_view) const;                       \
  template std::vector<T> Section::required<std::vector<T>>(std::string_view) const;            \
  template std::vector<T> Section::get<std::vector<T>>(std::string_view, const std::vector<T>&) \
      const;                                                                                    \
  template std::optional<std::vector<T>> Section::optional<std::vector<T>>(std::string_view) const;

#define SIGTRACK_CONFIG_NUMBER(T)                                         \
  SIGTRACK_CONFIG_VALUE(T)                                                \
  template T Section::required_in_range<T>(std::string_view, T, T) const; \
  template T Section::get_in_range<T>(std::string_view, T, T, T) const;

SIGTRACK_CONFIG_VALUE(bool)
SIGTRACK_CONFIG_VALUE(std::string)
SIGTRACK_CONFIG_NUMBER(int)
SIGTRACK_CONFIG_NUMBER(std::int64_t)
SIGTRACK_CONFIG_NUMBER(std::uint32_t)
SIGTRACK_CONFIG_NUMBER(std::uint64_t)
SIGTRACK_CONFIG_NUMBER(double)

#undef SIGTRACK_CONFIG_NUMBER
#undef SIGTRACK_CONFIG_VALUE

}  // namespace sigtrack::config
