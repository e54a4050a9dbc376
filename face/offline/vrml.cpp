#include "face/offline/vrml.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "config/error.h"

namespace mien::face::offline {
namespace {

constexpr const char* kReader = "face::offline::readVrml";

struct Token {
  enum Kind { kWord, kNumber, kString, kOpen, kClose, kOpenList, kCloseList, kEnd } kind;
  std::string_view text;
  double number = 0;
  int line = 0;
};

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  Token next() {
    skip();
    Token token{Token::kEnd, {}, 0, line_};
    if (pos_ >= text_.size()) return token;
    const char c = text_[pos_];
    const auto single = [&](Token::Kind kind) {
      token.kind = kind;
      token.text = text_.substr(pos_++, 1);
      return token;
    };
    if (c == '{') return single(Token::kOpen);
    if (c == '}') return single(Token::kClose);
    if (c == '[') return single(Token::kOpenList);
    if (c == ']') return single(Token::kCloseList);
    if (c == '"') {
      const std::size_t start = ++pos_;
      while (pos_ < text_.size() && text_[pos_] != '"') {
        if (text_[pos_] == '\n') ++line_;
        if (text_[pos_] == '\\') ++pos_;
        ++pos_;
      }
      if (pos_ >= text_.size()) fail(token.line, "string", "a closing \"", "the end of the file");
      token.kind = Token::kString;
      token.text = text_.substr(start, pos_++ - start);
      return token;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !isSpace(text_[pos_]) && text_[pos_] != '{' && text_[pos_] != '}' &&
           text_[pos_] != '[' && text_[pos_] != ']' && text_[pos_] != '"' && text_[pos_] != '#') {
      ++pos_;
    }
    token.text = text_.substr(start, pos_ - start);
    const char* first = token.text.data();
    const char* last = first + token.text.size();
    if (*first == '+') ++first;
    const auto result = std::from_chars(first, last, token.number);
    token.kind = result.ec == std::errc() && result.ptr == last ? Token::kNumber : Token::kWord;
    if (result.ec == std::errc::result_out_of_range ||
        (token.kind == Token::kNumber && !std::isfinite(token.number))) {
      fail(token.line, "number", "a finite number", quote(token.text));
    }
    return token;
  }

  [[noreturn]] void fail(int line, std::string_view what, std::string_view expected, std::string_view got) const {
    throw InputError(placeText(source_, line, 0, errorText(kReader, what, expected, got)));
  }

 private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ','; }
  void skip() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (isSpace(c)) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

struct Node;
struct Value {
  std::vector<double> numbers;
  std::vector<std::shared_ptr<Node>> nodes;
  int line = 0;
};
struct Node {
  std::string type, def;
  std::map<std::string, Value, std::less<>> fields;
  int line = 0;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : lexer_(text, source) { advance(); }

  std::vector<std::shared_ptr<Node>> parseFile() {
    std::vector<std::shared_ptr<Node>> roots;
    while (token_.kind != Token::kEnd) {
      if (token_.kind == Token::kWord && (token_.text == "PROTO" || token_.text == "EXTERNPROTO" || token_.text == "ROUTE")) {
        lexer_.fail(token_.line, std::string(token_.text), "plain nodes (PROTO and ROUTE are not supported)", quote(token_.text));
      }
      roots.push_back(parseNode());
    }
    return roots;
  }

 private:
  void advance() { token_ = lexer_.next(); }
  void expect(Token::Kind kind, std::string_view what) {
    if (token_.kind != kind) {
      lexer_.fail(token_.line, "syntax", what, token_.kind == Token::kEnd ? "the end of the file" : quote(token_.text));
    }
    advance();
  }

  std::shared_ptr<Node> parseNode() {
    if (++depth_ > kMaxVrmlNesting) {
      lexer_.fail(token_.line, "nesting", "nodes at most " + std::to_string(kMaxVrmlNesting) + " deep",
                  "a deeper node " + quote(token_.text));
    }
    auto node = parseNodeBody();
    --depth_;
    return node;
  }

