#include "config/schema.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mien::config {
namespace {

struct Decay {
  double half_life = 2.5;
  int steps = 3;
  void describe(Schema& s) {
    s.field("half_life", half_life, "Seconds for an intensity to halve.", {.min = 0.0});
    s.field("steps", steps, "Integration steps.", {.min = 1, .max = 10});
  }
};

struct Dimension {
  std::string name;
  double low = 0, high = 1;
  void describe(Schema& s) {
    s.field("name", name, "Dimension name.", {.required = true});
    s.field("low", low, "Lowest value.");
    s.field("high", high, "Highest value.");
    s.check(low < high, "range", "low < high", std::to_string(low) + " >= " + std::to_string(high));
  }
};

constexpr std::string_view kShapes[] = {"linear", "smooth"};

struct Model {
  std::string title = "OCC";
  bool enabled = true;
  std::string shape = "linear";
  std::vector<double> weights{0.5, 0.25};
  std::optional<double> cap;
  Decay decay;
  std::vector<Dimension> dimensions{{"joy", 0, 1}, {"distress", 0, 1}};
  OrderedMap<double> gains{{"b", 1.0}, {"a", 2.0}};
  void describe(Schema& s) {
    s.field("title", title, "Shown in listings.");
    s.field("enabled", enabled, "Whether the model is active.");
    s.field("shape", shape, "Curve shape.", {.choices = kShapes});
    s.field("weights", weights, "Per-dimension weights.");
    s.field("cap", cap, "Optional cap.");
    s.field("decay", decay, "Decay settings.");
    s.field("dimensions", dimensions, "The dimensions.");
    s.field("gains", gains, "Gain per name, in file order.");
  }
};

std::string loadError(std::string_view text) {
  try {
    loadText<Model>(text, "model.yaml");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(SchemaLoad, KeepsDefaultsForAbsentKeys) {
  const Model model = loadText<Model>("# only a comment\ntitle: Mine\n", "m.yaml");
  EXPECT_EQ(model.title, "Mine");
  EXPECT_DOUBLE_EQ(model.decay.half_life, 2.5);
  EXPECT_EQ(model.dimensions.size(), 2u);
}

TEST(SchemaLoad, ReadsEveryTypeByHand) {
  const Model model = loadText<Model>(R"(
title: "PAD"        # comments are allowed anywhere
enabled: no
shape: smooth
weights: [1, 2.5]
cap: 0.75
decay: {half_life: 4, steps: 2}
dimensions:
  - name: pleasure
    low: -1
gains:
  z: 3
  y: 4
)",
                                      "m.yaml");
  EXPECT_EQ(model.title, "PAD");
  EXPECT_FALSE(model.enabled);
  EXPECT_EQ(model.shape, "smooth");
  EXPECT_EQ(model.weights, (std::vector<double>{1, 2.5}));
  ASSERT_TRUE(model.cap);
  EXPECT_DOUBLE_EQ(*model.cap, 0.75);
  EXPECT_DOUBLE_EQ(model.decay.half_life, 4);
  EXPECT_EQ(model.decay.steps, 2);
  ASSERT_EQ(model.dimensions.size(), 1u);
  EXPECT_EQ(model.dimensions[0].name, "pleasure");
  EXPECT_DOUBLE_EQ(model.dimensions[0].low, -1);
  EXPECT_DOUBLE_EQ(model.dimensions[0].high, 1);
  ASSERT_EQ(model.gains.size(), 2u);
  EXPECT_EQ(model.gains[0].first, "z");  // file order, not sorted
  EXPECT_EQ(model.gains[1].first, "y");
}

TEST(SchemaErrors, UnknownKeyNamesFileLineColumnAndPath) {
  EXPECT_EQ(loadError("title: x\ndecay:\n  half_life: 1\n  halflife: 2\n"),
            "model.yaml:4:3: config::load(): unknown key decay.halflife, expected one of: half_life, steps "
            "but got \"halflife\"");
}

TEST(SchemaErrors, WrongTypeNamesThePath) {
  EXPECT_EQ(loadError("decay:\n  half_life: fast\n"),
            "model.yaml:2:14: config::load(): decay.half_life, expected a number but got \"fast\"");
  EXPECT_EQ(loadError("decay:\n  steps: 1.5\n"),
            "model.yaml:2:10: config::load(): decay.steps, expected an integer but got \"1.5\"");
  EXPECT_EQ(loadError("enabled: maybe\n"),
            "model.yaml:1:10: config::load(): enabled, expected true or false but got \"maybe\"");
  EXPECT_EQ(loadError("weights: 3\n"), "model.yaml:1:10: config::load(): weights, expected a sequence but got \"3\"");
  EXPECT_EQ(loadError("decay: [1]\n"), "model.yaml:1:8: config::load(): decay, expected a mapping but got a sequence");
}

TEST(SchemaErrors, RangeChoiceRequiredAndCrossFieldChecks) {
  EXPECT_EQ(loadError("decay: {steps: 11}\n"),
            "model.yaml:1:16: config::load(): decay.steps, expected a value in [1, 10] but got 11");
  EXPECT_EQ(loadError("shape: cubic\n"),
            "model.yaml:1:8: config::load(): shape, expected one of linear, smooth but got \"cubic\"");
  EXPECT_EQ(loadError("dimensions:\n  - low: 0\n"),
            "model.yaml:2:5: config::load(): missing key dimensions[0].name, expected a value for it but got nothing");
  EXPECT_EQ(loadError("dimensions:\n  - {name: a, low: 2, high: 1}\n"),
            "model.yaml:2:5: config::load(): dimensions[0]: range, expected low < high but got 2.000000 >= 1.000000");
  // A key that is a sequence, a mapping or null is no name (the fuzzer's finding, in a script's scenes).
  EXPECT_EQ(loadError("gains: {[a]: 1}\n"),
            "model.yaml:1:9: config::load(): gains, expected keys that are names but got a sequence");
  EXPECT_EQ(loadError("gains:\n  ? {a: 1}\n  : 2\n"),
            "model.yaml:2:5: config::load(): gains, expected keys that are names but got a mapping");
  EXPECT_EQ(loadError("gains: {~: 1}\n"),
            "model.yaml:1:9: config::load(): gains, expected keys that are names but got nothing");
  EXPECT_EQ(loadError("gains: {a: 1, a: 2}\n"),
            "model.yaml:1:15: config::load(): gains, expected unique keys but got a second \"a\" (the first "
            "at line 1)");
  EXPECT_EQ(loadError("title: x\ndecay:\n  half_life: 1\n  steps: 2\n  half_life: 3\n"),
            "model.yaml:5:3: config::load(): decay, expected unique keys but got a second \"half_life\" (the "
            "first at "
            "line 3)");
  EXPECT_EQ(loadError("title: x\ntitle: y\n"),
            "model.yaml:2:1: config::load(): the document, expected unique keys but got a second \"title\" "
            "(the first "
            "at line 1)");
  EXPECT_EQ(loadError("dimensions:\n  - {name: a, name: b}\n"),
            "model.yaml:2:15: config::load(): dimensions[0], expected unique keys but got a second \"name\" "
            "(the first "
            "at line 2)");
  // yaml-cpp 0.7 parses these forever; the fuzzer found the first.
  for (const char* endless : {",", "\"a\",", "- a\n,"}) {
    EXPECT_NE(loadError(endless).find(
                  "config::load(): invalid YAML, expected well-formed YAML but got a parse that "
                  "does not end (a ',' outside [ ] and { }?)"),
              std::string::npos)
        << endless << ": " << loadError(endless);
  }
  // The error names the place the loop starts from, however long the text before it.
  EXPECT_EQ(loadError("- a\n,"),
            "model.yaml:2:1: config::load(): invalid YAML, expected well-formed YAML but got a parse that "
            "does not end (a ',' outside [ ] and { }?)");
  EXPECT_EQ(loadError(std::string(5000, '#') + "\n,"),
            "model.yaml:2:1: config::load(): invalid YAML, expected well-formed YAML but got a parse that "
            "does not end (a ',' outside [ ] and { }?)");
  EXPECT_EQ(loadError("title: x\n---\ntitle: y\n"),
            "model.yaml:3:1: config::load(): a second YAML document, expected one document but got another "
            "after ---");
}

TEST(SchemaErrors, SyntaxErrorsAndUnreadableFiles) {
  EXPECT_EQ(loadError("title: [unclosed\n"),
            "model.yaml:2:1: config::load(): invalid YAML, expected well-formed YAML but got end of sequence "
            "flow not found");
  EXPECT_EQ(loadError("- a\n- b\n"),
            "model.yaml:1:1: config::load(): the document, expected a mapping but got a sequence");
  try {
    load<Model>("/nonexistent/model.yaml");
    FAIL() << "expected an error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "config::load(): cannot read file /nonexistent/model.yaml, expected a readable file but got no "
                 "such file");
  }
}

TEST(SchemaDump, DocumentsEveryKeyAndLoadsBackToTheSameValues) {
  Model model;
  model.cap = 0.125;
  model.weights = {0.1, 1e-7};
  const std::string text = dump(model, "Test model");
  EXPECT_NE(text.find("# Test model\n"), std::string::npos);
  EXPECT_NE(text.find("# Seconds for an intensity to halve. At least 0.\n  half_life: 2.5\n"), std::string::npos);
  EXPECT_NE(text.find("# Curve shape. One of: linear, smooth.\nshape: \"linear\"\n"), std::string::npos);
  EXPECT_NE(text.find("  # Each item:\n  #   name: Dimension name. Required.\n"), std::string::npos);
  EXPECT_NE(text.find("  - name: \"joy\"\n    low: 0\n    high: 1\n"), std::string::npos);

  const Model back = loadText<Model>(text, "dump.yaml");
  EXPECT_EQ(back.title, model.title);
  EXPECT_EQ(back.weights, model.weights);
  EXPECT_EQ(back.cap, model.cap);
  ASSERT_EQ(back.dimensions.size(), 2u);
  EXPECT_EQ(back.dimensions[1].name, "distress");
  EXPECT_EQ(back.gains, model.gains);
  EXPECT_EQ(dump(back, "Test model"), text);  // a fixed point
}

TEST(SchemaLoad, TruncatedDocumentsNeverCrash) {
  const std::string text = dump(Model{}, "");
  for (std::size_t n = 0; n <= text.size(); ++n) {
    try {
      loadText<Model>(text.substr(0, n), "cut.yaml");
    } catch (const InputError&) {
      // A clear error is fine; a crash or another exception type is not.
    }
  }
}

}  // namespace
}  // namespace mien::config

