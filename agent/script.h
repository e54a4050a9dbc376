// Dialogue scripts: a YAML format for designers (documented in agent/docs/dialogue-scripts.md, examples
// in config/scripts/), its validation and its interpreter.
//
//   start: lobby                      # first scene
//   variables: {visits: 0, name: friend}
//   scenes:
//     lobby:
//       on_enter: [{say: "Hello {name}! [joy 0.6] [nod]"}]
//       triggers:
//         - input: "hello|hi"         # case-insensitive regular expression (RE2) on the user's text
//           if: "visits < 3"          # optional guard on a variable
//           do: [{add: {var: visits, by: 1}}, {say: "Hi again."}]
//         - event: user_left          # a named event from the application
//           do: [{goto: goodbye}]
//         - after: 8                  # seconds idle in this scene
//           do: [{gesture: look_away}]
//
// Reactions: say (text with inline marks [emotion 0.8], [nod], [pause 0.4] and {variable}
// substitution), event (an appraisal event for the emotion model), expression, gesture, wait,
// set, add, goto. Everything is checked at load: YAML shape and types, unknown keys, regular
// expressions, marks, guards, variables and scene names, each error with file:line:column.
//
// Hostile scripts: patterns are RE2 (github.com/google/re2/wiki/Syntax), which matches in time
// linear in the text and never recurses, at most kMaxPatternLength bytes each; a chain of scenes
// whose on_enter reaches a goto before any say or wait (A enters B enters A ...) is rejected at
// load; and one call into a ScriptRunner runs at most kMaxReactionsPerStep reactions (the rest
// wait for the next call), so that a script never hangs its caller.
//
// The interpreter calls out through ScriptHost (say, event, expression, gesture), which the
// lead connects to speech/ and emotion/. ScriptWatcher reloads a changed file while it runs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "agent/behaviour.h"
#include "agent/marks.h"
#include "config/schema.h"

namespace re2 {
class RE2;
}

namespace mien::agent {

inline constexpr std::size_t kMaxPatternLength = 1000;     // bytes of one input trigger's pattern
inline constexpr std::size_t kMaxReactionsPerStep = 1000;  // reactions one runner call may run

// --- the file format, as config records ---------------------------------------------------------

struct EventSpec {
  std::string name;                   // appraisal event name, e.g. "praise"
  config::OrderedMap<double> values;  // appraisal variables, e.g. {desirability: 0.7}
  void describe(config::Schema& s);
};

struct ExpressionSpec {
  std::string name;        // expression or emotion name, e.g. "joy"
  double intensity = 1.0;  // 0..1
  double duration = 0.0;   // seconds; 0 = until changed
  void describe(config::Schema& s);
};

struct SetSpec {
  std::string var;
  std::string value;  // a number for a numeric variable
  void describe(config::Schema& s);
};

struct AddSpec {
  std::string var;
  double by = 1.0;
  void describe(config::Schema& s);
};

struct ReactionSpec {
  std::optional<std::string> say;
  std::optional<EventSpec> event;
  std::optional<ExpressionSpec> expression;
  std::optional<std::string> gesture;
  std::optional<double> wait;  // seconds
  std::optional<SetSpec> set;
  std::optional<AddSpec> add;
  std::optional<std::string> go_to;  // key "goto"
  config::Place place;
  void describe(config::Schema& s);
};

struct TriggerSpec {
  std::optional<std::string> input;   // regular expression (RE2, case-insensitive, searched)
  std::optional<std::string> event;   // event name
  std::optional<double> after;        // seconds idle in the scene
  std::optional<std::string> guard;   // key "if": "VARIABLE OP VALUE", OP one of == != < <= > >=
  std::vector<ReactionSpec> actions;  // key "do"
  config::Place place;
  void describe(config::Schema& s);
};

struct SceneSpec {
  std::vector<ReactionSpec> on_enter;
  std::vector<TriggerSpec> triggers;
  config::Place place;
  void describe(config::Schema& s);
};

struct ScriptSpec {
  std::string name = "script";
  std::string start;
  config::OrderedMap<std::string>
      variables;  // initial values; a value that parses as a number makes a numeric variable
  config::OrderedMap<SceneSpec> scenes;
  void describe(config::Schema& s);
};

// --- the compiled script -----------------------------------------------------------------------

struct NamedEvent {
  std::string name;
  config::OrderedMap<double> values;
};

struct Condition {
  std::size_t variable = 0;
  enum class Op : std::uint8_t { kEq, kNe, kLt, kLe, kGt, kGe } op = Op::kEq;
  std::string text;     // right-hand side as text
  double number = 0.0;  // right-hand side as a number (numeric variables)
};

struct Reaction {
  enum class Kind : std::uint8_t { kSay, kEvent, kExpression, kGesture, kWait, kSet, kAdd, kGoto } kind;
  MarkedText say;              // kSay: text may hold {variable} references
  NamedEvent event;       // kEvent
  ExpressionSpec expression;  // kExpression
  Gesture gesture = Gesture::kNod;
  double seconds = 0.0;      // kWait
  std::size_t variable = 0;  // kSet, kAdd
  std::string value;         // kSet
  double number = 0.0;       // kSet (numeric) / kAdd
  std::size_t scene = 0;     // kGoto
  config::Place place;
};

struct Trigger {
  enum class Kind : std::uint8_t { kInput, kEvent, kTimer } kind;
  std::string pattern_text;  // kInput: the expression as written
  std::shared_ptr<const re2::RE2> pattern;  // kInput
  std::string event;         // kEvent
  double after = 0.0;        // kTimer
  std::optional<Condition> guard;
  std::vector<Reaction> actions;
  config::Place place;
};

struct Scene {
  std::string name;
  std::vector<Reaction> on_enter;
  std::vector<Trigger> triggers;
};

struct Variable {
  std::string name;
  bool numeric = false;
  std::string initial;
};

struct Script {
  std::string name;
  std::string source;  // file name, for messages
  std::size_t start = 0;
  std::vector<Variable> variables;
  std::vector<Scene> scenes;
  std::optional<std::size_t> findScene(std::string_view name) const;
  std::optional<std::size_t> findVariable(std::string_view name) const;
  std::size_t triggerCount() const;
};

// Loads and validates a script. Throws InputError with file:line:column.
Script loadScript(const std::filesystem::path& file);
Script loadScriptText(std::string_view text, std::string_view source);
// The checks after the YAML: a script from a spec read as loadScriptText reads one (`source`
// names it in messages; its places are the spec's).
Script compileScript(const ScriptSpec& spec, std::string_view source);

// --- the interpreter ----------------------------------------------------------------------------

// What a running script does to the world. The lead connects say to speech/, event and
// expression to emotion/, gesture to Behaviour::trigger.
class ScriptHost {
 public:
  virtual ~ScriptHost() = default;
  // Starts an utterance; returns how many seconds it lasts (the script waits that long).
  virtual double say(const MarkedText& utterance) = 0;
  virtual void event(const NamedEvent& event) = 0;
  virtual void expression(const ExpressionSpec& expression) = 0;
  virtual void gesture(Gesture gesture) = 0;
};

class ScriptRunner {
 public:
  ScriptRunner(std::shared_ptr<const Script> script, ScriptHost& host);

