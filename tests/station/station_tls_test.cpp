// The station over TLS (docs/station.md, "TLS"): a throwaway self-signed certificate made with
// OpenSSL's API, the real StationProcess with tls_cert_file / tls_key_file, and a Beast client
// that verifies the certificate: the login's cookie gets Secure, the WebSocket opens over WSS
// and reaches the robot, plain HTTP on the TLS port gets nothing in clear text, and a bad
// certificate or key is refused at start naming the file.
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <cstdio>
#include <fstream>
#include <thread>

#include "station_fixture.hpp"

namespace rb5::station {
namespace {

using namespace testing;
using namespace std::chrono_literals;
using radio::testing::wait_until;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;

/// A self-signed P-256 certificate for 127.0.0.1 (subjectAltName IP) valid one day, written as
/// PEM to `cert_path` and its key to `key_path`.
void make_self_signed(const std::string& cert_path, const std::string& key_path) {
  EVP_PKEY* key = EVP_EC_gen("P-256");
  ASSERT_NE(key, nullptr);
  X509* cert = X509_new();
  X509_set_version(cert, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(cert), 1);
  X509_gmtime_adj(X509_getm_notBefore(cert), 0);
  X509_gmtime_adj(X509_getm_notAfter(cert), 24 * 3600);
  X509_set_pubkey(cert, key);
  X509_NAME* name = X509_get_subject_name(cert);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC,
                             reinterpret_cast<const unsigned char*>("rb5-station-test"), -1, -1, 0);
  X509_set_issuer_name(cert, name);
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, cert, cert, nullptr, nullptr, 0);
  X509_EXTENSION* san = X509V3_EXT_conf_nid(nullptr, &ctx, NID_subject_alt_name, "IP:127.0.0.1");
  ASSERT_NE(san, nullptr);
  X509_add_ext(cert, san, -1);
  X509_EXTENSION_free(san);
  ASSERT_GT(X509_sign(cert, key, EVP_sha256()), 0);
  FILE* f = std::fopen(cert_path.c_str(), "w");
  PEM_write_X509(f, cert);
  std::fclose(f);
  f = std::fopen(key_path.c_str(), "w");
  PEM_write_PrivateKey(f, key, nullptr, nullptr, 0, nullptr, nullptr);
  std::fclose(f);
  X509_free(cert);
  EVP_PKEY_free(key);
}

struct TlsFiles {
  radio::testing::ScratchDir dir;
  std::string cert = dir.file("station.crt");
  std::string key = dir.file("station.key");
  TlsFiles() { make_self_signed(cert, key); }
  std::string yaml() const { return "tls_cert_file: " + cert + "\ntls_key_file: " + key + "\n"; }
};

