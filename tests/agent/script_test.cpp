// Dialogue scripts: the shipped examples load, the interpreter follows the documented semantics,
// bad scripts get exact file:line:column errors, and a changed file is reloaded while running.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "agent/script.h"
#include "config/paths.h"
#include "tests/support/shared_data.h"

namespace {

using namespace mien::agent;

struct RecordingHost : ScriptHost {
  std::vector<std::string> log;
  std::vector<MarkedText> said;
  double say_seconds = 1.0;
  double say(const MarkedText& utterance) override {
    said.push_back(utterance);
    log.push_back("say " + utterance.text);
    return say_seconds;
  }
  void event(const NamedEvent& event) override {
    std::string text = "event " + event.name;
    for (const auto& [key, value] : event.values)
      text += " " + key + "=" + std::to_string(value).substr(0, 4);
    log.push_back(text);
  }
  void expression(const ExpressionSpec& expression) override {
    log.push_back("expression " + expression.name + " " + std::to_string(expression.intensity).substr(0, 3));
  }
  void gesture(Gesture gesture) override {
    log.push_back("gesture " + std::to_string(static_cast<int>(gesture)));
  }
};

std::shared_ptr<const Script> scriptOf(std::string_view text) {
  return std::make_shared<const Script>(loadScriptText(text, "s.yaml"));
}

std::string loadError(std::string_view text) {
  try {
    loadScriptText(text, "s.yaml");
  } catch (const mien::InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Script, MarksAreParsedOutOfTheText) {
  const MarkedText u = parseMarks("Hello [joy 0.8] there [nod]!  [pause 0.25] Bye", "say");
  EXPECT_EQ(u.text, "Hello there !  Bye" == u.text ? u.text : "Hello there ! Bye");
  EXPECT_EQ(u.text, "Hello there ! Bye");
  ASSERT_EQ(u.marks.size(), 3u);
  EXPECT_EQ(u.marks[0].kind, Mark::Kind::kEmotion);
  EXPECT_EQ(u.marks[0].name, "joy");
  EXPECT_DOUBLE_EQ(u.marks[0].value, 0.8);
  EXPECT_EQ(u.marks[0].offset, 6u);  // before "there"
  EXPECT_EQ(u.marks[1].kind, Mark::Kind::kGesture);
  EXPECT_EQ(u.marks[1].gesture, Gesture::kNod);
  EXPECT_EQ(u.marks[1].offset, 12u);
  EXPECT_EQ(u.marks[2].kind, Mark::Kind::kPause);
  EXPECT_DOUBLE_EQ(u.marks[2].value, 0.25);
  EXPECT_EQ(parseMarks("[nod]", "x").text, "");
}

TEST(Script, MarkErrorsAreExact) {
  const auto error = [](std::string_view text) {
    try {
      parseMarks(text, "say");
    } catch (const mien::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(
      error("Hi [wave]"),
      "agent::parseMarks(): say: mark [wave], expected a gesture (nod, shake, blink, look_away, look_at), "
      "[pause SECONDS] or [EMOTION INTENSITY] but got \"wave\"");
  EXPECT_EQ(error("Hi [joy 1.5]"),
            "agent::parseMarks(): say: mark [joy 1.5], expected an intensity in [0, 1] but got \"1.5\"");
  EXPECT_EQ(error("Hi [joy lots]"),
            "agent::parseMarks(): say: mark [joy lots], expected an intensity in [0, 1] but got \"lots\"");
  EXPECT_EQ(error("Hi [pause 11]"),
            "agent::parseMarks(): say: mark [pause 11], expected pause seconds in [0, 10] but got \"11\"");
  EXPECT_EQ(error("Hi [joy 0.5"),
            "agent::parseMarks(): say: mark [joy 0.5, expected a closing ] but got the end of the text");
  EXPECT_EQ(error("Hi ] there"), "agent::parseMarks(): say: mark ], expected a [ before it but got a lone ]");
  EXPECT_EQ(
      error("Hi []"),
      "agent::parseMarks(): say: mark [], expected a gesture or [EMOTION INTENSITY] but got an empty mark");
  EXPECT_EQ(
      error("Hi [j-y 0.5]"),
      "agent::parseMarks(): say: mark [j-y 0.5], expected a name of letters, digits and _ but got \"j-y\"");
}

TEST(Script, ShippedExamplesLoad) {
  for (const char* name : {"receptionist.yaml", "quiz.yaml"}) {
    const Script script = loadScript(mien::config::shippedConfigDir() / "scripts" / name);
    EXPECT_GE(script.scenes.size(), 2u) << name;
    EXPECT_GE(script.triggerCount(), 5u) << name;
  }
}

TEST(Script, ReceptionistRunsAsDocumented) {
  auto script = std::make_shared<const Script>(
      loadScript(mien::config::shippedConfigDir() / "scripts/receptionist.yaml"));
  RecordingHost host;
  host.say_seconds = 2.0;
  ScriptRunner runner(script, host);
  runner.start();
  ASSERT_EQ(host.said.size(), 1u);
  EXPECT_EQ(host.said[0].text, "Good morning, and welcome! How can I help you?");
  ASSERT_EQ(host.said[0].marks.size(), 2u);
  EXPECT_TRUE(runner.busy());
  runner.advance(2.0);
  EXPECT_FALSE(runner.busy());

  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(runner.input("Hi there"));
    runner.advance(2.0);
  }
  EXPECT_EQ(runner.variable("visits"), "3");
  EXPECT_EQ(host.said[3].text, "Hello again, friend.");
  EXPECT_EQ(host.said[4].text, "We keep meeting like this!");  // the guard stopped the first trigger
  EXPECT_FALSE(runner.input("what a nice day"));               // no trigger matches

  // Eight quiet seconds: look away, once per quiet spell.
  host.log.clear();
  for (int i = 0; i < 9 * 25; ++i) runner.advance(0.04);
  ASSERT_EQ(host.log.size(), 1u);
  EXPECT_EQ(host.log[0], "gesture 3");
  for (int i = 0; i < 12 * 25; ++i) runner.advance(0.04);
  ASSERT_EQ(host.log.size(), 2u);
  EXPECT_EQ(host.log[1], "say Take your time.");

  runner.advance(2.0);  // reactions queue behind the utterance that is running
  host.log.clear();
  EXPECT_TRUE(runner.raise("visitor_left"));
  EXPECT_EQ(runner.scene(), "farewell");
  ASSERT_EQ(host.log.size(), 3u);
  EXPECT_EQ(host.log[0], "event goodbye desirability=-0.2");
  EXPECT_EQ(host.log[1], "expression joy 0.3");
  EXPECT_EQ(host.log[2], "say Goodbye, friend! Have a lovely day.");
  runner.advance(2.0);  // the utterance
  EXPECT_EQ(runner.scene(), "farewell");
  runner.advance(1.5);  // the wait, then goto lobby and its greeting
  EXPECT_EQ(runner.scene(), "lobby");
  EXPECT_EQ(host.said.back().text, "Good morning, and welcome! How can I help you?");
  EXPECT_FALSE(runner.raise("no_such_event"));
}

TEST(Script, VariablesSubstituteAndMarksMove) {
  auto script = scriptOf(
      "start: a\nvariables: {who: Alexander, n: 2}\nscenes:\n  a:\n    on_enter:\n"
      "      - say: \"Hi {who} [nod] you have {n} [joy 0.5] items\"\n");
  RecordingHost host;
  ScriptRunner runner(script, host);
  runner.start();
  ASSERT_EQ(host.said.size(), 1u);
  const MarkedText& u = host.said[0];
  EXPECT_EQ(u.text, "Hi Alexander you have 2 items");
  ASSERT_EQ(u.marks.size(), 2u);
  EXPECT_EQ(u.text.substr(u.marks[0].offset), "you have 2 items");
  EXPECT_EQ(u.text.substr(u.marks[1].offset), "items");
}

TEST(Script, GotoDropsTheRestOfTheList) {
  auto script = scriptOf(
      "start: a\nscenes:\n  a:\n    on_enter: [{say: one}, {goto: b}, {say: never}]\n"
      "  b:\n    on_enter: [{say: two}]\n");
  RecordingHost host;
  host.say_seconds = 0.0;
  ScriptRunner runner(script, host);
  runner.start();
  ASSERT_EQ(host.log.size(), 2u);
  EXPECT_EQ(host.log[1], "say two");
  EXPECT_EQ(runner.scene(), "b");
}

TEST(Script, HostilePatternsAreBoundedAndMatchInLinearTime) {
  std::string nested = "start: a\nscenes:\n  a:\n    triggers:\n      - input: \"";
  nested += std::string(50000, '(') + "a" + std::string(50000, ')') + "\"\n        do: [{say: x}]\n";
  EXPECT_EQ(loadError(nested),
            "s.yaml:5:9: agent::loadScript(): scenes.a.triggers[0].input, expected a pattern of at most 1000 "
            "bytes but "
            "got 100001 bytes");
  auto script = scriptOf(
      "start: a\nscenes:\n  a:\n    triggers:\n      - input: \"(a|aa)*c\"\n        do: [{say: "
      "exponential}]\n"
      "      - input: \".+\"\n        do: [{say: anything}]\n");
  RecordingHost host;
  ScriptRunner runner(script, host);
  runner.start();
  const auto begin = std::chrono::steady_clock::now();
  EXPECT_TRUE(runner.input(std::string(40, 'a')));  // (a|aa)*c fails in linear time, then .+ matches
  runner.advance(5.0);
  EXPECT_TRUE(runner.input(std::string(30000, 'x')));
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::seconds(2));
  EXPECT_EQ(host.log, (std::vector<std::string>{"say anything", "say anything"}));
}

TEST(Script, GotoCyclesWithoutAPauseAreRejectedAtLoad) {
  EXPECT_EQ(
      loadError("start: a\nvariables: {n: 0}\nscenes:\n  a:\n    on_enter: [{add: {var: n}}, {goto: b}]\n"
                "  b:\n    on_enter:\n      - gesture: nod\n      - goto: a\n"),
      "s.yaml:9:9: agent::loadScript(): scenes.b.on_enter goto, expected a say or a wait before each goto of "
      "a "
      "cycle of scenes but got scenes entered forever: a -> b -> a");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter: [{goto: a}]\n"),
            "s.yaml:4:16: agent::loadScript(): scenes.a.on_enter goto, expected a say or a wait before each "
            "goto of a "
            "cycle of scenes but got scenes entered forever: a -> a");
  // A wait of 0 s is no pause; a wait, or a say, before the goto is.
  EXPECT_NE(loadError("start: a\nscenes:\n  a:\n    on_enter: [{wait: 0}, {goto: a}]\n"), "");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter: [{wait: 1}, {goto: a}]\n"), "");
  EXPECT_EQ(
      loadError(
          "start: a\nscenes:\n  a:\n    on_enter: [{say: hi}, {goto: b}]\n  b:\n    on_enter: [{goto: a}]\n"),
      "");
}

TEST(Script, ARunnerCallRunsAtMostItsBudgetOfReactions) {
  // Says that take no time (a host that cannot time them) loop a -> b -> a: each call stops at the budget.
  auto script = scriptOf(
      "start: a\nscenes:\n  a:\n    on_enter: [{say: one}, {goto: b}]\n"
      "  b:\n    on_enter: [{say: two}, {goto: a}]\n");
  RecordingHost host;
  host.say_seconds = 0.0;
  ScriptRunner runner(script, host);
  runner.start();
  EXPECT_EQ(runner.overruns(), 1u);
  EXPECT_EQ(host.log.size(), kMaxReactionsPerStep / 2);
  runner.advance(0.04);
  EXPECT_EQ(runner.overruns(), 2u);
  EXPECT_EQ(host.log.size(), kMaxReactionsPerStep);
}

TEST(Script, StructuralErrorsNameFileLineColumn) {
  EXPECT_EQ(loadError("scenes: {a: {}}\n"),
            "s.yaml:1:1: config::load(): missing key start, expected a value for it but got nothing");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - {say: hi, wait: 1}\n"),
            "s.yaml:5:9: agent::loadScript(): scenes.a.on_enter[0], expected exactly one of say, event, "
            "expression, gesture, wait, set, add, goto but got say, wait");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - {}\n"),
            "s.yaml:5:9: agent::loadScript(): scenes.a.on_enter[0], expected exactly one of say, event, "
            "expression, gesture, wait, set, add, goto but got none");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter:\n      -\n"),
            "s.yaml:4:5: agent::loadScript(): scenes.a.on_enter[0], expected exactly one of say, event, "
            "expression, gesture, wait, set, add, goto but got none");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - sya: hi\n"),
            "s.yaml:5:9: config::load(): unknown key scenes.a.on_enter[0].sya, expected one of: say, event, "
            "expression, gesture, wait, set, add, goto but got \"sya\"");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - gesture: wave\n"),
            "s.yaml:5:18: config::load(): scenes.a.on_enter[0].gesture, expected one of nod, shake, blink, "
            "look_away, look_at but got \"wave\"");
  EXPECT_EQ(
      loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - wait: -1\n"),
      "s.yaml:5:15: config::load(): scenes.a.on_enter[0].wait, expected a value in [0, 3600] but got -1");
  EXPECT_EQ(
      loadError("start: a\nscenes:\n  a:\n    triggers:\n      - {input: hi, after: 3, do: [{say: x}]}\n"),
      "s.yaml:5:9: agent::loadScript(): scenes.a.triggers[0], expected exactly one of input, event, after "
      "but got input, after");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    triggers:\n      - {input: hi}\n"),
            "s.yaml:5:9: config::load(): missing key scenes.a.triggers[0].do, expected a value for it but "
            "got nothing");
  EXPECT_EQ(loadError("start: a\nscenes: [a, b]\n"),
            "s.yaml:2:9: config::load(): scenes, expected a mapping but got a sequence");
}

