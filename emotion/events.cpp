#include "emotion/events.h"

#include <algorithm>

#include "config/error.h"
#include "emotion/names.h"

namespace mien::emotion {
namespace {

constexpr std::string_view kProspects[] = {"none", "pending", "confirmed", "disconfirmed"};
constexpr std::string_view kAgents[] = {"none", "self", "other"};

// What earlier events of the log being loaded established (times, pending goals, relations).
struct LogScope {
  const EventLogConfig* log = nullptr;
  double last_time = 0;
  std::size_t index = 0;
  std::vector<std::string> pending_goals;
};
thread_local LogScope* t_log = nullptr;

}  // namespace

void EventConfig::describe(config::Schema& s) {
  const config::FieldOptions bipolar{.min = -1.0, .max = 1.0};
  const config::FieldOptions unipolar{.min = 0.0, .max = 1.0};
  s.field("time", time, "Seconds from the start.", {.min = 0.0, .required = true});
  s.field("label", label, "Shown at the event marker of plots.");
  s.field("desirability", desirability, "Desirability of the event for self.", bipolar);
  s.field("desirability_for_other", desirability_for_other, "Desirability of the event for the other agent.",
          bipolar);
  s.field("likelihood", likelihood, "Likelihood of a pending prospect.", unipolar);
  s.field("importance", importance, "Importance of the goal (1 when absent).", unipolar);
  s.field("praiseworthiness", praiseworthiness, "Praiseworthiness of the acting agent's action.", bipolar);
  s.field("appealingness", appealingness, "Appealingness of an object.", bipolar);
  s.field("liking", liking, "Liking of the other agent (else its relation).", bipolar);
  s.field("prospect", prospect, "Prospect state of the goal.", {.choices = kProspects});
  s.field("goal", goal, "Goal the prospect is about (required with a prospect).");
  s.field("agent", agent, "Who acted: none, self or other.", {.choices = kAgents});
  s.field("other", other, "The other agent (a key of relations).");
  s.field("impulses", impulses, "Direct influence, emotion -> value, skipping appraisal.", bipolar);
  if (!s.loading()) return;
  names::checkKeys(s, impulses, "impulses", names::Kind::kEmotion);
  s.check(prospect == "none" || !goal.empty(), "goal", "a goal for prospect " + prospect, "none");
  s.check(prospect != "none" || goal.empty(), "prospect",
          "pending, confirmed or disconfirmed for goal " + quote(goal), "none");
  if (!t_log) return;
  s.check(time >= t_log->last_time, "time", "times in order, at least " + numberText(t_log->last_time),
          numberText(time));
  t_log->last_time = time;
  if (!other.empty() && !liking) {
    bool known = false;
    for (const auto& [name, value] : t_log->log->relations) known = known || name == other;
    s.check(known, "other", "an agent of relations or a liking", quote(other));
  }
  auto& pending = t_log->pending_goals;
  const bool was_pending = std::find(pending.begin(), pending.end(), goal) != pending.end();
  if (prospect == "pending" && !was_pending) pending.push_back(goal);
  if (prospect == "confirmed" || prospect == "disconfirmed") {
    s.check(was_pending, "goal", "a goal made pending by an earlier event", quote(goal));
    std::erase(pending, goal);
  }
}

void EventLogConfig::describe(config::Schema& s) {
  s.field("description", description, "What happens in this log.");
  s.field("relations", relations, "Liking of each other agent, name -> value in [-1, 1].",
          {.min = -1.0, .max = 1.0});
  LogScope scope{.log = this};
  LogScope* previous = t_log;
  if (s.loading()) t_log = &scope;
  try {
    s.field("events", events, "The events, in time order.");
  } catch (...) {
    t_log = previous;
    throw;
  }
  t_log = previous;
}

EventLog compileEvents(const EventLogConfig& config, const Model& model) {
  EventLog log;
  const std::size_t m = model.emotionCount();
  std::size_t with_impulses = 0;
  for (const EventConfig& item : config.events) with_impulses += item.impulses.empty() ? 0 : 1;
  log.impulse_storage.assign(with_impulses * m, 0.0f);
  std::size_t slot = 0;
  for (const EventConfig& item : config.events) {
    TimedEvent timed;
    timed.time = item.time;
    AppraisalEvent& event = timed.event;
    auto put = [&](Variable variable, const std::optional<double>& value) {
      if (value) event.set(variable, static_cast<float>(*value));
    };
    put(Variable::kDesirability, item.desirability);
    put(Variable::kDesirabilityForOther, item.desirability_for_other);
    put(Variable::kLikelihood, item.likelihood);
    put(Variable::kImportance, item.importance);
    put(Variable::kPraiseworthiness, item.praiseworthiness);
    put(Variable::kAppealingness, item.appealingness);
    put(Variable::kLiking, item.liking);
    if (!item.liking && !item.other.empty()) {
      for (const auto& [name, value] : config.relations) {
        if (name == item.other) event.set(Variable::kLiking, static_cast<float>(value));
      }
    }
    for (std::size_t p = 0; p < kProspectNames.size(); ++p) {
      if (kProspectNames[p] == item.prospect) event.prospect = static_cast<ProspectState>(p);
    }
    for (std::size_t a = 0; a < kAgentNames.size(); ++a) {
      if (kAgentNames[a] == item.agent) event.agent = static_cast<AgentRole>(a);
    }
    if (!item.goal.empty()) {
      int id = names::indexOf(log.goal_names, item.goal);
      if (id < 0) {
        id = static_cast<int>(log.goal_names.size());
        log.goal_names.push_back(item.goal);
      }
      event.goal = id;
    }
    if (!item.impulses.empty()) {
      float* values = log.impulse_storage.data() + slot * m;
      for (const auto& [name, value] : item.impulses) {
        const int index = model.emotionIndex(name);
        if (index >= 0) values[index] = static_cast<float>(value);
      }
      event.impulses = std::span<const float>(values, m);
      ++slot;
    }
    log.events.push_back(timed);
    log.labels.push_back(item.label);
  }
  return log;
}

EventLog eventsFromText(std::string_view text, std::string_view source, const Model& model) {
  names::Scope scope(model, true);
  EventLogConfig config;
  config::loadNode(config::parseYaml(text, source), source, "", config);
  return compileEvents(config, model);
}

EventLog loadEvents(const std::filesystem::path& file, const Model& model) {
  return eventsFromText(config::readFile(file, "emotion::loadEvents"), file.string(), model);
}

}  // namespace mien::emotion