/// A client that trusts only the test certificate and checks it names 127.0.0.1.
struct TlsClient {
  asio::io_context io;
  ssl::context ctx{ssl::context::tls_client};
  explicit TlsClient(const std::string& cert) {
    ctx.load_verify_file(cert);
    ctx.set_verify_mode(ssl::verify_peer);
  }
  beast::ssl_stream<beast::tcp_stream> connect(unsigned short port) {
    beast::ssl_stream<beast::tcp_stream> stream(io, ctx);
    stream.set_verify_callback(ssl::host_name_verification("127.0.0.1"));
    beast::get_lowest_layer(stream).expires_after(30s);  // a hang guard
    beast::get_lowest_layer(stream).connect(
        tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    stream.handshake(ssl::stream_base::client);
    return stream;
  }
};

TEST(StationTls, LoginAndWebSocketOverTlsReachTheRobot) {
  TlsFiles tls;
  StationFixture f({.extra_yaml = tls.yaml()});
  TlsClient client(tls.cert);
  const std::string host = "127.0.0.1:" + std::to_string(f.port());

  // Log in over HTTPS: the cookie is Secure (it never goes out over plain HTTP).
  auto stream = client.connect(f.port());
  http::request<http::string_body> login{http::verb::post, "/api/login", 11};
  login.set(http::field::host, host);
  login.set(http::field::content_type, "application/json");
  login.body() = R"({"user":"alice","password":"alice-password"})";
  login.prepare_payload();
  http::write(stream, login);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  ASSERT_EQ(res.result_int(), 200) << res.body();
  const std::string set_cookie(res[http::field::set_cookie]);
  EXPECT_NE(set_cookie.find("; Secure"), std::string::npos) << set_cookie;
  EXPECT_NE(set_cookie.find("HttpOnly"), std::string::npos) << set_cookie;
  const std::string cookie = set_cookie.substr(0, set_cookie.find(';'));

  // The WebSocket over the same TLS: take over and drive; the robot gets the stick.
  beast::websocket::stream<beast::ssl_stream<beast::tcp_stream>> ws(client.connect(f.port()));
  beast::get_lowest_layer(ws).expires_never();
  ws.set_option(beast::websocket::stream_base::decorator([&](beast::websocket::request_type& r) {
    r.set(http::field::cookie, cookie);
    r.set(http::field::origin, "https://" + host);
  }));
  beast::get_lowest_layer(ws).expires_after(30s);
  ws.handshake(host, "/ws");
  beast::flat_buffer in;
  ws.read(in);
  const auto hello = nlohmann::json::parse(beast::buffers_to_string(in.data()));
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["user"], "alice");
  // Generous waits: they only guard against a hang (ASan on two busy cores).
  ASSERT_TRUE(wait_until([&] { return f.joined(); }, 30s));
  ws.text(true);
  ws.write(asio::buffer(std::string(R"({"type":"take_over","robot":1})")));
  ASSERT_TRUE(wait_until(
      [&] { return f.robot(0).snapshot().output.mode == radio::TeleopMode::manual; }, 30s));
  const bool moving = wait_until(
      [&] {
        ws.write(asio::buffer(std::string(R"({"type":"drive","robot":1,"turn":0,"forward":50})")));
        std::this_thread::sleep_for(40ms);
        return f.robot(0).snapshot().output.command.linear_mps > 0.0;
      },
      30s);
  ASSERT_TRUE(moving);
  EXPECT_DOUBLE_EQ(f.robot(0).snapshot().output.command.linear_mps, 0.25);  // 50 % of 0.5 m/s
  beast::get_lowest_layer(ws).close();
}

TEST(StationTls, PlainHttpOnTheTlsPortGetsNoAnswerInClearText) {
  TlsFiles tls;
  StationFixture f({.extra_yaml = tls.yaml()});
  Connection c(f.port());
  ASSERT_TRUE(c.send_bytes("GET /api/me HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  std::string got;
  for (int i = 0; i < 100 && !c.closed(); ++i) got += c.read_some(std::chrono::milliseconds(100));
  EXPECT_TRUE(c.closed());
  EXPECT_EQ(got.find("HTTP/1.1"), std::string::npos) << got;
}

TEST(StationTls, ABadCertificateOrKeyIsRefusedNamingTheFile) {
  TlsFiles tls;
  radio::testing::ScratchDir dir;
  std::ofstream(dir.file("garbage.pem")) << "not a certificate\n";
  TlsFiles other;  // a valid key of another certificate
  const std::string bad_cert =
      "tls_cert_file: " + dir.file("garbage.pem") + "\ntls_key_file: " + tls.key + "\n";
  const std::string wrong_key =
      "tls_cert_file: " + tls.cert + "\ntls_key_file: " + other.key + "\n";
  try {
    StationFixture f({.extra_yaml = bad_cert});
    ADD_FAILURE() << "a garbage certificate was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.pem"), std::string::npos) << e.what();
  }
  try {
    StationFixture f({.extra_yaml = wrong_key});
    ADD_FAILURE() << "a key of another certificate was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(other.key), std::string::npos) << e.what();
  }
  // Only one of the two keys: the config loader names the missing one.
  try {
    parse_station_config(
        "tls_cert_file: a.crt\nrobots: [{id: 1, key_file: k, udp_bind: "
        "127.0.0.1:0}]\n",
        "station.yaml", "");
    ADD_FAILURE() << "a certificate without a key was accepted";
  } catch (const StationConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tls_key_file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rb5::station
