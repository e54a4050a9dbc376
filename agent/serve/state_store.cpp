#include "agent/serve/state_store.h"

#include <hiredis/hiredis.h>
#include <sys/time.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string_view>
#include <vector>

#include "config/error.h"

namespace mien::agent::serve {

std::filesystem::path snapshotPath(const std::filesystem::path& dir, std::uint64_t session) {
  return dir / ("session-" + std::to_string(session) + ".json");
}

void writeSnapshot(const std::filesystem::path& dir, std::uint64_t session, const std::string& json) {
  const std::filesystem::path target = snapshotPath(dir, session);
  std::filesystem::path temporary = target;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << json << "\n";
    out.flush();
    if (!out) {
      throw RuntimeError(errorText("agent::writeSnapshot", "cannot write " + temporary.string(),
                                   "a writable state directory", std::strerror(errno)));
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, target, error);  // atomic: a reader sees the old or the new file
  if (error) {
    throw RuntimeError(errorText("agent::writeSnapshot", "cannot rename " + temporary.string(),
                                 "a writable state directory", error.message()));
  }
}

namespace {

std::optional<std::uint64_t> decimal(std::string_view text) {
  if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string_view::npos)
    return {};
  return std::stoull(std::string(text));
}

class DirectoryStore final : public StateStore {
 public:
  explicit DirectoryStore(std::filesystem::path dir) : dir_(std::move(dir)) {
    std::error_code error;
    std::filesystem::create_directories(dir_, error);
    if (!std::filesystem::is_directory(dir_, error)) {
      throw RuntimeError(
          errorText("agent::Server", "state_dir", "a directory it can create or use", dir_.string()));
    }
    // New sessions never reuse the number of one that may still resume.
    for (const auto& entry : std::filesystem::directory_iterator(dir_, error)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("session-", 0) != 0 || entry.path().extension() != ".json") continue;
      if (const auto number = decimal(std::string_view(name).substr(8, name.size() - 8 - 5)))
        next_ = std::max(next_, *number + 1);
    }
  }
  void save(std::uint64_t session, const std::string& json) override { writeSnapshot(dir_, session, json); }
  std::optional<std::string> load(std::uint64_t session) override {
    std::ifstream in(snapshotPath(dir_, session), std::ios::binary);
    if (!in) return {};
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  bool contains(std::uint64_t session) override {
    std::error_code error;
    return std::filesystem::is_regular_file(snapshotPath(dir_, session), error);
  }
  std::uint64_t newSession() override { return next_++; }
  std::string source(std::uint64_t session) const override { return snapshotPath(dir_, session).string(); }

 private:
  std::filesystem::path dir_;
  std::uint64_t next_ = 1;
};

constexpr timeval kRedisTimeout{2, 0};

class RedisStore final : public StateStore {
 public:
  RedisStore(std::string url, std::string host, int port)
      : url_(std::move(url)), host_(std::move(host)), port_(port) {
    (void)command({"PING"});
  }
  ~RedisStore() override {
    if (context_) redisFree(context_);
  }
  void save(std::uint64_t session, const std::string& json) override {
    (void)command({"SET", key(session), json});
  }
  std::optional<std::string> load(std::uint64_t session) override {
    const Reply reply = command({"GET", key(session)});
    if (reply->type != REDIS_REPLY_STRING) return {};
    return std::string(reply->str, reply->len);
  }
  bool contains(std::uint64_t session) override {
    const Reply reply = command({"EXISTS", key(session)});
    return reply->type == REDIS_REPLY_INTEGER && reply->integer > 0;
  }
  std::uint64_t newSession() override {
    const Reply reply = command({"INCR", "mien:next_session"});
    if (reply->type != REDIS_REPLY_INTEGER || reply->integer < 1) {
      throw RuntimeError(
          errorText("agent::RedisStore", "INCR mien:next_session", "a positive integer", "another reply"));
    }
    return static_cast<std::uint64_t>(reply->integer);
  }
  std::string source(std::uint64_t session) const override { return url_ + "/" + key(session); }

 private:
  struct FreeReply {
    void operator()(redisReply* reply) const { freeReplyObject(reply); }
  };
  using Reply = std::unique_ptr<redisReply, FreeReply>;

  static std::string key(std::uint64_t session) { return "mien:session:" + std::to_string(session); }

  void connect() {
    context_ = redisConnectWithTimeout(host_.c_str(), port_, kRedisTimeout);
    if (!context_ || context_->err) {
      const std::string why = context_ ? context_->errstr : "out of memory";
      if (context_) redisFree(context_);
      context_ = nullptr;
      throw RuntimeError(
          errorText("agent::RedisStore", "cannot connect to " + url_, "a Redis server that answers", why));
    }
    redisSetTimeout(context_, kRedisTimeout);
  }

  // Runs one command; a broken connection is opened again once.
  Reply command(std::initializer_list<std::string_view> arguments) {
    std::vector<const char*> argv;
    std::vector<std::size_t> lengths;
    for (const std::string_view argument : arguments) {
      argv.push_back(argument.data());
      lengths.push_back(argument.size());
    }
    for (int attempt = 0;; ++attempt) {
      if (!context_) connect();
      auto* reply = static_cast<redisReply*>(
          redisCommandArgv(context_, static_cast<int>(argv.size()), argv.data(), lengths.data()));
      if (reply) {
        Reply owned(reply);
        if (owned->type == REDIS_REPLY_ERROR) {
          throw RuntimeError(errorText("agent::RedisStore", std::string(*arguments.begin()) + " on " + url_,
                                       "a reply", std::string(owned->str, owned->len)));
        }
        return owned;
      }
      const std::string why = context_->errstr;
      redisFree(context_);
      context_ = nullptr;
      if (attempt > 0) {
        throw RuntimeError(errorText("agent::RedisStore", std::string(*arguments.begin()) + " on " + url_,
                                     "a Redis server that answers", why));
      }
    }
  }

  std::string url_, host_;
  int port_;
  redisContext* context_ = nullptr;
};

}  // namespace

std::unique_ptr<StateStore> directoryStore(const std::filesystem::path& dir) {
  return std::make_unique<DirectoryStore>(dir);
}

std::unique_ptr<StateStore> redisStore(const std::string& url) {
  const auto bad = [&] {
    return InputError(errorText("agent::redisStore", "state_store", "redis://HOST:PORT", "\"" + url + "\""));
  };
  constexpr std::string_view kScheme = "redis://";
  if (url.rfind(kScheme, 0) != 0) throw bad();
  std::string_view rest = std::string_view(url).substr(kScheme.size());
  if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
  std::string_view host = rest;
  int port = 6379;
  if (const std::size_t colon = rest.rfind(':'); colon != std::string_view::npos) {
    host = rest.substr(0, colon);
    const auto number = decimal(rest.substr(colon + 1));
    if (!number || *number < 1 || *number > 65535) throw bad();
    port = static_cast<int>(*number);
  }
  if (host.empty() || host.find_first_of("/@?#: ") != std::string_view::npos) throw bad();
  return std::make_unique<RedisStore>(url, std::string(host), port);
}

}  // namespace mien::agent::serve