// An event's values are in the ranges an event log's and the `event` message's are.
TEST(Script, EventValuesOutOfRangeAreRejected) {
  EXPECT_EQ(
      loadError(
          "start: a\nscenes:\n  a:\n    on_enter:\n      - event: {name: e, values: {desirability: 1e23}}\n"),
      "s.yaml:5:16: config::load(): scenes.a.on_enter[0].event: values.desirability, expected a number in "
      "[-1, 1] but got 1e+23");
  EXPECT_EQ(
      loadError(
          "start: a\nscenes:\n  a:\n    on_enter:\n      - event: {name: e, values: {likelihood: -0.5}}\n"),
      "s.yaml:5:16: config::load(): scenes.a.on_enter[0].event: values.likelihood, expected a number in [0, "
      "1] but got -0.5");
}

TEST(Script, CrossReferenceErrorsNameFileLineColumn) {
  EXPECT_EQ(loadError("start: nowhere\nscenes: {a: {}, b: {}}\n"),
            "s.yaml: agent::loadScript(): start, expected one of the scenes: a, b but got \"nowhere\"");
  EXPECT_EQ(
      loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - say: hi\n      - goto: elsewhere\n"),
      "s.yaml:6:9: agent::loadScript(): scenes.a.on_enter[1].goto, expected one of the scenes: a but got "
      "\"elsewhere\"");
  EXPECT_EQ(
      loadError(
          "start: a\nscenes:\n  a:\n    triggers:\n      - input: \"(unclosed\"\n        do: [{say: x}]\n"),
      "s.yaml:5:9: agent::loadScript(): scenes.a.triggers[0].input, expected a valid regular expression (RE2 "
      "syntax) but got \"(unclosed\"");
  EXPECT_EQ(loadError("start: a\nvariables: {n: 0}\nscenes:\n  a:\n    triggers:\n      - input: x\n"
                      "        if: \"m > 2\"\n        do: [{say: x}]\n"),
            "s.yaml:6:9: agent::loadScript(): scenes.a.triggers[0].if, expected a declared variable (n) but "
            "got \"m\"");
  EXPECT_EQ(loadError("start: a\nvariables: {n: 0}\nscenes:\n  a:\n    triggers:\n      - input: x\n"
                      "        if: \"n is big\"\n        do: [{say: x}]\n"),
            "s.yaml:6:9: agent::loadScript(): scenes.a.triggers[0].if, expected \"VARIABLE OP VALUE\" with "
            "OP one of "
            "== != < <= > >= but got \"n is big\"");
  EXPECT_EQ(
      loadError("start: a\nvariables: {n: 0}\nscenes:\n  a:\n    triggers:\n      - input: x\n"
                "        if: \"n > lots\"\n        do: [{say: x}]\n"),
      "s.yaml:6:9: agent::loadScript(): scenes.a.triggers[0].if, expected a number to compare n with but got "
      "\"lots\"");
  EXPECT_EQ(
      loadError("start: a\nvariables: {who: Bo}\nscenes:\n  a:\n    on_enter:\n      - add: {var: who}\n"),
      "s.yaml:6:9: agent::loadScript(): scenes.a.on_enter[0].add.var, expected a numeric variable but got "
      "\"who\"");
  EXPECT_EQ(
      loadError(
          "start: a\nvariables: {n: 1}\nscenes:\n  a:\n    on_enter:\n      - set: {var: n, value: x}\n"),
      "s.yaml:6:9: agent::loadScript(): scenes.a.on_enter[0].set.value, expected a number for n but got "
      "\"x\"");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - say: \"Hi {who}\"\n"),
            "s.yaml:5:9: agent::loadScript(): scenes.a.on_enter[0].say, expected a declared variable (none "
            "declared) "
            "but got \"who\"");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    on_enter:\n      - say: \"Hi [wave]\"\n"),
            "s.yaml:5:9: agent::parseMarks(): scenes.a.on_enter[0].say: mark [wave], expected a gesture "
            "(nod, shake, "
            "blink, look_away, look_at), [pause SECONDS] or [EMOTION INTENSITY] but got \"wave\"");
  EXPECT_EQ(loadError("start: a\nscenes:\n  a:\n    triggers:\n      - {event: e, do: []}\n"),
            "s.yaml:5:9: agent::loadScript(): scenes.a.triggers[0].do, expected at least one reaction but "
            "got none");
}