  std::shared_ptr<Node> parseNodeBody() {
    if (token_.kind != Token::kWord) {
      lexer_.fail(token_.line, "syntax", "a node (e.g. Transform, Shape)",
                  token_.kind == Token::kEnd ? "the end of the file" : quote(token_.text));
    }
    std::string def;
    if (token_.text == "USE") {
      advance();
      if (token_.kind != Token::kWord) lexer_.fail(token_.line, "USE", "a DEF name", quote(token_.text));
      const auto it = defs_.find(std::string(token_.text));
      if (it == defs_.end()) lexer_.fail(token_.line, "USE " + std::string(token_.text), "a name DEF'd before", "none");
      if (open_defs_.contains(it->first)) {
        lexer_.fail(token_.line, "USE " + it->first, "a node DEF'd outside the one being defined",
                    "a USE inside its own DEF (a cycle)");
      }
      advance();
      return it->second;
    }
    if (token_.text == "DEF") {
      advance();
      if (token_.kind != Token::kWord) lexer_.fail(token_.line, "DEF", "a name", quote(token_.text));
      if (!validUtf8(token_.text)) lexer_.fail(token_.line, "DEF name", "UTF-8 text", "ill-formed UTF-8");
      def = std::string(token_.text);
      advance();
    }
    auto node = std::make_shared<Node>();
    node->type = std::string(token_.text);
    node->def = def;
    node->line = token_.line;
    advance();
    expect(Token::kOpen, "{ after the node type " + node->type);
    if (!def.empty()) {
      defs_[def] = node;
      open_defs_.insert(def);
    }
    while (token_.kind != Token::kClose) {
      if (token_.kind != Token::kWord) {
        lexer_.fail(token_.line, "field of " + node->type, "a field name or }",
                    token_.kind == Token::kEnd ? "the end of the file" : quote(token_.text));
      }
      const std::string name(token_.text);
      Value value;
      value.line = token_.line;
      advance();
      parseValue(value);
      node->fields[name] = std::move(value);
    }
    if (!def.empty()) open_defs_.erase(open_defs_.find(def));
    advance();
    return node;
  }

  bool startsNode() const {
    return token_.kind == Token::kWord && token_.text != "TRUE" && token_.text != "FALSE" && token_.text != "NULL";
  }
  // A node, a [list] of numbers or nodes, or a run of scalars (numbers, TRUE/FALSE, strings).
  void parseValue(Value& value) {
    if (token_.kind == Token::kOpenList) {
      advance();
      while (token_.kind != Token::kCloseList) {
        if (token_.kind == Token::kNumber) {
          value.numbers.push_back(token_.number);
          advance();
        } else if (token_.kind == Token::kString) {
          advance();
        } else if (startsNode()) {
          value.nodes.push_back(parseNode());
        } else {
          lexer_.fail(token_.line, "list", "numbers, strings or nodes up to ]",
                      token_.kind == Token::kEnd ? "the end of the file" : quote(token_.text));
        }
      }
      advance();
      return;
    }
    if (startsNode()) {
      // A node value: a type followed by { (or DEF/USE).
      value.nodes.push_back(parseNode());
      return;
    }
    bool any = false;
    while (token_.kind == Token::kNumber || token_.kind == Token::kString ||
           (token_.kind == Token::kWord && (token_.text == "TRUE" || token_.text == "FALSE" || token_.text == "NULL"))) {
      if (token_.kind == Token::kNumber) value.numbers.push_back(token_.number);
      if (token_.kind == Token::kWord) value.numbers.push_back(token_.text == "TRUE" ? 1 : 0);
      any = true;
      advance();
    }
    if (!any) {
      lexer_.fail(token_.line, "field value", "a number, string, list or node",
                  token_.kind == Token::kEnd ? "the end of the file" : quote(token_.text));
    }
  }

