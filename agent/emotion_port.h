// The protocol's appraisal events (agent::NamedEvent: a name and named values, plus a prospect,
// a goal and the acting agent) translated into emotion::Engine events, for `mien serve` sessions.
// (The emotion port, EngineEmotion, is in agent/live_agent.h.)
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "agent/script.h"
#include "emotion/engine.h"

namespace mien::agent {

// An engine event compiled from a named event: each value's key is an appraisal variable
// (desirability, desirability_for_other, likelihood, importance, praiseworthiness,
// appealingness, liking; ranges as in emotion/events.h) or an emotion of the model (a direct
// impulse in [-1, 1]). `prospect` (none, pending, confirmed, disconfirmed), `agent` (none, self,
// other) and `goal` (any name; the same name is the same prospect) as in event logs.
// Owns the impulses its event's span points to: keep it alive while the event is used.
struct CompiledAppraisal {
  emotion::AppraisalEvent event;
  std::vector<float> impulses;
  CompiledAppraisal() = default;
  CompiledAppraisal(const CompiledAppraisal&) = delete;
  CompiledAppraisal& operator=(const CompiledAppraisal&) = delete;
};

// Throws InputError `where(): values.KEY, expected ... but got ...` for an unknown key or a value
// out of range. `goals` maps goal names to ids; new names are appended.
void compileAppraisal(const NamedEvent& named, std::string_view prospect, std::string_view agent,
                      std::string_view goal, const emotion::Model& model, std::vector<std::string>& goals,
                      std::string_view where, CompiledAppraisal& out);

}  // namespace mien::agent
