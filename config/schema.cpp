#include "config/schema.h"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace mien::config {
namespace {

constexpr std::string_view kWhere = "config::load";

}  // namespace

namespace detail {

void Writer::line(int indent, std::string_view content) {
  if (dash_pending) {
    text.append(static_cast<std::size_t>(std::max(indent - 2, 0)), ' ').append("- ");
    dash_pending = false;
  } else {
    text.append(static_cast<std::size_t>(indent), ' ');
  }
  text.append(content).append("\n");
}

void Writer::comment(int indent, std::string_view doc) {
  if (!comments || doc.empty()) return;
  std::size_t start = 0;
  while (start <= doc.size()) {
    const std::size_t end = std::min(doc.find('\n', start), doc.size());
    text.append(static_cast<std::size_t>(indent), ' ').append("# ").append(doc.substr(start, end - start));
    text.append("\n");
    start = end + 1;
  }
}

std::string scalarText(bool value) {
  return value ? "true" : "false";
}

std::string scalarText(const std::string& value) {
  YAML::Emitter emitter;
  emitter << YAML::DoubleQuoted << value;
  return emitter.c_str();
}

std::string scalarText(double value) {
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  if (std::isnan(value)) return ".nan";
  return numberText(value);
}

std::string keyText(const std::string& key) {
  bool plain = !key.empty() && (std::isalpha(static_cast<unsigned char>(key[0])) || key[0] == '_');
  for (char c : key) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  return plain ? key : scalarText(key);
}

std::string scalarText(long long value) {
  return std::to_string(value);
}
std::string scalarText(unsigned long long value) {
  return std::to_string(value);
}

}  // namespace detail

Schema::Schema(Mode mode, const YAML::Node& node, std::string_view file, std::string path,
               detail::Writer* writer, int indent)
    : mode_(mode), node_(node), file_(file), path_(std::move(path)), writer_(writer), indent_(indent) {}

std::string Place::text(std::string_view message) const {
  if (line <= 0) return file.empty() ? std::string(message) : file + ": " + std::string(message);
  return placeText(file, line, column, message);
}

Place Schema::place() const {
  if (mode_ != Mode::kLoad) return {};
  const YAML::Mark mark = node_.Mark();
  if (mark.is_null()) return {file_, 0, 0};
  return {file_, mark.line + 1, mark.column + 1};
}

std::string Schema::childPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string Schema::describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a sequence";
  return quote(node.Scalar());
}

void Schema::fail(const YAML::Node& at, std::string_view what, std::string_view expected,
                  std::string_view got) const {
  const YAML::Mark mark = at.Mark();
  const std::string message = errorText(kWhere, what, expected, got);
  if (mark.is_null()) throw InputError(file_ + ": " + message);
  throw InputError(placeText(file_, mark.line + 1, mark.column + 1, message));
}

void Schema::check(bool ok, std::string_view what, std::string_view expected, std::string_view got) const {
  if (ok || mode_ != Mode::kLoad) return;
  fail(node_, path_.empty() ? std::string(what) : path_ + ": " + std::string(what), expected, got);
}

void Schema::rejectUnknownKeys() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (const std::string& declared : declared_) known = known || declared == key;
    if (known) continue;
    const std::string expected = declared_.empty() ? "no keys here" : "one of: " + joinNames(declared_);
    fail(entry.first, "unknown key " + childPath(key), expected, quote(key));
  }
}

void Schema::readScalar(const YAML::Node& node, const std::string& path, bool& value) const {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text == "true" || text == "yes" || text == "on") return void(value = true);
    if (text == "false" || text == "no" || text == "off") return void(value = false);
  }
  fail(node, path, "true or false", describeNode(node));
}

void Schema::readScalar(const YAML::Node& node, const std::string& path, std::string& value) const {
  if (!node.IsScalar()) fail(node, path, "a string", describeNode(node));
  value = node.Scalar();
}

void Schema::readNumber(const YAML::Node& node, const std::string& path, double& value, bool integral) const {
  const std::string_view expected = integral ? "an integer" : "a number";
  if (!node.IsScalar()) fail(node, path, expected, describeNode(node));
  const std::string& text = node.Scalar();
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  double number = 0;
  const auto result = std::from_chars(begin, end, number);
  const bool ok = result.ec == std::errc() && result.ptr == end && std::isfinite(number) &&
                  (!integral || std::floor(number) == number);
  if (!ok) fail(node, path, expected, describeNode(node));
  value = number;
}

