// Memory under a long flood (issue 13): WebSocket messages of every kind (pings, malformed and
// wrongly typed JSON, commands without the right, drive messages), bad HTTP requests (bad
// methods, path traversal, oversized headers, non-HTTP) and wrong logins, for a few seconds from
// three threads, while the process's resident memory is sampled. After a warm-up (the pools,
// the login limiter, the event log's first events) it must stay flat within a bound, and the
// server must still answer. RB5_STATION_FLOOD_S=60 runs it for longer (docs/station.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "station_fixture.hpp"

namespace rb5::station::testing {
namespace {

using namespace std::chrono_literals;

/// This process's resident set [kB] (VmRSS in /proc/self/status).
long rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      in >> kb;
      return kb;
    }
    std::getline(in, key);
  }
  return -1;
}

std::string parse_type(const std::optional<std::string>& m) {
  const auto j = m ? nlohmann::json::parse(*m, nullptr, false) : nlohmann::json();
  return j.is_object() ? j.value("type", "") : "";
}

double flood_seconds() {
  const char* text = std::getenv("RB5_STATION_FLOOD_S");
  const double s = text ? std::atof(text) : 0.0;
  return s > 0.0 ? std::min(s, 3600.0) : 4.0;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;  // its quarantine holds freed memory: RSS is not flat
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST(StationFlood, MemoryStaysFlatUnderALongFlood) {
  StationFixture f;
  const std::string cookie = f.login(kAlice);
  ASSERT_FALSE(cookie.empty());
  const double flood_s = flood_seconds();
  const double warm_up_s = std::min(1.0, 0.25 * flood_s);
  std::atomic<bool> stop{false};
  std::atomic<long> ws_messages{0}, ws_reconnects{0}, http_requests{0}, logins{0};

  // WebSocket messages, never read: the server's per-client queue fills and drops the client,
  // which reconnects.
  std::thread ws_flood([&] {
    const std::vector<std::string> kinds = {
        R"({"type":"ping","t":1})",
        R"({"type":"drive","robot":1,"turn":10,"forward":20,"t":1})",  // not the driver
        R"({"type":"nonsense"})",
        R"({"type":"drive","robot":"one"})",
        R"({"type":"position","robot":1,"x":1e9,"y":0})",
        R"({"type":"drive","robot":1,"turn":18446744073709551615,"forward":0})",
        "{not json",
        std::string(3000, '['),
    };
    while (!stop) {
      WsClient ws(f.port(), cookie);
      if (ws.status() != 101) {
        std::this_thread::sleep_for(5ms);
        continue;
      }
      for (int i = 0; !stop && !ws.closed() && i < 20000; ++i) {
        if (!ws.send_text(kinds[static_cast<std::size_t>(i) % kinds.size()])) break;
        ++ws_messages;
      }
      ++ws_reconnects;
    }
  });
  // Bad HTTP requests, each on a new connection, its answer read.
  std::thread http_flood([&] {
    const std::vector<std::string> bad = {
        "BREW / HTTP/1.1\r\nHost: x\r\n\r\n",
        "GET /../../etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n",
        "GET /%2e%2e/%2e%2e/etc/passwd HTTP/1.1\r\nHost: x\r\n\r\n",
        "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'a') + "\r\n\r\n",
        "hello, is this a web server?\r\n\r\n",
        "POST /api/login HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n" +
            std::string(1000, '{'),
    };
    for (std::size_t i = 0; !stop; ++i) {
      try {
        Connection c(f.port());
        c.send_bytes(bad[i % bad.size()]);
        c.read_some(1000ms);
        ++http_requests;
      } catch (const std::exception&) {
        std::this_thread::sleep_for(5ms);  // the listener's backlog full for a moment
      }
    }
  });
  // Wrong logins (the limiter answers 429 after five).
  std::thread login_flood([&] {
    while (!stop) {
      request(f.port(), "POST", "/api/login", R"({"user":"alice","password":"guess"})");
      ++logins;
    }
  });

  std::vector<std::pair<double, long>> samples;  // [s since the start, kB]
  const auto start = std::chrono::steady_clock::now();
  for (double t = 0.0; t < flood_s;) {
    std::this_thread::sleep_for(100ms);
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    samples.emplace_back(t, rss_kb());
  }
  stop = true;
  ws_flood.join();
  http_flood.join();
  login_flood.join();

  // The server is still up and answers at once (alice's session still holds; a new login from
  // this address waits for the limiter the wrong logins filled).
  EXPECT_EQ(request(f.port(), "GET", "/").status, 200);
  WsClient after(f.port(), cookie);
  EXPECT_EQ(after.status(), 101);
  EXPECT_EQ(parse_type(after.next()), "hello");
  EXPECT_GT(ws_messages.load(), 1000);
  EXPECT_GT(http_requests.load(), 20);

  long baseline_kb = -1, peak_kb = 0, last_kb = 0, half_kb = -1;
  for (const auto& [t, kb] : samples) {
    if (t < warm_up_s) continue;
    if (baseline_kb < 0) baseline_kb = kb;
    if (half_kb < 0 && t >= 0.5 * flood_s) half_kb = kb;
    peak_kb = std::max(peak_kb, kb);
    last_kb = kb;
  }
  ASSERT_GT(baseline_kb, 0);
  std::printf(
      "flood for %.1f s: %ld WebSocket messages (%.0f/s, %ld connections dropped and opened "
      "again), %ld bad HTTP requests, %ld wrong logins; RSS after %.1f s warm-up %ld kB, peak "
      "%ld kB (+%ld kB), at half time %ld kB, at the end %ld kB (+%ld kB in the second half)\n",
      flood_s, ws_messages.load(), ws_messages.load() / flood_s, ws_reconnects.load(),
      http_requests.load(), logins.load(), warm_up_s, baseline_kb, peak_kb, peak_kb - baseline_kb,
      half_kb, last_kb, last_kb - half_kb);
  if (kAddressSanitizer) GTEST_SKIP() << "RSS not judged under ASan (its quarantine grows)";
  // Flat: the bounded queues, the login table and the 20000-event log cost at most this.
  EXPECT_LT(peak_kb - baseline_kb, 16 * 1024) << "resident memory grew under the flood";
}

}  // namespace
}  // namespace rb5::station::testing
