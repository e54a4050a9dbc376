#include "agent/script.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <re2/re2.h>

#include "config/error.h"

namespace mien::agent {
namespace {

constexpr std::string_view kLoad = "agent::loadScript";
constexpr std::string_view kGestureChoices[] = {"nod", "shake", "blink", "look_away", "look_at"};

}  // namespace

// --- records ------------------------------------------------------------------------------------

void EventSpec::describe(config::Schema& s) {
  s.field("name", name, "Appraisal event name, as the emotion model knows it.", {.required = true});
  // The ranges of an event log's and the `event` message's values: appraisal variables and
  // emotion impulses in [-1, 1], likelihood and importance in [0, 1].
  s.field("values", values, "Appraisal variables of the event, e.g. {desirability: 0.7}.");
  if (!s.loading()) return;
  for (const auto& [key, value] : values) {
    const double lo = key == "likelihood" || key == "importance" ? 0.0 : -1.0;
    s.check(value >= lo && value <= 1.0, "values." + key, "a number in [" + numberText(lo) + ", 1]",
            numberText(value));
  }
}

void ExpressionSpec::describe(config::Schema& s) {
  s.field("name", name, "Expression or emotion name, e.g. joy.", {.required = true});
  s.field("intensity", intensity, "Intensity.", {.min = 0.0, .max = 1.0});
  s.field("duration", duration, "Seconds the expression is held; 0 = until changed.", {.min = 0.0});
}

void SetSpec::describe(config::Schema& s) {
  s.field("var", var, "Variable to set.", {.required = true});
  s.field("value", value, "New value (a number for a numeric variable).", {.required = true});
}

void AddSpec::describe(config::Schema& s) {
  s.field("var", var, "Numeric variable to change.", {.required = true});
  s.field("by", by, "Amount to add (negative to subtract).");
}

void ReactionSpec::describe(config::Schema& s) {
  if (s.loading()) place = s.place();
  s.field("say", say, "Text to speak, with inline marks [joy 0.8], [nod], [pause 0.5] and {variable}.");
  s.field("event", event, "Raise an appraisal event for the emotion model.");
  s.field("expression", expression, "Show an expression.");
  s.field("gesture", gesture, "Make a gesture.", {.choices = kGestureChoices});
  s.field("wait", wait, "Seconds to wait before the next reaction.", {.min = 0.0, .max = 3600.0});
  s.field("set", set, "Set a variable.");
  s.field("add", add, "Add to a numeric variable.");
  s.field("goto", go_to, "Enter another scene (the rest of this list is dropped).");
}

void TriggerSpec::describe(config::Schema& s) {
  if (s.loading()) place = s.place();
  s.field("input", input, "Regular expression searched in the user's text, case-insensitive.");
  s.field("event", event, "Name of an application event.");
  s.field("after", after, "Seconds of quiet in the scene (once per quiet spell).",
          {.min = 0.01, .max = 86400.0});
  s.field("if", guard, "Guard: \"VARIABLE OP VALUE\" with OP one of == != < <= > >=.");
  s.field("do", actions, "Reactions, run in order.", {.required = true});
}

void SceneSpec::describe(config::Schema& s) {
  if (s.loading()) place = s.place();
  s.field("on_enter", on_enter, "Reactions run when the scene is entered.");
  s.field("triggers", triggers, "What the scene reacts to; the first match wins.");
}

void ScriptSpec::describe(config::Schema& s) {
  s.field("name", name, "Name of the script, for logs.");
  s.field("start", start, "The scene to start in.", {.required = true});
  s.field("variables", variables, "Variables and their initial values; numbers make numeric variables.");
  s.field("scenes", scenes, "The scenes, by name.", {.required = true});
}

// --- compile ------------------------------------------------------------------------------------

std::optional<std::size_t> Script::findScene(std::string_view wanted) const {
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (scenes[i].name == wanted) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> Script::findVariable(std::string_view wanted) const {
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (variables[i].name == wanted) return i;
  }
  return std::nullopt;
}

std::size_t Script::triggerCount() const {
  std::size_t count = 0;
  for (const Scene& scene : scenes) count += scene.triggers.size();
  return count;
}

namespace {

class Compiler {
 public:
  Compiler(const ScriptSpec& spec, std::string_view source) : spec_(spec) {
    script_.name = spec.name;
    script_.source = std::string(source);
  }

