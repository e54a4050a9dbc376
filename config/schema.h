// Strict, self-documenting YAML records: the one config convention of mien.
//
// A config kind is a plain struct with its defaults in code and a describe() member that
// names each key once. The same describe() drives three things:
//   * load:  strict reading. An unknown key, a wrong type, a value out of range or a missing
//            required key throws InputError with `file:line:column` and the key's full path;
//            keys absent from the file keep their in-code defaults.
//   * dump:  `--dump-default-config` writes the record as YAML, every key preceded by its doc.
//   * docs:  the per-item documentation of lists of records, printed once above the items.
//
//   struct Decay {
//     double half_life = 2.5;  // seconds
//     void describe(config::Schema& s) {
//       s.field("half_life", half_life, "Seconds for an intensity to halve.", {.min = 0.0});
//     }
//   };
//   auto decay = config::load<Decay>("decay.yaml");
//
// Supported value types: bool, integers, floating point, std::string, records, std::optional<T>,
// std::vector<T> and config::OrderedMap<T> (a mapping whose key order is kept), nested freely.
//
// Parsing is yaml-cpp's (comments, anchors and flow style all work); this layer adds the checks.
#pragma once

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <concepts>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "config/error.h"

namespace mien::config {

// Where a record was read from, for checks that span records (a reference to an unknown scene,
// a duplicate name ...). Line and column are 1-based; line 0 means "not loaded from a file".
struct Place {
  std::string file;
  int line = 0;
  int column = 0;
  // "file:line:column: message" (or just the message when the place is unknown).
  std::string text(std::string_view message) const;
};

// A mapping that keeps the file's key order (emotion dimensions, viseme tables ...).
template <class T>
using OrderedMap = std::vector<std::pair<std::string, T>>;

// Constraints on one field. Bounds are inclusive and apply to numbers; choices apply to strings.
struct FieldOptions {
  std::optional<double> min;
  std::optional<double> max;
  std::span<const std::string_view> choices;
  bool required = false;  // the key must be present in the file
};

class Schema;

template <class T>
concept Record = requires(T& value, Schema& schema) {
  value.describe(schema);
};

namespace detail {
template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};
template <class T>
struct IsOrderedMap : std::false_type {};
template <class T>
struct IsOrderedMap<std::vector<std::pair<std::string, T>>> : std::true_type {};

template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::same_as<T, std::string>;

// Written on one line in dumps: scalars and sequences of scalars.
template <class T>
struct IsInline : std::bool_constant<Scalar<T>> {};
template <class T, class A>
struct IsInline<std::vector<T, A>> : std::bool_constant<Scalar<T>> {};

// Text output for dump mode.
struct Writer {
  std::string text;
  bool dash_pending = false;  // the next line starts a sequence item ("- ")
  bool comments = true;       // false inside sequence items, whose docs were printed once
  void line(int indent, std::string_view content);
  void comment(int indent, std::string_view doc);
};

std::string scalarText(bool value);
std::string scalarText(const std::string& value);
std::string scalarText(double value);
std::string scalarText(long long value);
std::string scalarText(unsigned long long value);
// A mapping key as written in dumps: plain when it is an identifier, else double-quoted ("@L", "_:").
std::string keyText(const std::string& key);
}  // namespace detail

// The visitor handed to describe(). Construct it only through load/dump below.
class Schema {
 public:
  enum class Mode { kLoad, kDump, kDocs };

  Mode mode() const { return mode_; }
  bool loading() const { return mode_ == Mode::kLoad; }

  // Declares the key `key` of this record, bound to `value`. `doc` says what it means, in which unit.
  template <class T>
  void field(std::string_view key, T& value, std::string_view doc, const FieldOptions& options = {});

  // Rejects the record being loaded (no-op when not loading). For checks across several fields.
  void check(bool ok, std::string_view what, std::string_view expected, std::string_view got) const;

  // The full key path of this record ("" at the root), for messages.
  const std::string& path() const { return path_; }
  // Where this record starts in its file (load mode; an empty Place otherwise). Store it in the
  // record to word later cross-record errors with file:line:column:  `if (s.loading()) place = s.place();`
  Place place() const;

  // --- internals used by load()/dump() and the templates below ------------------------------
  Schema(Mode mode, const YAML::Node& node, std::string_view file, std::string path, detail::Writer* writer,
         int indent);
  // Load mode: throws for any key of the mapping that describe() did not declare.
  void rejectUnknownKeys() const;
  [[noreturn]] void fail(const YAML::Node& at, std::string_view what, std::string_view expected,
                         std::string_view got) const;
  std::string childPath(std::string_view key) const;
  static std::string describeNode(const YAML::Node& node);