  // Enters the start scene (runs its on_enter).
  void start();
  // The user said `text`: runs the first matching input trigger of the scene. True if one matched.
  bool input(std::string_view text);
  // A named event: runs the first matching event trigger. True if one matched.
  bool raise(std::string_view event);
  // Advances time by dt seconds: waits, utterance durations and idle timers.
  void advance(double dt);
  // Swaps in a reloaded script: variables keep their values where the name (and type) still
  // exists, the scene is kept if it still exists (else the start scene is entered); reactions
  // still queued from the old script are dropped.
  void replace(std::shared_ptr<const Script> script);
  // Ends the current wait or utterance now and runs on. A host whose say() cannot know the
  // utterance's length returns kUntilEnded and calls this when the utterance is over.
  void endWait();
  static constexpr double kUntilEnded = std::numeric_limits<double>::infinity();

  // The script position, for persistence: the scene and every variable's value (as text).
  // Queued reactions, waits and idle timers are not part of it.
  struct State {
    std::string scene;
    config::OrderedMap<std::string> variables;
    bool operator==(const State&) const = default;
  };
  State state() const;
  // Puts the runner in `state`'s scene with its variables, without running on_enter; queued
  // reactions are dropped and idle timers start again. A variable the state does not name keeps
  // its initial value. Throws InputError `agent::ScriptRunner::restore(): SOURCE: script.scene,
  // expected one of the scenes: ...` (or script.variables.NAME) and changes nothing when the
  // state does not fit the script.
  void restore(const State& state, std::string_view source);

  bool busy() const { return next_ < queue_.size() || blocked_ > 0.0; }
  // How many calls stopped at kMaxReactionsPerStep with reactions left (a script that loops
  // without waiting); 0 for a well-behaved script.
  std::size_t overruns() const { return overruns_; }
  const std::string& scene() const;
  // The current value of a variable, as text ("" for an unknown name).
  std::string variable(std::string_view name) const;
  const Script& script() const { return *script_; }

 private:
  void enter(std::size_t scene);
  bool fire(const Trigger& trigger);
  bool holds(const Condition& condition) const;
  void run();

  std::shared_ptr<const Script> script_;
  ScriptHost& host_;
  std::size_t scene_ = 0;
  std::vector<std::string> values_;
  std::vector<const Reaction*> queue_;
  std::size_t next_ = 0;
  double blocked_ = 0.0;  // seconds left of a wait or an utterance
  double idle_ = 0.0;     // seconds idle in the scene since it was entered or a trigger fired
  std::vector<bool> timer_fired_;
  std::size_t overruns_ = 0;
};

// Watches a script file and reloads it when its modification time changes.
class ScriptWatcher {
 public:
  explicit ScriptWatcher(std::filesystem::path file);  // loads once; throws InputError
  // Checks the file. Returns a newly loaded script when it changed and loads cleanly; on a bad
  // edit returns nullptr and sets error() (the running script carries on).
  std::shared_ptr<const Script> poll();
  std::shared_ptr<const Script> current() const { return current_; }
  const std::string& error() const { return error_; }

 private:
  std::filesystem::path file_;
  std::filesystem::file_time_type stamp_{};
  std::uintmax_t size_ = 0;
  std::shared_ptr<const Script> current_;
  std::string error_;
};

}  // namespace mien::agent