std::string Schema::optionsDoc(const FieldOptions& options) {
  std::string text;
  if (options.min && options.max) {
    text = " Range: " + numberText(*options.min) + " to " + numberText(*options.max) + ".";
  } else if (options.min) {
    text = " At least " + numberText(*options.min) + ".";
  } else if (options.max) {
    text = " At most " + numberText(*options.max) + ".";
  }
  if (!options.choices.empty()) {
    text += " One of: " + joinNames(options.choices) + ".";
  }
  if (options.required) text += " Required.";
  return text;
}

void Schema::checkOptions(const YAML::Node& node, const std::string& path, double number,
                          const FieldOptions& options) const {
  const bool low = options.min && number < *options.min;
  const bool high = options.max && number > *options.max;
  if (!low && !high) return;
  std::string expected;
  if (options.min && options.max) {
    expected = "a value in [" + numberText(*options.min) + ", " + numberText(*options.max) + "]";
  } else if (options.min) {
    expected = "a value >= " + numberText(*options.min);
  } else {
    expected = "a value <= " + numberText(*options.max);
  }
  fail(node, path, expected, node.Scalar());
}

void Schema::checkChoice(const YAML::Node& node, const std::string& path, const std::string& value,
                         const FieldOptions& options) const {
  if (options.choices.empty()) return;
  for (std::string_view choice : options.choices) {
    if (choice == value) return;
  }
  fail(node, path, "one of " + joinNames(options.choices), quote(value));
}

namespace {

// Rejects a mapping that repeats a key (YAML 1.2 section 3.2.1.1: keys are unique; yaml-cpp keeps
// both and finds the first). Walks with its own stack, so that deep documents do not recurse.
void rejectDuplicateKeys(const YAML::Node& root, std::string_view source) {
  std::vector<std::pair<YAML::Node, std::string>> pending{{root, ""}};
  while (!pending.empty()) {
    const auto [node, path] = pending.back();
    pending.pop_back();
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i)
        pending.emplace_back(node[i], path + "[" + std::to_string(i) + "]");
    } else if (node.IsMap()) {
      std::map<std::string, YAML::Mark> seen;
      for (const auto& pair : node) {
        const std::string key = pair.first.IsScalar() ? pair.first.Scalar() : "";
        const std::string key_path = path.empty() ? key : path + "." + key;
        if (pair.first.IsScalar()) {
          const auto [first, inserted] = seen.emplace(key, pair.first.Mark());
          if (!inserted) {
            const YAML::Mark mark = pair.first.Mark();
            throw InputError(placeText(source, mark.line + 1, mark.column + 1,
                                       errorText(kWhere, path.empty() ? "the document" : path, "unique keys",
                                                 "a second " + quote(key) + " (the first at line " +
                                                     std::to_string(first->second.line + 1) + ")")));
          }
        }
        pending.emplace_back(pair.second, key_path);
      }
    }
  }
}

// Counts yaml-cpp's parse events and stops a parse that emits more than a text of its size can
// hold: yaml-cpp 0.7 loops forever on a ',' outside [ ] and { } (",", "- a\n,"), emitting one
// empty document after another from the same place. A document that starts where the one before
// it started is that loop, stopped there; the count bounds any other.
//
// Aliases: every reader after the parse walks the node tree, in which an alias is the whole node
// its anchor names. So an alias counts the events of its anchor's node (nine anchors of nine
// aliases each are 9^9 nodes from a few hundred bytes), and the aliases of a document may expand
// to at most kMaxAliasNodes nodes; an alias inside the node of its own anchor (`a: &x [*x]`) makes
// a tree without end and is rejected.
class EventBudget : public YAML::EventHandler {
 public:
  static constexpr std::size_t kMaxAliasNodes = 100000;
  struct Exhausted {
    YAML::Mark mark;
  };
  struct AliasError {
    YAML::Mark mark;
    bool recursive;  // inside its own anchor's node; else past kMaxAliasNodes
  };
  explicit EventBudget(std::size_t text_size) : left_(4 * text_size + 16) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_ > 0 && mark.pos == document_start_.pos) throw Exhausted{mark};
    ++documents_;
    document_start_ = mark;
    spend(mark);
  }
  void OnDocumentEnd() override { spend(last_); }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 1); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open& open : open_)
      if (open.anchor == anchor) throw AliasError{mark, true};
    const std::size_t size = anchor < sizes_.size() ? sizes_[anchor] : 1;
    expanded_ += size;
    if (expanded_ > kMaxAliasNodes) throw AliasError{mark, false};
    leaf(mark, YAML::NullAnchor, size);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    leaf(mark, anchor, 1);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnMapEnd() override { end(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::size_t nodes_before;  // nodes_ when it opened
  };
  void spend(const YAML::Mark& mark) {
    last_ = mark;
    if (left_-- == 0) throw Exhausted{mark};
  }
  // A node of `size` nodes (an alias: its anchor's), with an anchor of its own or NullAnchor.
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, std::size_t size) {
    spend(mark);
    nodes_ += size;
    record(anchor, size);
  }
  void start(const YAML::Mark& mark, YAML::anchor_t anchor) {
    spend(mark);
    open_.push_back({anchor, nodes_});
    ++nodes_;
  }
  void end() {
    spend(last_);
    const Open open = open_.back();
    open_.pop_back();
    record(open.anchor, nodes_ - open.nodes_before);
  }
  void record(YAML::anchor_t anchor, std::size_t size) {
    if (anchor == YAML::NullAnchor) return;
    if (sizes_.size() <= anchor) sizes_.resize(anchor + 1, 1);
    sizes_[anchor] = size;
  }
  std::size_t left_;
  std::size_t documents_ = 0;
  std::size_t nodes_ = 0;     // nodes of the tree so far, aliases expanded
  std::size_t expanded_ = 0;  // nodes that aliases stand for
  std::vector<Open> open_;
  std::vector<std::size_t> sizes_;  // nodes of each anchor's node, by anchor id
  YAML::Mark document_start_ = YAML::Mark::null_mark();
  YAML::Mark last_ = YAML::Mark::null_mark();
};

}  // namespace

