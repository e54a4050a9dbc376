#include "agent/serve/agent_services.h"

#include <chrono>

#include "emotion/personality.h"
#include "face/offline/arkit_fit.h"

namespace mien::agent::serve {

AgentServices::AgentServices(const ServeConfig& config, bool synchronous)
    : assets_(speech::loadShippedSpeechAssets()),
      visemes_(speech::loadShippedVisemeModel()),
      weight_maps_(face::offline::loadArkitFapRows(face::offline::shippedArkitFapFile()),
                   assets_.lipsync.visemes().targets()),
      synchronous_(synchronous) {
  if (config.emotion_model != "none") {
    model_.emplace(emotion::findModel(config.emotion_model));
    personality_ = emotion::findPersonality(config.personality, *model_);
  }
  // Warm up: the first synthesis of a voice loads its data (tens of ms), not the first client's.
  // A bad configured voice fails here, with espeak's own message.
  (void)speech::speak(espeak_, {.text = "Hello.", .voice = config.voice}, assets_, {}, config.fps);
  if (!synchronous_) worker_ = std::thread([this] { work(); });
}

AgentServices::~AgentServices() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    jobs_.clear();
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

SpeechResult AgentServices::synthesize(const SpeechRequest& request) {
  SpeechResult result;
  result.session = request.session;
  result.utterance = request.utterance;
  const auto start = std::chrono::steady_clock::now();
  try {
    if (request.transcript_only) {
      speech::Speech rendering;
      rendering.utterance = espeak_.synthesize(request.tts);
      result.speech = std::make_shared<const speech::Speech>(std::move(rendering));
    } else {
      result.speech = std::make_shared<const speech::Speech>(
          speech::speak(espeak_, request.tts, assets_, request.expression, request.fps));
    }
  } catch (const std::exception& error) {
    result.error = error.what();
  }
  result.synthesis_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

bool AgentServices::say(const SpeechRequest& request, SpeechDone done) {
  if (synchronous_) {
    done(synthesize(request));
    return true;
  }
  {
    const std::lock_guard lock(mutex_);
    // A session's new utterance replaces the one it was waiting for (Session ends that one,
    // "replaced", and drops its result): a job of the same session still queued goes, so that
    // the queue holds at most one utterance per session however far synthesis falls behind.
    if (!request.transcript_only) {
      std::erase_if(jobs_, [&](const std::pair<SpeechRequest, SpeechDone>& job) {
        return job.first.session == request.session && !job.first.transcript_only;
      });
    }
    jobs_.emplace_back(request, std::move(done));
  }
  wake_.notify_one();
  return true;
}

void AgentServices::work() {
  for (;;) {
    std::pair<SpeechRequest, SpeechDone> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (stopping_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job.second(synthesize(job.first));
  }
}

}  // namespace mien::agent::serve
