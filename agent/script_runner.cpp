// The dialogue-script interpreter (ScriptRunner) and the file watcher (ScriptWatcher) of
// agent/script.h; loading and validation are in script.cpp.
#include <algorithm>
#include <cmath>

#include <re2/re2.h>

#include "agent/script.h"
#include "config/error.h"

namespace mien::agent {

ScriptRunner::ScriptRunner(std::shared_ptr<const Script> script, ScriptHost& host)
    : script_(std::move(script)), host_(host) {
  for (const Variable& variable : script_->variables) values_.push_back(variable.initial);
  scene_ = script_->start;
}

const std::string& ScriptRunner::scene() const {
  return script_->scenes[scene_].name;
}

std::string ScriptRunner::variable(std::string_view name) const {
  const auto found = script_->findVariable(name);
  return found ? values_[*found] : std::string();
}

void ScriptRunner::start() {
  enter(script_->start);
  run();
}

void ScriptRunner::enter(std::size_t scene) {
  scene_ = scene;
  idle_ = 0.0;
  timer_fired_.assign(script_->scenes[scene].triggers.size(), false);
  queue_.clear();
  next_ = 0;
  for (const Reaction& reaction : script_->scenes[scene].on_enter) queue_.push_back(&reaction);
}

bool ScriptRunner::holds(const Condition& condition) const {
  const std::string& value = values_[condition.variable];
  using Op = Condition::Op;
  if (script_->variables[condition.variable].numeric) {
    const double left = parseNumber(value).value_or(0.0);
    const double right = condition.number;
    switch (condition.op) {
      case Op::kEq:
        return left == right;
      case Op::kNe:
        return left != right;
      case Op::kLt:
        return left < right;
      case Op::kLe:
        return left <= right;
      case Op::kGt:
        return left > right;
      case Op::kGe:
        return left >= right;
    }
  }
  return condition.op == Op::kEq ? value == condition.text : value != condition.text;
}

bool ScriptRunner::fire(const Trigger& trigger) {
  if (trigger.guard && !holds(*trigger.guard)) return false;
  for (const Reaction& reaction : trigger.actions) queue_.push_back(&reaction);
  run();
  return true;
}

bool ScriptRunner::input(std::string_view text) {
  for (const Trigger& trigger : script_->scenes[scene_].triggers) {
    if (trigger.kind != Trigger::Kind::kInput || !RE2::PartialMatch(text, *trigger.pattern)) continue;
    if (trigger.guard && !holds(*trigger.guard)) continue;
    idle_ = 0.0;
    std::fill(timer_fired_.begin(), timer_fired_.end(), false);
    return fire(trigger);
  }
  return false;
}

bool ScriptRunner::raise(std::string_view event) {
  for (const Trigger& trigger : script_->scenes[scene_].triggers) {
    if (trigger.kind != Trigger::Kind::kEvent || trigger.event != event) continue;
    if (trigger.guard && !holds(*trigger.guard)) continue;
    idle_ = 0.0;
    std::fill(timer_fired_.begin(), timer_fired_.end(), false);
    return fire(trigger);
  }
  return false;
}

void ScriptRunner::advance(double dt) {
  if (!(dt > 0.0)) return;
  if (blocked_ > 0.0) {
    blocked_ = std::max(0.0, blocked_ - dt);
    if (blocked_ == 0.0) run();
    return;
  }
  run();
  if (busy()) return;
  idle_ += dt;
  const auto& triggers = script_->scenes[scene_].triggers;
  for (std::size_t t = 0; t < triggers.size() && !busy(); ++t) {
    if (triggers[t].kind != Trigger::Kind::kTimer || timer_fired_[t] || idle_ < triggers[t].after) continue;
    if (triggers[t].guard && !holds(*triggers[t].guard)) continue;
    timer_fired_[t] = true;
    fire(triggers[t]);
  }
}

void ScriptRunner::run() {
  for (std::size_t budget = kMaxReactionsPerStep; blocked_ <= 0.0 && next_ < queue_.size(); --budget) {
    if (budget == 0) {
      ++overruns_;
      return;
    }
    const Reaction& reaction = *queue_[next_++];
    switch (reaction.kind) {
      case Reaction::Kind::kSay: {
        // Substitute variables, moving each mark by the growth of the text before it.
        MarkedText utterance;
        utterance.marks = reaction.say.marks;
        std::size_t mark = 0;
        const std::string& text = reaction.say.text;
        for (std::size_t i = 0; i <= text.size(); ++i) {
          while (mark < utterance.marks.size() && reaction.say.marks[mark].offset == i) {
            utterance.marks[mark++].offset = utterance.text.size();
          }
          if (i == text.size()) break;
          const std::size_t close = text[i] == '{' ? text.find('}', i) : std::string::npos;
          if (close == std::string::npos) {
            utterance.text.push_back(text[i]);
            continue;
          }
          utterance.text += variable(std::string_view(text).substr(i + 1, close - i - 1));
          while (mark < utterance.marks.size() && reaction.say.marks[mark].offset <= close) {
            utterance.marks[mark++].offset = utterance.text.size();
          }
          i = close;
        }
        blocked_ = std::max(0.0, host_.say(utterance));
        break;
      }
      case Reaction::Kind::kEvent:
        host_.event(reaction.event);
        break;
      case Reaction::Kind::kExpression:
        host_.expression(reaction.expression);
        break;
      case Reaction::Kind::kGesture:
        host_.gesture(reaction.gesture);
        break;
      case Reaction::Kind::kWait:
        blocked_ = reaction.seconds;
        break;
      case Reaction::Kind::kSet:
        values_[reaction.variable] = reaction.value;
        break;
      case Reaction::Kind::kAdd: {
        const double value = parseNumber(values_[reaction.variable]).value_or(0.0) + reaction.number;
        values_[reaction.variable] = numberText(value);
        break;
      }
      case Reaction::Kind::kGoto:
        enter(reaction.scene);
        break;
    }
  }
  if (next_ >= queue_.size()) {
    queue_.clear();
    next_ = 0;
  }
}

void ScriptRunner::replace(std::shared_ptr<const Script> script) {
  std::vector<std::string> values;
  for (const Variable& variable : script->variables) {
    const auto old = script_->findVariable(variable.name);
    const bool keep = old && script_->variables[*old].numeric == variable.numeric;
    values.push_back(keep ? values_[*old] : variable.initial);
  }
  const auto kept = script->findScene(scene());
  queue_.clear();
  next_ = 0;
  blocked_ = 0.0;
  script_ = std::move(script);
  values_ = std::move(values);
  if (kept) {
    scene_ = *kept;
    timer_fired_.assign(script_->scenes[scene_].triggers.size(), false);
  } else {
    start();
  }
}

void ScriptRunner::endWait() {
  blocked_ = 0.0;
  run();
}

ScriptRunner::State ScriptRunner::state() const {
  State out{scene(), {}};
  for (std::size_t v = 0; v < script_->variables.size(); ++v)
    out.variables.emplace_back(script_->variables[v].name, values_[v]);
  return out;
}

void ScriptRunner::restore(const State& state, std::string_view source) {
  constexpr std::string_view kRestore = "agent::ScriptRunner::restore";
  const auto fail = [&](const std::string& field, std::string_view expected, std::string_view got) {
    throw InputError(errorText(kRestore, std::string(source) + ": " + field, expected, got));
  };
  const auto scene = script_->findScene(state.scene);
  if (!scene) {
    fail("script.scene",
         "one of the scenes of " + script_->source + ": " + joinNames(script_->scenes, &Scene::name),
         quote(state.scene));
  }
  std::vector<std::string> values = values_;
  for (std::size_t v = 0; v < values.size(); ++v) values[v] = script_->variables[v].initial;
  for (const auto& [name, value] : state.variables) {
    const auto found = script_->findVariable(name);
    if (!found) {
      const std::string names = joinNames(script_->variables, &Variable::name);
      fail("script.variables." + name,
           "a variable of " + script_->source + " (" + (names.empty() ? "none declared" : names) + ")",
           quote(name));
    }
    if (script_->variables[*found].numeric && !parseNumber(value))
      fail("script.variables." + name, "a number (a numeric variable)", quote(value));
    values[*found] = value;
  }
  values_ = std::move(values);
  scene_ = *scene;
  queue_.clear();
  next_ = 0;
  blocked_ = 0.0;
  idle_ = 0.0;
  timer_fired_.assign(script_->scenes[scene_].triggers.size(), false);
}

// --- watcher ------------------------------------------------------------------------------------

ScriptWatcher::ScriptWatcher(std::filesystem::path file) : file_(std::move(file)) {
  current_ = std::make_shared<const Script>(loadScript(file_));
  std::error_code ignored;
  stamp_ = std::filesystem::last_write_time(file_, ignored);
  size_ = std::filesystem::file_size(file_, ignored);
}

std::shared_ptr<const Script> ScriptWatcher::poll() {
  std::error_code failed;
  const auto stamp = std::filesystem::last_write_time(file_, failed);
  if (failed) {
    error_ = errorText("agent::ScriptWatcher::poll", "cannot stat " + file_.string(), "a readable file",
                       failed.message());
    return nullptr;
  }
  const auto size = std::filesystem::file_size(file_, failed);
  if (stamp == stamp_ && size == size_) return nullptr;
  stamp_ = stamp;
  size_ = size;
  try {
    current_ = std::make_shared<const Script>(loadScript(file_));
    error_.clear();
    return current_;
  } catch (const InputError& error) {
    error_ = error.what();
    return nullptr;
  }
}

}  // namespace mien::agent