 private:
  template <class T>
  void read(const YAML::Node& node, const std::string& path, T& value, const FieldOptions& options) const;
  template <class T>
  void write(std::string_view key, const T& value, int indent);
  template <class T>
  static constexpr bool kInline = detail::IsInline<T>::value;
  template <class T>
  std::string inlineText(const T& value) const;
  void readScalar(const YAML::Node& node, const std::string& path, bool& value) const;
  void readScalar(const YAML::Node& node, const std::string& path, std::string& value) const;
  void readNumber(const YAML::Node& node, const std::string& path, double& value, bool integral) const;
  void checkOptions(const YAML::Node& node, const std::string& path, double number,
                    const FieldOptions& options) const;
  void checkChoice(const YAML::Node& node, const std::string& path, const std::string& value,
                   const FieldOptions& options) const;
  static std::string optionsDoc(const FieldOptions& options);

  Mode mode_;
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::vector<std::string> declared_;
  detail::Writer* writer_;
  int indent_;
};

// Parses `text` (named `source` in messages) into a T that starts from its defaults.
template <Record T>
T loadText(std::string_view text, std::string_view source);

// Reads a YAML file. Throws InputError naming the file for an unreadable file or bad content.
template <Record T>
T load(const std::filesystem::path& file);

// Reads `node` (part of `file`, at key path `path`) into `value`, strictly.
template <Record T>
void loadNode(const YAML::Node& node, std::string_view file, std::string path, T& value);

// Writes `value` as commented YAML; `header` becomes the leading comment block.
template <Record T>
std::string dump(const T& value, std::string_view header);

// Parses YAML text, turning syntax errors into InputError with `source:line:column`. Also rejects,
// with their place: a NUL byte (yaml-cpp would end the text there), a second document, a repeated
// key, an alias inside its own anchor's node, and aliases that stand for more than 100,000 nodes
// in all (an "alias bomb": every reader walks the tree they make).
YAML::Node parseYaml(std::string_view text, std::string_view source);
// Reads a whole file; throws InputError "config::load(): cannot read file ..." when it cannot (no
// such file, a folder, no permission).
std::string readFile(const std::filesystem::path& file, std::string_view where);

// ------------------------------------------------------------------------------------------------
// Implementation of the templates.

template <class T>
void Schema::field(std::string_view key, T& value, std::string_view doc, const FieldOptions& options) {
  switch (mode_) {
    case Mode::kLoad: {
      declared_.emplace_back(key);
      const YAML::Node child = node_[std::string(key)];
      if (!child.IsDefined()) {
        if (options.required) {
          fail(node_, "missing key " + childPath(key), "a value for it", "nothing");
        }
        return;
      }
      read(child, childPath(key), value, options);
      return;
    }
    case Mode::kDump:
      writer_->comment(indent_, std::string(doc) + optionsDoc(options));
      write(key, value, indent_);
      return;
    case Mode::kDocs:
      writer_->comment(indent_, "  " + std::string(key) + ": " + std::string(doc) + optionsDoc(options));
      return;
  }
}

template <class T>
void Schema::read(const YAML::Node& node, const std::string& path, T& value,
                  const FieldOptions& options) const {
  if constexpr (std::same_as<T, bool> || std::same_as<T, std::string>) {
    readScalar(node, path, value);
    if constexpr (std::same_as<T, std::string>) checkChoice(node, path, value, options);
  } else if constexpr (std::is_arithmetic_v<T>) {
    double number = 0;
    readNumber(node, path, number, std::is_integral_v<T>);
    if constexpr (std::is_integral_v<T>) {
      using Limits = std::numeric_limits<T>;
      if (number < static_cast<double>(Limits::min()) || number > static_cast<double>(Limits::max())) {
        fail(node, path,
             "an integer in [" + std::to_string(Limits::min()) + ", " + std::to_string(Limits::max()) + "]",
             describeNode(node));
      }
    }
    checkOptions(node, path, number, options);
    value = static_cast<T>(number);
  } else if constexpr (detail::IsOptional<T>::value) {
    if (node.IsNull()) {
      value.reset();
      return;
    }
    typename T::value_type inner{};
    if (value) inner = *value;
    read(node, path, inner, options);
    value = std::move(inner);
  } else if constexpr (detail::IsOrderedMap<T>::value) {
    if (!node.IsMap()) fail(node, path, "a mapping", describeNode(node));
    T result;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) fail(entry.first, path, "keys that are names", describeNode(entry.first));
      const std::string key = entry.first.Scalar();
      for (const auto& [existing, unused] : result) {
        if (existing == key) fail(entry.first, path, "unique keys", "a second " + quote(key));
      }
      typename T::value_type::second_type item{};
      read(entry.second, path + "." + key, item, options);
      result.emplace_back(key, std::move(item));
    }
    value = std::move(result);
  } else if constexpr (detail::IsVector<T>::value) {
    if (!node.IsSequence()) fail(node, path, "a sequence", describeNode(node));
    T result;
    result.reserve(node.size());
    for (std::size_t i = 0; i < node.size(); ++i) {
      typename T::value_type item{};
      read(node[i], path + "[" + std::to_string(i) + "]", item, options);
      result.push_back(std::move(item));
    }
    value = std::move(result);
  } else if constexpr (Record<T>) {
    loadNode(node, file_, path, value);
  } else {
    static_assert(sizeof(T) == 0, "config::Schema: unsupported field type");
  }
}

