// The emotion engine (emotion/engine.h) as the timeline's emotion port, and `--emotion` impulses.
// Shared by `mien say` (agent/cli_say.cpp) and `mien view` (agent/cli_view.cpp).
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "agent/timeline.h"
#include "emotion/engine.h"

namespace mien::agent {

// Valence and arousal come from the mood axes named pleasure/arousal (PAD) or good_bad, when the
// model has them (else 0). advance() and expression() allocate nothing.
class EngineEmotion final : public EmotionPort {
 public:
  explicit EngineEmotion(emotion::Engine& engine);

  void advance(double dt) override { engine_.advance(dt); }
  void expression(LayerFrame& out) const override;
  float valence() const override { return axis(valence_); }
  float arousal() const override { return axis(arousal_); }

 private:
  static int firstOf(const emotion::Model& model, std::initializer_list<std::string_view> names);
  float axis(int index) const {
    return index < 0 ? 0.0f : static_cast<float>(engine_.mood()[static_cast<std::size_t>(index)]);
  }

  emotion::Engine& engine_;
  int valence_, arousal_;
  mutable emotion::FapVector faps_{};
};

// "joy=0.7,surprise=0.3" (or "joy", intensity 1), one or more arguments -> an impulse per emotion
// of `model`. Throws InputError "<where>(): --emotion ITEM, expected an emotion of model M (names)
// but got ..." or "... expected an intensity in [0, 1] but got ...".
std::vector<float> parseImpulses(const std::vector<std::string>& arguments, const emotion::Model& model,
                                 std::string_view where);

}  // namespace mien::agent