  Script compile() {
    for (const auto& [name, initial] : spec_.variables) {
      if (!isIdentifier(name))
        fail({script_.source}, "variables." + name, "a name of letters, digits and _", quote(name));
      script_.variables.push_back({name, parseNumber(initial).has_value(), initial});
    }
    for (const auto& [name, scene] : spec_.scenes) script_.scenes.push_back({name, {}, {}});
    if (script_.scenes.empty()) fail({script_.source}, "scenes", "at least one scene", "none");
    const auto start = script_.findScene(spec_.start);
    if (!start) fail({script_.source}, "start", "one of the scenes: " + sceneNames(), quote(spec_.start));
    script_.start = *start;
    for (std::size_t s = 0; s < spec_.scenes.size(); ++s) {
      const auto& [name, spec] = spec_.scenes[s];
      Scene& scene = script_.scenes[s];
      const std::string path = "scenes." + name;
      const config::Place owner = spec.place.line > 0 ? spec.place : config::Place{script_.source};
      for (std::size_t r = 0; r < spec.on_enter.size(); ++r) {
        scene.on_enter.push_back(
            reaction(spec.on_enter[r], path + ".on_enter[" + std::to_string(r) + "]", owner));
      }
      for (std::size_t t = 0; t < spec.triggers.size(); ++t) {
        scene.triggers.push_back(
            trigger(spec.triggers[t], path + ".triggers[" + std::to_string(t) + "]", owner));
      }
    }
    rejectGotoCycles();
    return std::move(script_);
  }

 private:
  // Each scene's on_enter reaches at most one goto before anything that takes time (a say, a
  // wait of more than 0 s): follow those, and reject a chain that comes back to a scene.
  void rejectGotoCycles() const {
    std::vector<const Reaction*> instant_goto(script_.scenes.size(), nullptr);
    for (std::size_t s = 0; s < script_.scenes.size(); ++s) {
      for (const Reaction& reaction : script_.scenes[s].on_enter) {
        if (reaction.kind == Reaction::Kind::kSay ||
            (reaction.kind == Reaction::Kind::kWait && reaction.seconds > 0))
          break;
        if (reaction.kind == Reaction::Kind::kGoto) {
          instant_goto[s] = &reaction;
          break;
        }
      }
    }
    std::vector<int> state(script_.scenes.size(), 0);  // 0 not seen, 1 on the current chain, 2 done
    for (std::size_t first = 0; first < script_.scenes.size(); ++first) {
      std::vector<std::size_t> chain;
      std::size_t s = first;
      while (state[s] == 0 && instant_goto[s]) {
        state[s] = 1;
        chain.push_back(s);
        s = instant_goto[s]->scene;
      }
      if (state[s] == 1) {
        std::string cycle;
        const auto from = std::find(chain.begin(), chain.end(), s);
        for (auto it = from; it != chain.end(); ++it) cycle += script_.scenes[*it].name + " -> ";
        cycle += script_.scenes[s].name;
        const std::size_t last = chain.back();
        fail(instant_goto[last]->place, "scenes." + script_.scenes[last].name + ".on_enter goto",
             "a say or a wait before each goto of a cycle of scenes", "scenes entered forever: " + cycle);
      }
      for (std::size_t visited : chain) state[visited] = 2;
    }
  }

  [[noreturn]] void fail(const config::Place& place, const std::string& what, std::string_view expected,
                         std::string_view got) const {
    throw InputError(place.text(errorText(kLoad, what, expected, got)));
  }

