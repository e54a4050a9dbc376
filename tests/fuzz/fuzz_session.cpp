// Client messages of `mien serve` (agent/serve/session.h): the input is JSON lines, each handed to
// Session::handle of one new session that runs the shipped quiz script with the real agent services
// (espeak-ng speech, synchronous, and the default OCC emotion model), two frames ticked after each;
// a synthesis is made once for the same request and remembered (RememberingHooks): the start
// scene's greeting, the same in every input, and the `say`s of inputs that differ elsewhere.
// Bounded per input: the first 16 lines. A finding besides the sanitizers' is a handle() that throws
// or a reply other than one JSON object of type ok, state, stats or error, whose error text is in mien's
// wording (agent/docs/protocol.md) rather than a library's.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/serve/agent_services.h"
#include "agent/serve/session.h"
#include "config/paths.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using mien::agent::serve::AgentServices;
using mien::agent::serve::ServeConfig;
using mien::agent::serve::Session;

constexpr int kMaxMessages = 16;

[[noreturn]] void finding(std::string_view what, std::string_view reply) {
  std::fprintf(stderr, "fuzz_session: %.*s: %.*s\n", static_cast<int>(what.size()), what.data(),
               static_cast<int>(reply.size()), reply.data());
  std::abort();
}

// `reply` answers `line`.
void checkReply(const std::string& reply, std::string_view line) {
  const nlohmann::json parsed = nlohmann::json::parse(reply, nullptr, false);
  if (!parsed.is_object() || !parsed.contains("type") || !parsed["type"].is_string())
    finding("a reply that is not a JSON object with a type", reply);
  const std::string type = parsed["type"].get<std::string>();
  if (type == "error") {
    const auto* error = parsed.contains("error") ? parsed["error"].get_ptr<const std::string*>() : nullptr;
    // "agent::Session::handle(): FIELD, expected ... but got ..." (or the marks' and appraisal's
    // own module::function()), never a library's text nor the internal-error fallback. An error
    // names the client's keys and values, so a text the message itself holds is an echo of it
    // (libFuzzer learns the strings searched for here, and puts them into keys), as written or as
    // JSON escapes.
    const auto has = [&](std::string_view part) { return error->find(part) != std::string::npos; };
    const nlohmann::json message = nlohmann::json::parse(line, nullptr, false);
    const std::string decoded = message.is_discarded() ? std::string() : message.dump();  // \u0069 as i
    const auto leaks = [&](std::string_view part) {
      return has(part) && line.find(part) == std::string_view::npos &&
             decoded.find(part) == std::string::npos;
    };
    if (!error || !error->starts_with("agent::") || !has("(): ") || !has(", expected ") ||
        !has(" but got ") || leaks("an internal error (please report the message)") ||
        leaks("json.exception"))
      finding("an error reply outside mien's wording", reply);
  } else if (type != "ok" && type != "state" && type != "stats") {
    finding("a reply of an unknown type", reply);
  }
}

// The agent services, with a memo of the last kRemembered syntheses: a request equal to one of
// them (text, SSML, voice, rate, pitch, the expression it starts under, frame rate, transcript or
// not) gets the same speech again, as espeak-ng would make it (its synthesis of a request is the
// same every time). Every input's new session enters the quiz's start scene, whose greeting is then
// synthesised once rather than per input, and so is a `say` that libFuzzer's mutations of the other
// lines of an input leave as it was; every other `say` is synthesised.
class RememberingHooks final : public mien::agent::serve::SessionHooks {
 public:
  explicit RememberingHooks(AgentServices& services) : services_(services) {}
  bool say(const mien::agent::serve::SpeechRequest& request, mien::agent::serve::SpeechDone done) override {
    const auto memo =
        std::find_if(memos_.begin(), memos_.end(), [&](const Memo& m) { return same(request, m.request); });
    if (memo != memos_.end()) {
      std::rotate(memos_.begin(), memo, memo + 1);  // most recent first
      mien::agent::serve::SpeechResult result = memos_.front().result;
      result.session = request.session;
      result.utterance = request.utterance;
      done(std::move(result));
      return true;
    }
    return services_.say(request, [this, request, done](mien::agent::serve::SpeechResult result) {
      if (memos_.size() == kRemembered) memos_.pop_back();
      memos_.push_front({request, result});
      done(std::move(result));
    });
  }
  const mien::emotion::Model* emotionModel() const override { return services_.emotionModel(); }
  std::span<const double> personality() const override { return services_.personality(); }
  const mien::speech::SpeechAssets* speechAssets() const override { return services_.speechAssets(); }
  const mien::speech::VisemeModel* visemeModel() const override { return services_.visemeModel(); }
  mien::speech::ExpressionInput speakingExpression(const mien::emotion::Engine& engine) const override {
    return services_.speakingExpression(engine);
  }
  const mien::agent::serve::WeightMaps* weightMaps() const override { return services_.weightMaps(); }

 private:
  static constexpr std::size_t kRemembered = 32;
  struct Memo {
    mien::agent::serve::SpeechRequest request;
    mien::agent::serve::SpeechResult result;
  };
  static bool same(const mien::agent::serve::SpeechRequest& a, const mien::agent::serve::SpeechRequest& b) {
    return a.tts.text == b.tts.text && a.tts.ssml == b.tts.ssml && a.tts.voice == b.tts.voice &&
           a.tts.rate == b.tts.rate && a.tts.pitch == b.tts.pitch && a.fps == b.fps &&
           a.transcript_only == b.transcript_only && a.expression.faps == b.expression.faps &&
           a.expression.jaw_scale == b.expression.jaw_scale &&
           a.expression.lip_tension == b.expression.lip_tension;
  }
  AgentServices& services_;
  std::deque<Memo> memos_;  // the most recent first
};

// Built once, before the first input: the server's configuration, its agent services (the
// espeak-ng voice, the OCC model) and the quiz script.
const ServeConfig* config = nullptr;
RememberingHooks* hooks = nullptr;
std::shared_ptr<const mien::agent::Script> script;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  config = new ServeConfig();
  hooks = new RememberingHooks(*new AgentServices(*config, true));
  script = std::make_shared<const mien::agent::Script>(
      mien::agent::loadScript(mien::config::shippedConfigDir() / "scripts" / "quiz.yaml"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Session session(*config, 1, hooks, script);
  std::string_view rest = mien::fuzz::text(data, size);
  for (int n = 0; n < kMaxMessages && !rest.empty(); ++n) {
    const std::size_t end = rest.find('\n');
    const std::string_view line = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
    std::string reply;
    try {
      reply = session.handle(line);
    } catch (...) {
      finding("handle() threw", line);
    }
    checkReply(reply, line);
    for (int frame = 0; frame < 2; ++frame) session.tick();
    session.outbox().clear();
  }
  return 0;
}