YAML::Node parseYaml(std::string_view text, std::string_view source) {
  // yaml-cpp ends the stream at a NUL byte and drops what follows it without a word.
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    const std::string_view before = text.substr(0, nul);
    const std::size_t line_start = before.rfind('\n');
    const int line = 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n'));
    const int column =
        static_cast<int>(nul - (line_start == std::string_view::npos ? 0 : line_start + 1)) + 1;
    throw InputError(
        placeText(source, line, column, errorText(kWhere, "invalid YAML", "text", "a NUL byte")));
  }
  std::vector<YAML::Node> documents;
  try {
    {
      std::istringstream stream{std::string(text)};
      YAML::Parser parser(stream);
      EventBudget budget(text.size());
      while (parser.HandleNextDocument(budget)) {
      }
    }
    documents = YAML::LoadAll(std::string(text));
  } catch (const EventBudget::Exhausted& exhausted) {
    const std::string message = errorText(kWhere, "invalid YAML", "well-formed YAML",
                                          "a parse that does not end (a ',' outside [ ] and { }?)");
    if (exhausted.mark.is_null()) throw InputError(std::string(source) + ": " + message);
    throw InputError(placeText(source, exhausted.mark.line + 1, exhausted.mark.column + 1, message));
  } catch (const EventBudget::AliasError& alias) {
    const std::string message =
        alias.recursive ? errorText(kWhere, "alias", "an alias of a node outside it",
                                    "an alias inside its own anchor's node")
                        : errorText(kWhere, "aliases",
                                    "aliases that stand for at most " +
                                        std::to_string(EventBudget::kMaxAliasNodes) + " nodes in all",
                                    "more");
    throw InputError(placeText(source, alias.mark.line + 1, alias.mark.column + 1, message));
  } catch (const YAML::Exception& error) {
    const std::string message = errorText(kWhere, "invalid YAML", "well-formed YAML", error.msg);
    if (error.mark.is_null()) throw InputError(std::string(source) + ": " + message);
    throw InputError(placeText(source, error.mark.line + 1, error.mark.column + 1, message));
  }
  if (documents.size() > 1) {
    const YAML::Mark mark = documents[1].Mark();
    const std::string message =
        errorText(kWhere, "a second YAML document", "one document", "another after ---");
    throw InputError(mark.is_null() ? std::string(source) + ": " + message
                                    : placeText(source, mark.line + 1, mark.column + 1, message));
  }
  if (documents.empty()) return YAML::Node();
  rejectDuplicateKeys(documents[0], source);
  return documents[0];
}

std::string readFile(const std::filesystem::path& file, std::string_view where) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) {
    throw InputError(errorText(where, "cannot read file " + file.string(), "a readable file", "a folder"));
  }
  std::ifstream stream(file, std::ios::binary);
  if (!stream) {
    throw InputError(errorText(where, "cannot read file " + file.string(), "a readable file",
                               std::filesystem::exists(file) ? "an unreadable one" : "no such file"));
  }
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  return buffer.str();
}

}  // namespace mien::config