  Lexer lexer_;
  Token token_;
  std::map<std::string, std::shared_ptr<Node>> defs_;
  std::multiset<std::string> open_defs_;  // DEF names whose node is being parsed
  int depth_ = 0;
};

const Value* field(const Node& node, std::string_view name) {
  const auto it = node.fields.find(name);
  return it == node.fields.end() ? nullptr : &it->second;
}

glm::mat4 transformOf(const Node& node) {
  const auto vec = [&](std::string_view name, glm::vec3 fallback) {
    const Value* v = field(node, name);
    return v && v->numbers.size() >= 3 ? glm::vec3(v->numbers[0], v->numbers[1], v->numbers[2]) : fallback;
  };
  const glm::vec3 translation = vec("translation", glm::vec3(0)), scale = vec("scale", glm::vec3(1)),
                  center = vec("center", glm::vec3(0));
  glm::mat4 m = glm::translate(glm::mat4(1), translation + center);
  const Value* rotation = field(node, "rotation");
  if (rotation && rotation->numbers.size() >= 4 && rotation->numbers[3] != 0) {
    const glm::vec3 axis(rotation->numbers[0], rotation->numbers[1], rotation->numbers[2]);
    if (glm::length(axis) > 0) m = glm::rotate(m, static_cast<float>(rotation->numbers[3]), glm::normalize(axis));
  }
  m = glm::scale(m, scale);
  return glm::translate(m, -center);
}

struct Walker {
  const std::string& source;
  std::string file_name;
  std::vector<std::string>& warnings;
  std::vector<VrmlMesh> meshes;
  std::size_t walked_nodes = 0;
  std::size_t instanced_points = 0;

  void walk(const Node& node, const glm::mat4& parent, const std::string& owner, const glm::vec3* color,
            int depth = 1) {
    if (depth > kMaxVrmlNesting) {
      throw InputError(
          placeText(source, node.line, 0,
                    errorText(kReader, "nesting of " + node.type + " through USE",
                              "nodes at most " + std::to_string(kMaxVrmlNesting) + " deep", "deeper")));
    }
    if (++walked_nodes > kMaxVrmlWalkedNodes) {
      throw InputError(placeText(source, node.line, 0,
                                 errorText(kReader, "scene size",
                                           "at most " + std::to_string(kMaxVrmlWalkedNodes) +
                                               " nodes visited (each USE counts again)",
                                           "more")));
    }
    glm::mat4 m = parent;
    std::string name = node.def.empty() ? owner : node.def;
    if (node.type == "Transform") m = parent * transformOf(node);
    if (node.type == "Shape") {
      const glm::vec3* shape_color = color;
      glm::vec3 diffuse;
      if (const Value* appearance = field(node, "appearance"); appearance && !appearance->nodes.empty()) {
        if (const Value* material = field(*appearance->nodes[0], "material"); material && !material->nodes.empty()) {
          if (const Value* d = field(*material->nodes[0], "diffuseColor"); d && d->numbers.size() >= 3) {
            diffuse = glm::vec3(d->numbers[0], d->numbers[1], d->numbers[2]);
            shape_color = &diffuse;
          }
        }
      }
      if (const Value* geometry = field(node, "geometry")) {
        for (const auto& child : geometry->nodes) walk(*child, m, name, shape_color, depth + 1);
      }
      return;
    }
    if (node.type == "IndexedFaceSet") {
      addFaceSet(node, m, name, color);
      return;
    }
    for (const char* children : {"children", "choice", "level"}) {
      if (const Value* v = field(node, children)) {
        for (const auto& child : v->nodes) walk(*child, m, name, color, depth + 1);
      }
    }
  }

