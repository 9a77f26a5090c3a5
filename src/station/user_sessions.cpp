#include "station/user_sessions.hpp"

#include <openssl/rand.h>

#include <algorithm>
#include <stdexcept>

#include "station/password_hash.hpp"

namespace rb5::station {
namespace {

constexpr int kTokenBytes = 32;

std::string random_token() {
  unsigned char bytes[kTokenBytes];
  if (RAND_bytes(bytes, kTokenBytes) != 1) throw std::runtime_error("session: RAND_bytes failed");
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

}  // namespace

const char* to_string(Right right) {
  return right == Right::drive ? "drive" : "view";
}

std::optional<Right> parse_right(const std::string& text) {
  if (text == "drive") return Right::drive;
  if (text == "view") return Right::view;
  return std::nullopt;
}

UserSessions::UserSessions(std::vector<UserAccount> users, SessionConfig config)
    : users_(std::move(users)), config_(config) {
  ScryptCost cost;
  if (!users_.empty()) cost = password_hash_cost(users_.front().password_hash).value_or(cost);
  unknown_user_hash_ = hash_password("rb5-not-a-user", cost);
  if (!(config_.lifetime_s > 0.0)) throw std::invalid_argument("sessions: lifetime_s must be > 0");
  if (config_.max_sessions < 1) throw std::invalid_argument("sessions: max_sessions must be >= 1");
}

std::optional<std::string> UserSessions::login(const std::string& name, const std::string& password,
                                               double now_s) {
  const auto user = std::find_if(users_.begin(), users_.end(),
                                 [&](const UserAccount& u) { return u.name == name; });
  // An unknown name costs a hash too, so the answer time does not tell which names exist.
  const bool ok =
      verify_password(password, user == users_.end() ? unknown_user_hash_ : user->password_hash) &&
      user != users_.end();
  if (!ok) return std::nullopt;
  for (auto it = sessions_.begin(); it != sessions_.end();)
    it = it->second.expires_s <= now_s ? sessions_.erase(it) : std::next(it);
  while (sessions_.size() >= config_.max_sessions) {
    auto oldest = std::min_element(sessions_.begin(), sessions_.end(), [](auto& a, auto& b) {
      return a.second.created_s < b.second.created_s;
    });
    sessions_.erase(oldest);
  }
  std::string token = random_token();
  sessions_[token] = Session{Identity{user->name, user->right}, now_s + config_.lifetime_s, now_s};
  return token;
}

void UserSessions::logout(const std::string& token) {
  sessions_.erase(token);
}

std::optional<Identity> UserSessions::find(const std::string& token, double now_s) {
  const auto it = sessions_.find(token);
  if (it == sessions_.end()) return std::nullopt;
  if (it->second.expires_s <= now_s) {
    sessions_.erase(it);
    return std::nullopt;
  }
  return it->second.identity;
}

LoginLimiter::LoginLimiter(LoginLimitConfig config) : config_(config) {
  if (config_.burst < 1 || config_.burst > 100)
    throw std::invalid_argument("login limit: burst must be 1..100");
  if (!(config_.refill_s > 0.0)) throw std::invalid_argument("login limit: refill_s must be > 0");
}

double LoginLimiter::tokens(const Bucket& b, double now_s) const {
  return std::min<double>(config_.burst, b.tokens + (now_s - b.updated_s) / config_.refill_s);
}

bool LoginLimiter::admit(const std::string& client, double now_s) {
  if (buckets_.size() >= config_.max_clients && !buckets_.count(client)) buckets_.clear();
  auto [it, fresh] = buckets_.try_emplace(client, Bucket{double(config_.burst), now_s});
  Bucket& b = it->second;
  b.tokens = tokens(b, now_s);
  b.updated_s = now_s;
  if (b.tokens < 1.0) return false;
  b.tokens -= 1.0;
  return true;
}

double LoginLimiter::retry_after_s(const std::string& client, double now_s) const {
  const auto it = buckets_.find(client);
  if (it == buckets_.end()) return 0.0;
  const double t = tokens(it->second, now_s);
  return t >= 1.0 ? 0.0 : (1.0 - t) * config_.refill_s;
}

}  // namespace rb5::station
