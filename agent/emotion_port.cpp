#include "agent/emotion_port.h"

#include "config/error.h"

namespace mien::agent {

void compileAppraisal(const NamedEvent& named, std::string_view prospect, std::string_view agent,
                      std::string_view goal, const emotion::Model& model, std::vector<std::string>& goals,
                      std::string_view where, CompiledAppraisal& out) {
  out.event = {};
  out.impulses.assign(model.emotionCount(), 0.0f);
  bool any_impulse = false;
  for (const auto& [key, value] : named.values) {
    int variable = -1;
    for (std::size_t v = 0; v < emotion::kVariableNames.size(); ++v) {
      if (emotion::kVariableNames[v] == key) variable = static_cast<int>(v);
    }
    if (variable >= 0) {
      const auto kind = static_cast<emotion::Variable>(variable);
      const bool unipolar = kind == emotion::Variable::kLikelihood || kind == emotion::Variable::kImportance;
      const double lo = unipolar ? 0.0 : -1.0;
      if (!(value >= lo && value <= 1.0)) {
        throw InputError(errorText(where, "values." + key, "a number in [" + numberText(lo) + ", 1]",
                                   numberText(value)));
      }
      out.event.set(kind, static_cast<float>(value));
      continue;
    }
    const int emotion_index = model.emotionIndex(key);
    if (emotion_index < 0) {
      const std::string known = joinNames(emotion::kVariableNames) + ", " + joinNames(model.emotion_names);
      throw InputError(errorText(where, "values." + key,
                                 "an appraisal variable or an emotion of model " + model.name + " (" + known + ")",
                                 quote(key)));
    }
    if (!(value >= -1.0 && value <= 1.0)) {
      throw InputError(errorText(where, "values." + key, "an impulse in [-1, 1]", numberText(value)));
    }
    out.impulses[static_cast<std::size_t>(emotion_index)] += static_cast<float>(value);
    any_impulse = true;
  }
  bool known_prospect = false;
  for (std::size_t p = 0; p < emotion::kProspectNames.size(); ++p) {
    if (emotion::kProspectNames[p] != prospect) continue;
    out.event.prospect = static_cast<emotion::ProspectState>(p);
    known_prospect = true;
  }
  if (!known_prospect) {
    throw InputError(errorText(where, "prospect", "none, pending, confirmed or disconfirmed", quote(prospect)));
  }
  bool known_agent = false;
  for (std::size_t a = 0; a < emotion::kAgentNames.size(); ++a) {
    if (emotion::kAgentNames[a] != agent) continue;
    out.event.agent = static_cast<emotion::AgentRole>(a);
    known_agent = true;
  }
  if (!known_agent) throw InputError(errorText(where, "agent", "none, self or other", quote(agent)));
  if (out.event.prospect != emotion::ProspectState::kNone && goal.empty()) {
    throw InputError(errorText(where, "goal", "a goal for prospect " + std::string(prospect), "none"));
  }
  if (!goal.empty()) {
    std::size_t id = 0;
    while (id < goals.size() && goals[id] != goal) ++id;
    if (id == goals.size()) goals.emplace_back(goal);
    out.event.goal = static_cast<std::int32_t>(id);
  }
  if (any_impulse) out.event.impulses = out.impulses;
}

}  // namespace mien::agent