// compileScript is loadScriptText after the YAML: a spec edited in code meets the same checks, at
// the places the spec was read from.
TEST(Script, ASpecCompilesWithTheChecksOfTheText) {
  ScriptSpec spec = mien::config::loadText<ScriptSpec>(
      "start: a\nscenes:\n  a:\n    triggers:\n      - input: x\n        do: [{say: hi}]\n", "s.yaml");
  spec.scenes.front().second.triggers.front().input = "(unclosed";
  try {
    compileScript(spec, "s.yaml");
    FAIL() << "an unclosed group compiled";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(),
                 "s.yaml:5:9: agent::loadScript(): scenes.a.triggers[0].input, expected a valid regular "
                 "expression (RE2 syntax) but got \"(unclosed\"");
  }
  spec.scenes.front().second.triggers.front().input = std::string(kMaxPatternLength + 1, 'a');
  try {
    compileScript(spec, "s.yaml");
    FAIL() << "a pattern over the bound compiled";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(),
                 "s.yaml:5:9: agent::loadScript(): scenes.a.triggers[0].input, expected a pattern of at most "
                 "1000 bytes but got 1001 bytes");
  }
  spec.scenes.front().second.triggers.front().input = "\\b(4|four)\\b";
  const Script script = compileScript(spec, "s.yaml");
  ASSERT_EQ(script.scenes.size(), 1u);
  ASSERT_EQ(script.scenes[0].triggers.size(), 1u);
  EXPECT_EQ(script.scenes[0].triggers[0].pattern_text, "\\b(4|four)\\b");
}

