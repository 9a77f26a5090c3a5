// Who is logged in: users from the configuration (name, right, password hash), session tokens
// handed out at login (32 random bytes as hex, sent back as an HttpOnly cookie) and their expiry.
// Pure: time is a parameter; the HTTP adapter sets the cookie.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rb5::station {

/// view: watch the page; drive: also drive, change modes, e-stop, send positions.
enum class Right { view, drive };
const char* to_string(Right right);
std::optional<Right> parse_right(const std::string& text);

struct UserAccount {
  std::string name;
  Right right = Right::view;
  std::string password_hash;  ///< password_hash.hpp format
};

struct Identity {
  std::string user;  ///< empty: an anonymous viewer (only when viewers are allowed)
  Right right = Right::view;
  bool can_drive() const { return right == Right::drive && !user.empty(); }
};

struct SessionConfig {
  double lifetime_s = 12 * 3600.0;  ///< a login lasts a field day; > 0
  std::size_t max_sessions = 256;   ///< the oldest is dropped beyond this; >= 1
};

class UserSessions {
 public:
  UserSessions(std::vector<UserAccount> users, SessionConfig config = {});

  /// A new session token for a correct name and password, else nullopt (same answer for an
  /// unknown user and a wrong password; the hash runs either way).
  std::optional<std::string> login(const std::string& name, const std::string& password,
                                   double now_s);
  void logout(const std::string& token);
  /// The identity of a live session token.
  std::optional<Identity> find(const std::string& token, double now_s);
  std::size_t size() const { return sessions_.size(); }

 private:
  struct Session {
    Identity identity;
    double expires_s = 0.0;
    double created_s = 0.0;
  };
  std::vector<UserAccount> users_;
  std::string unknown_user_hash_;  ///< checked for unknown names, at the users' cost
  SessionConfig config_;
  std::map<std::string, Session> sessions_;
};

/// Login attempts per client address: a token bucket (burst, then one per refill interval), so a
/// password cannot be guessed fast and the hash cannot be used to load the station.
struct LoginLimitConfig {
  int burst = 5;                   ///< attempts at once; 1..100
  double refill_s = 12.0;          ///< one more attempt per this long (5 a minute); > 0
  std::size_t max_clients = 4096;  ///< addresses remembered; the table is cleared beyond this
};

class LoginLimiter {
 public:
  explicit LoginLimiter(LoginLimitConfig config = {});
  /// Takes one attempt for `client`; false when its budget is spent.
  bool admit(const std::string& client, double now_s);
  /// Seconds until `client` may try again (0 when it may).
  double retry_after_s(const std::string& client, double now_s) const;

 private:
  struct Bucket {
    double tokens = 0.0;
    double updated_s = 0.0;
  };
  double tokens(const Bucket& b, double now_s) const;
  LoginLimitConfig config_;
  std::map<std::string, Bucket> buckets_;
};

}  // namespace rb5::station
