// The real speech and emotion behind `mien serve` sessions: SessionHooks with espeak-ng
// (speech::EspeakEngine, through speech::speak), the assets and viseme model of live audio, and an emotion
// model and personality from emotion/, and the shipped ARKit map of weight frames
// (config/faces/arkit_faps.yaml). Synthesis runs on one worker thread (espeak-ng is one mutex-guarded
// engine per process anyway), so the server's loop never waits for it; results come back through each
// request's SpeechDone (a live transcript's rendering too: SpeechRequest::transcript_only). A
// session's utterance still queued when the same session asks for another is dropped, its
// SpeechDone never called (the session has replaced it and would ignore its result), so the
// queue holds at most one utterance (and its live transcripts) per session. The stdin/stdout
// mode uses it synchronously.
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "agent/serve/session.h"
#include "emotion/model.h"
#include "speech/espeak_engine.h"
#include "speech/speak.h"

namespace mien::agent::serve {

class AgentServices final : public SessionHooks {
 public:
  // Loads the shipped speech assets, initialises espeak-ng and loads config.emotion_model ("none":
  // no engine) with config.personality. Throws InputError for a bad model or personality,
  // RuntimeError when espeak-ng's data is missing.
  AgentServices(const ServeConfig& config, bool synchronous);
  ~AgentServices() override;  // finishes the job in progress, drops the others
  AgentServices(const AgentServices&) = delete;
  AgentServices& operator=(const AgentServices&) = delete;

  bool say(const SpeechRequest& request, SpeechDone done) override;
  const emotion::Model* emotionModel() const override { return model_ ? &*model_ : nullptr; }
  std::span<const double> personality() const override { return personality_; }
  const speech::SpeechAssets* speechAssets() const override { return &assets_; }
  const speech::VisemeModel* visemeModel() const override { return &visemes_; }
  speech::ExpressionInput speakingExpression(const emotion::Engine& engine) const override {
    return speakingExpressionOf(engine, assets_.articulation);
  }
  const WeightMaps* weightMaps() const override { return &weight_maps_; }

  // Synthesises and animates `request` now (what the worker runs). Never throws: a failure is
  // the result's error text.
  SpeechResult synthesize(const SpeechRequest& request);

 private:
  void work();

  speech::SpeechAssets assets_;
  speech::VisemeModel visemes_;  // the audio-only recogniser of say_audio
  WeightMaps weight_maps_;       // the shipped ARKit map and the visemes' ARKit weights
  speech::EspeakEngine espeak_;
  std::optional<emotion::Model> model_;
  std::vector<double> personality_;
  bool synchronous_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::pair<SpeechRequest, SpeechDone>> jobs_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace mien::agent::serve
