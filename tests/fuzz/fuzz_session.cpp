// Client messages of `mien serve` (agent/serve/session.h): the input is JSON lines, each handed to
// Session::handle of one new session that runs the shipped quiz script with the real agent services
// (espeak-ng speech, synchronous, and the default OCC emotion model), two frames ticked after each.
// Bounded per input: the first 16 lines. A finding besides the sanitizers' is a handle() that throws
// or a reply other than one JSON object of type ok, state or error, whose error text is in mien's
// wording (agent/docs/protocol.md) rather than a library's.
#include <cstdio>
#include <cstdlib>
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

void checkReply(const std::string& reply) {
  const nlohmann::json parsed = nlohmann::json::parse(reply, nullptr, false);
  if (!parsed.is_object() || !parsed.contains("type") || !parsed["type"].is_string())
    finding("a reply that is not a JSON object with a type", reply);
  const std::string type = parsed["type"].get<std::string>();
  if (type == "error") {
    const auto* error = parsed.contains("error") ? parsed["error"].get_ptr<const std::string*>() : nullptr;
    // "agent::Session::handle(): FIELD, expected ... but got ..." (or the marks' and appraisal's
    // own module::function()), never a library's text nor the internal-error fallback.
    const auto has = [&](std::string_view part) { return error->find(part) != std::string::npos; };
    if (!error || !error->starts_with("agent::") || !has("(): ") || !has(", expected ") ||
        !has(" but got ") || has("internal error") || has("json.exception"))
      finding("an error reply outside mien's wording", reply);
  } else if (type != "ok" && type != "state") {
    finding("a reply of an unknown type", reply);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ServeConfig config;
  static AgentServices services(config, true);
  static const auto script = std::make_shared<const mien::agent::Script>(
      mien::agent::loadScript(mien::config::shippedConfigDir() / "scripts" / "quiz.yaml"));
  Session session(config, 1, &services, script);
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
    checkReply(reply);
    for (int frame = 0; frame < 2; ++frame) session.tick();
    session.outbox().clear();
  }
  return 0;
}