TEST(Script, TruncatedScriptsNeverCrash) {
  const std::string text =
      mien::test::readText(mien::config::shippedConfigDir() / "scripts/receptionist.yaml");
  int loaded = 0;
  for (std::size_t n = 0; n <= text.size(); n += 3) {
    try {
      loadScriptText(text.substr(0, n), "prefix.yaml");
      ++loaded;
    } catch (const mien::InputError& error) {
      EXPECT_EQ(std::string(error.what()).rfind("prefix.yaml", 0), 0u) << error.what();
    }
  }
  EXPECT_GT(loaded, 0);
}

TEST(Script, WatcherReloadsAChangedFileAndKeepsTheOldOneOnABadEdit) {
  const auto file =
      std::filesystem::temp_directory_path() / ("mien_script_" + std::to_string(::getpid()) + ".yaml");
  const auto write = [&](std::string_view text) {
    std::ofstream(file) << text;
    // File times can be coarse: move the stamp on explicitly.
    std::filesystem::last_write_time(file, std::filesystem::last_write_time(file) + std::chrono::seconds(1));
  };
  write(
      "start: a\nvariables: {n: 0}\nscenes:\n  a:\n    triggers:\n      - {input: go, do: [{add: {var: n}}, "
      "{say: one}]}\n  b: {}\n");
  ScriptWatcher watcher(file);
  RecordingHost host;
  host.say_seconds = 0.0;
  ScriptRunner runner(watcher.current(), host);
  runner.start();
  EXPECT_TRUE(runner.input("go"));
  EXPECT_EQ(watcher.poll(), nullptr);  // unchanged

  write(
      "start: a\nvariables: {n: 0, m: 5}\nscenes:\n  a:\n    triggers:\n      - {input: go, do: [{say: "
      "two}]}\n");
  auto reloaded = watcher.poll();
  ASSERT_NE(reloaded, nullptr) << watcher.error();
  runner.replace(reloaded);
  EXPECT_EQ(runner.variable("n"), "1");  // kept across the reload
  EXPECT_EQ(runner.variable("m"), "5");
  EXPECT_EQ(runner.scene(), "a");
  EXPECT_TRUE(runner.input("go"));
  EXPECT_EQ(host.log.back(), "say two");

  write("start: a\nscenes:\n  a:\n    on_enter: [{goto: nowhere}]\n");
  EXPECT_EQ(watcher.poll(), nullptr);
  EXPECT_EQ(watcher.error(), file.string() +
                                 ":4:16: agent::loadScript(): scenes.a.on_enter[0].goto, expected one of the "
                                 "scenes: a but got \"nowhere\"");
  EXPECT_TRUE(runner.input("go"));  // the old script carries on
  std::filesystem::remove(file);
}