  void addFaceSet(const Node& node, const glm::mat4& m, const std::string& owner, const glm::vec3* color) {
    VrmlMesh mesh;
    mesh.alias = file_name + "_" + std::to_string(meshes.size());
    mesh.name = !node.def.empty() ? node.def : !owner.empty() ? owner : mesh.alias;
    mesh.line = node.line;
    if (color) {
      mesh.color = *color;
      mesh.has_color = true;
    }
    const Value* coord = field(node, "coord");
    const Value* points = coord && !coord->nodes.empty() ? field(*coord->nodes[0], "point") : nullptr;
    if (!points) {
      throw InputError(placeText(source, node.line, 0,
                                 errorText(kReader, "IndexedFaceSet " + mesh.name, "coord Coordinate { point [...] }", "none")));
    }
    if (points->numbers.size() % 3 != 0) {
      throw InputError(placeText(source, points->line, 0,
                                 errorText(kReader, "point list of " + mesh.name, "x y z triples",
                                           std::to_string(points->numbers.size()) + " numbers")));
    }
    instanced_points += points->numbers.size() / 3;
    if (instanced_points > kMaxVrmlPoints) {
      throw InputError(placeText(source, node.line, 0,
                                 errorText(kReader, "scene size",
                                           "at most " + std::to_string(kMaxVrmlPoints) +
                                               " points in all IndexedFaceSets (each USE counts again)",
                                           std::to_string(instanced_points) + " so far")));
    }
    for (std::size_t i = 0; i + 2 < points->numbers.size(); i += 3) {
      const glm::vec4 p = m * glm::vec4(points->numbers[i], points->numbers[i + 1], points->numbers[i + 2], 1);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw InputError(placeText(
            source, points->line, 0,
            errorText(kReader, "point " + std::to_string(i / 3) + " of " + mesh.name,
                      "finite coordinates after the transforms", "an overflow to infinity or NaN")));
      }
      mesh.positions.emplace_back(p);
    }
    const Value* index = field(node, "coordIndex");
    if (!index) {
      throw InputError(placeText(source, node.line, 0, errorText(kReader, "IndexedFaceSet " + mesh.name, "coordIndex [...]", "none")));
    }
    bool ccw = true;
    if (const Value* v = field(node, "ccw"); v && !v->numbers.empty()) ccw = v->numbers[0] != 0;
    // VRML's default (ccw TRUE) matches ours: counter-clockwise seen from outside.
    std::vector<std::uint32_t> polygon;
    std::size_t short_polygons = 0;
    const auto flush = [&] {
      if (polygon.size() < 3) {
        if (!polygon.empty()) ++short_polygons;
      } else {
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
          ccw ? mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]})
              : mesh.triangles.push_back({polygon[0], polygon[k + 1], polygon[k]});
        }
      }
      polygon.clear();
    };
    for (double value : index->numbers) {
      if (value == -1) {
        flush();
        continue;
      }
      if (value < 0 || value >= static_cast<double>(mesh.positions.size()) || value != std::floor(value)) {
        throw InputError(placeText(source, index->line, 0,
                                   errorText(kReader, "coordIndex of " + mesh.name,
                                             "indices 0.." + std::to_string(mesh.positions.size() - 1) + " or -1",
                                             numberText(value))));
      }
      polygon.push_back(static_cast<std::uint32_t>(value));
    }
    flush();
    if (short_polygons > 0) {
      warnings.push_back(placeText(source, index->line, 0,
                                   "mesh " + mesh.name + ": " + std::to_string(short_polygons) +
                                       " polygons of fewer than 3 vertices skipped"));
    }
    meshes.push_back(std::move(mesh));
  }
};

}  // namespace

std::vector<VrmlMesh> parseVrml(std::string_view text, const std::string& source, std::vector<std::string>& warnings) {
  if (!text.starts_with("#VRML V2.0")) {
    throw InputError(placeText(source, 1, 0, errorText(kReader, "header", "#VRML V2.0 utf8", quote(text.substr(0, text.find('\n'))))));
  }
  Parser parser(text, source);
  const auto roots = parser.parseFile();
  Walker walker{source, std::filesystem::path(source).filename().string(), warnings, {}};
  for (const auto& root : roots) walker.walk(*root, glm::mat4(1), "", nullptr);
  if (walker.meshes.empty()) {
    throw InputError(placeText(source, 1, 0, errorText(kReader, "geometry", "at least one IndexedFaceSet", "none")));
  }
  return std::move(walker.meshes);
}

std::vector<VrmlMesh> readVrml(const std::filesystem::path& file, std::vector<std::string>& warnings) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) {
    throw InputError(errorText(kReader, "cannot read file " + file.string(), "a readable VRML file", "no such file"));
  }
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  return parseVrml(buffer.str(), file.string(), warnings);
}

}  // namespace mien::face::offline