namespace mien::config {
namespace {

// Every reader walks the node tree, in which an alias is its anchor's whole node: nine anchors of
// nine aliases each are 9^9 nodes from 300 bytes, and an alias inside its own anchor a tree without
// end. Both are rejected while parsing, at the alias; aliases of reasonable size still load.
TEST(SchemaErrors, AliasBombsAndSelfAliasesAreRejectedAtTheAlias) {
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    bomb += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 9; ++k) bomb += (k ? ", *a" : "*a") + std::to_string(level - 1);
    bomb += "]\n";
  }
  // a4 stands for 66,430 nodes: the first alias of a5 takes the total past 100,000.
  EXPECT_EQ(
      loadError(bomb + "weights: *a8\n"),
      "model.yaml:6:10: config::load(): aliases, expected aliases that stand for at most 100000 nodes in "
      "all but got more");
  EXPECT_EQ(loadError("weights: &s [*s]\n"),
            "model.yaml:1:14: config::load(): alias, expected an alias of a node outside it but got an alias "
            "inside its own anchor's node");
  const Model shared = loadText<Model>("weights: [&one 1.5, *one]\n", "model.yaml");
  EXPECT_EQ(shared.weights, (std::vector<double>{1.5, 1.5}));
}

// yaml-cpp ends the text at a NUL byte and would drop what follows it without a word.
TEST(SchemaErrors, NulBytesAndFoldersAreRejected) {
  EXPECT_EQ(loadError(std::string("title: a\0b\nbogus: 1\n", 20)),
            "model.yaml:1:9: config::load(): invalid YAML, expected text but got a NUL byte");
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / "a-folder.yaml";
  std::filesystem::create_directories(folder);
  try {
    load<Model>(folder);
    FAIL() << "expected an error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), "config::load(): cannot read file " + folder.string() +
                                             ", expected a readable file but got a folder");
  }
}

}  // namespace
}  // namespace mien::config