template <class T>
std::string Schema::inlineText(const T& value) const {
  if constexpr (std::same_as<T, bool> || std::same_as<T, std::string>) {
    return detail::scalarText(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    return detail::scalarText(static_cast<double>(value));
  } else if constexpr (std::is_signed_v<T>) {
    return detail::scalarText(static_cast<long long>(value));
  } else if constexpr (std::is_arithmetic_v<T>) {
    return detail::scalarText(static_cast<unsigned long long>(value));
  } else {
    std::string text = "[";
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (i) text += ", ";
      text += inlineText(static_cast<typename T::value_type>(value[i]));
    }
    return text + "]";
  }
}

template <class T>
void Schema::write(std::string_view key, const T& value, int indent) {
  const std::string prefix = std::string(key) + ":";
  if constexpr (kInline<T>) {
    writer_->line(indent, prefix + " " + inlineText(value));
  } else if constexpr (detail::IsOptional<T>::value) {
    if (value) {
      write(key, *value, indent);
    } else {
      writer_->line(indent, prefix + " null");
    }
  } else if constexpr (detail::IsOrderedMap<T>::value) {
    if (value.empty()) return writer_->line(indent, prefix + " {}");
    writer_->line(indent, prefix);
    for (const auto& [name, item] : value) write(detail::keyText(name), item, indent + 2);
  } else if constexpr (detail::IsVector<T>::value) {
    using Item = typename T::value_type;
    if (value.empty()) return writer_->line(indent, prefix + " []");
    writer_->line(indent, prefix);
    if constexpr (Record<Item>) {
      // Item docs are printed once, above the items; the items follow without comments.
      writer_->comment(indent + 2, "Each item:");
      Item example{};
      Schema docs(Mode::kDocs, {}, file_, path_, writer_, indent + 2);
      example.describe(docs);
      const bool comments = writer_->comments;
      writer_->comments = false;
      for (const Item& item : value) {
        writer_->dash_pending = true;
        Item copy = item;
        Schema body(Mode::kDump, {}, file_, path_, writer_, indent + 4);
        copy.describe(body);
      }
      writer_->comments = comments;
    } else if constexpr (kInline<Item>) {
      for (const Item& item : value) writer_->line(indent + 2, "- " + inlineText(item));
    } else {
      static_assert(sizeof(Item) == 0, "config::Schema: unsupported sequence item type");
    }
  } else if constexpr (Record<T>) {
    writer_->line(indent, prefix);
    T copy = value;
    Schema sub(Mode::kDump, {}, file_, childPath(key), writer_, indent + 2);
    copy.describe(sub);
  } else {
    static_assert(sizeof(T) == 0, "config::Schema: unsupported field type");
  }
}

template <Record T>
void loadNode(const YAML::Node& node, std::string_view file, std::string path, T& value) {
  Schema schema(Schema::Mode::kLoad, node, file, std::move(path), nullptr, 0);
  if (!node.IsMap()) {
    if (node.IsNull()) return;  // an empty document or `key:` keeps every default
    schema.fail(node, schema.path().empty() ? "the document" : schema.path(), "a mapping",
                Schema::describeNode(node));
  }
  value.describe(schema);
  schema.rejectUnknownKeys();
}

template <Record T>
T loadText(std::string_view text, std::string_view source) {
  T value{};
  loadNode(parseYaml(text, source), source, "", value);
  return value;
}

template <Record T>
T load(const std::filesystem::path& file) {
  return loadText<T>(readFile(file, "config::load"), file.string());
}

template <Record T>
std::string dump(const T& value, std::string_view header) {
  detail::Writer writer;
  if (!header.empty()) writer.comment(0, header);
  T copy = value;
  Schema schema(Schema::Mode::kDump, {}, "", "", &writer, 0);
  copy.describe(schema);
  return writer.text;
}

}  // namespace mien::config
