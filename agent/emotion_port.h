// mien::emotion seen from the agent: an emotion::Engine as the timeline's EmotionPort, and the
// protocol's and scripts' appraisal events (agent::AppraisalEvent: a name and named values)
// translated into the engine's events. Used by `mien say` and by `mien serve` sessions.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "agent/script.h"
#include "agent/timeline.h"
#include "emotion/engine.h"

namespace mien::agent {

// The emotion engine as the timeline's emotion port: advance() runs Ω, expression() writes the
// engine's expression FAPs, valence and arousal are the mood axes named pleasure (or good_bad)
// and arousal, when the model has them (0 otherwise). Allocation-free per frame.
class EngineEmotion final : public EmotionPort {
 public:
  explicit EngineEmotion(emotion::Engine& engine);

  void advance(double dt) override { engine_.advance(dt); }
  void expression(LayerFrame& out) const override;
  float valence() const override { return axis(valence_); }
  float arousal() const override { return axis(arousal_); }
  // Mood-axis indices of valence and arousal, or -1 when the model has none.
  int valenceAxis() const { return valence_; }
  int arousalAxis() const { return arousal_; }

 private:
  float axis(int index) const;

  emotion::Engine& engine_;
  int valence_, arousal_;
  mutable emotion::FapVector faps_{};
};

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
void compileAppraisal(const AppraisalEvent& named, std::string_view prospect, std::string_view agent,
                      std::string_view goal, const emotion::Model& model, std::vector<std::string>& goals,
                      std::string_view where, CompiledAppraisal& out);

}  // namespace mien::agent