  std::string sceneNames() const { return joinNames(script_.scenes, &Scene::name); }
  std::string variableNames() const {
    const std::string names = joinNames(script_.variables, &Variable::name);
    return names.empty() ? "none declared" : names;
  }

  std::size_t variable(const config::Place& place, const std::string& path, const std::string& name) const {
    const auto found = script_.findVariable(name);
    if (!found) fail(place, path, "a declared variable (" + variableNames() + ")", quote(name));
    return *found;
  }

  void checkReferences(const config::Place& place, const std::string& path, std::string_view text) const {
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] != '{') continue;
      const std::size_t close = text.find('}', i);
      if (close == std::string_view::npos) fail(place, path, "a closing } after {", quote(text.substr(i)));
      variable(place, path, std::string(text.substr(i + 1, close - i - 1)));
      i = close;
    }
  }

  // An empty list item (`- `) never reaches describe(): it has no place of its own, so errors
  // about it use the place of the list's owner.
  Reaction reaction(const ReactionSpec& spec, const std::string& path, const config::Place& owner) const {
    Reaction out{};
    out.place = spec.place.line > 0 ? spec.place : owner;
    std::string present;
    const auto note = [&](bool has, std::string_view key) {
      if (has) present += (present.empty() ? "" : ", ") + std::string(key);
    };
    note(spec.say.has_value(), "say");
    note(spec.event.has_value(), "event");
    note(spec.expression.has_value(), "expression");
    note(spec.gesture.has_value(), "gesture");
    note(spec.wait.has_value(), "wait");
    note(spec.set.has_value(), "set");
    note(spec.add.has_value(), "add");
    note(spec.go_to.has_value(), "goto");
    if (present.empty() || present.find(',') != std::string::npos) {
      fail(out.place, path, "exactly one of say, event, expression, gesture, wait, set, add, goto",
           present.empty() ? "none" : present);
    }
    if (spec.say) {
      out.kind = Reaction::Kind::kSay;
      try {
        out.say = parseMarks(*spec.say, path + ".say");
      } catch (const InputError& error) {
        throw InputError(spec.place.text(error.what()));
      }
      checkReferences(spec.place, path + ".say", out.say.text);
    } else if (spec.event) {
      out.kind = Reaction::Kind::kEvent;
      out.event = {spec.event->name, spec.event->values};
    } else if (spec.expression) {
      out.kind = Reaction::Kind::kExpression;
      out.expression = *spec.expression;
    } else if (spec.gesture) {
      out.kind = Reaction::Kind::kGesture;
      out.gesture = *findGesture(*spec.gesture);  // the schema's choices checked the name
    } else if (spec.wait) {
      out.kind = Reaction::Kind::kWait;
      out.seconds = *spec.wait;
    } else if (spec.set) {
      out.kind = Reaction::Kind::kSet;
      out.variable = variable(spec.place, path + ".set.var", spec.set->var);
      out.value = spec.set->value;
      if (script_.variables[out.variable].numeric) {
        const auto number = parseNumber(spec.set->value);
        if (!number)
          fail(spec.place, path + ".set.value", "a number for " + spec.set->var, quote(spec.set->value));
        out.number = *number;
      }
    } else if (spec.add) {
      out.kind = Reaction::Kind::kAdd;
      out.variable = variable(spec.place, path + ".add.var", spec.add->var);
      if (!script_.variables[out.variable].numeric) {
        fail(spec.place, path + ".add.var", "a numeric variable", quote(spec.add->var));
      }
      out.number = spec.add->by;
    } else {
      out.kind = Reaction::Kind::kGoto;
      const auto scene = script_.findScene(*spec.go_to);
      if (!scene) fail(spec.place, path + ".goto", "one of the scenes: " + sceneNames(), quote(*spec.go_to));
      out.scene = *scene;
    }
    return out;
  }

  Condition condition(const config::Place& place, const std::string& path, std::string_view text) const {
    static constexpr std::pair<std::string_view, Condition::Op> kOps[] = {
        {"==", Condition::Op::kEq}, {"!=", Condition::Op::kNe}, {"<=", Condition::Op::kLe},
        {">=", Condition::Op::kGe}, {"<", Condition::Op::kLt},  {">", Condition::Op::kGt}};
    const std::string_view expected = "\"VARIABLE OP VALUE\" with OP one of == != < <= > >=";
    for (const auto& [symbol, op] : kOps) {
      const std::size_t at = text.find(symbol);
      if (at == std::string_view::npos) continue;
      const std::string name(trim(text.substr(0, at)));
      std::string value(trim(text.substr(at + symbol.size())));
      if (name.empty() || value.empty()) fail(place, path, expected, quote(text));
      if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') &&
          value.back() == value.front()) {
        value = value.substr(1, value.size() - 2);
      }
      Condition out;
      out.variable = variable(place, path, name);
      out.op = op;
      out.text = value;
      if (script_.variables[out.variable].numeric) {
        const auto number = parseNumber(value);
        if (!number) fail(place, path, "a number to compare " + name + " with", quote(value));
        out.number = *number;
      } else if (op != Condition::Op::kEq && op != Condition::Op::kNe) {
        fail(place, path, "== or != for the text variable " + name, quote(std::string(symbol)));
      }
      return out;
    }
    fail(place, path, expected, quote(text));
  }

  Trigger trigger(const TriggerSpec& spec, const std::string& path, const config::Place& owner) const {
    Trigger out{};
    out.place = spec.place.line > 0 ? spec.place : owner;
    std::string present;
    if (spec.input) present += "input";
    if (spec.event) present += std::string(present.empty() ? "" : ", ") + "event";
    if (spec.after) present += std::string(present.empty() ? "" : ", ") + "after";
    if (present.empty() || present.find(',') != std::string::npos) {
      fail(out.place, path, "exactly one of input, event, after", present.empty() ? "none" : present);
    }
    if (spec.input) {
      out.kind = Trigger::Kind::kInput;
      out.pattern_text = *spec.input;
      if (spec.input->size() > kMaxPatternLength) {
        fail(spec.place, path + ".input",
             "a pattern of at most " + std::to_string(kMaxPatternLength) + " bytes",
             std::to_string(spec.input->size()) + " bytes");
      }
      RE2::Options options;
      options.set_case_sensitive(false);
      options.set_log_errors(false);
      auto pattern = std::make_shared<const RE2>(*spec.input, options);
      if (!pattern->ok()) {
        fail(spec.place, path + ".input", "a valid regular expression (RE2 syntax)", quote(*spec.input));
      }
      out.pattern = std::move(pattern);
    } else if (spec.event) {
      out.kind = Trigger::Kind::kEvent;
      out.event = *spec.event;
    } else {
      out.kind = Trigger::Kind::kTimer;
      out.after = *spec.after;
    }
    if (spec.guard) out.guard = condition(spec.place, path + ".if", *spec.guard);
    if (spec.actions.empty()) fail(spec.place, path + ".do", "at least one reaction", "none");
    for (std::size_t r = 0; r < spec.actions.size(); ++r) {
      out.actions.push_back(reaction(spec.actions[r], path + ".do[" + std::to_string(r) + "]", out.place));
    }
    return out;
  }

  const ScriptSpec& spec_;
  Script script_;
};

}  // namespace

Script compileScript(const ScriptSpec& spec, std::string_view source) {
  return Compiler(spec, source).compile();
}

Script loadScriptText(std::string_view text, std::string_view source) {
  return compileScript(config::loadText<ScriptSpec>(text, source), source);
}

Script loadScript(const std::filesystem::path& file) {
  return loadScriptText(config::readFile(file, kLoad), file.string());
}

}  // namespace mien::agent