constexpr std::string_view kTwoRooms =
    "start: hall\n"
    "variables: {visits: 0, name: friend}\n"
    "scenes:\n"
    "  hall:\n"
    "    on_enter: [{say: hall}]\n"
    "    triggers:\n"
    "      - {input: go, do: [{add: {var: visits, by: 1}}, {set: {var: name, value: Ada}}, {goto: den}]}\n"
    "  den:\n"
    "    on_enter: [{say: den}]\n"
    "    triggers:\n"
    "      - {input: go, do: [{say: \"again {name} {visits}\"}]}\n"
    "      - {event: bell, do: [{goto: hall}]}\n";

TEST(ScriptState, RoundTripsSceneAndVariablesWithoutRerunningOnEnter) {
  RecordingHost host;
  host.say_seconds = 0.0;
  auto script = scriptOf(kTwoRooms);
  ScriptRunner runner(script, host);
  runner.start();
  ASSERT_TRUE(runner.input("go"));
  const ScriptRunner::State state = runner.state();
  EXPECT_EQ(state.scene, "den");
  EXPECT_EQ(state.variables, (mien::config::OrderedMap<std::string>{{"visits", "1"}, {"name", "Ada"}}));

  RecordingHost other;
  other.say_seconds = 0.0;
  ScriptRunner resumed(script, other);
  resumed.restore(state, "session-1.json");
  EXPECT_TRUE(other.log.empty());  // no on_enter on resume
  EXPECT_EQ(resumed.state(), state);
  EXPECT_TRUE(resumed.input("go"));  // the den's trigger, not the hall's
  ASSERT_EQ(other.log.size(), 1u);
  EXPECT_EQ(other.log[0], "say again Ada 1");
  EXPECT_TRUE(resumed.raise("bell"));
  EXPECT_EQ(resumed.scene(), "hall");

  // A variable the snapshot lacks keeps its initial value.
  ScriptRunner partial(script, other);
  partial.restore({"den", {{"name", "Bo"}}}, "s.json");
  EXPECT_EQ(partial.variable("visits"), "0");
  EXPECT_EQ(partial.variable("name"), "Bo");
}

TEST(ScriptState, RestoreRejectsWhatTheScriptLacksWithExactErrors) {
  RecordingHost host;
  ScriptRunner runner(scriptOf(kTwoRooms), host);
  runner.start();
  const auto error = [&](const ScriptRunner::State& state) -> std::string {
    try {
      runner.restore(state, "dir/session-4.json");
    } catch (const mien::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error({"attic", {}}),
            "agent::ScriptRunner::restore(): dir/session-4.json: script.scene, expected one of the scenes of "
            "s.yaml: hall, den but got \"attic\"");
  EXPECT_EQ(
      error({"den", {{"mood", "x"}}}),
      "agent::ScriptRunner::restore(): dir/session-4.json: script.variables.mood, expected a variable of "
      "s.yaml (visits, name) but got \"mood\"");
  EXPECT_EQ(
      error({"den", {{"visits", "many"}}}),
      "agent::ScriptRunner::restore(): dir/session-4.json: script.variables.visits, expected a number (a "
      "numeric variable) but got \"many\"");
  // Nothing changed.
  EXPECT_EQ(runner.scene(), "hall");
  EXPECT_EQ(runner.variable("visits"), "0");
}

TEST(ScriptState, EndWaitRunsOnAfterAnUtteranceOfUnknownLength) {
  RecordingHost host;
  host.say_seconds = ScriptRunner::kUntilEnded;
  ScriptRunner runner(scriptOf("start: a\nscenes:\n  a:\n    on_enter: [{say: one}, {say: two}]\n"), host);
  runner.start();
  runner.advance(100.0);
  EXPECT_EQ(host.log, (std::vector<std::string>{"say one"}));
  EXPECT_TRUE(runner.busy());
  runner.endWait();
  EXPECT_EQ(host.log, (std::vector<std::string>{"say one", "say two"}));
}

}  // namespace
