#include "radio/rn2903_reply.hpp"

#include <algorithm>
#include <charconv>

namespace rb5::radio {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

Rn2903Reply malformed(std::string error) {
  Rn2903Reply r;
  r.kind = ReplyKind::malformed;
  r.error = std::move(error);
  return r;
}

Rn2903Reply simple(ReplyKind kind) {
  Rn2903Reply r;
  r.kind = kind;
  return r;
}

}  // namespace

Rn2903Reply parse_rn2903_reply(std::string_view line) {
  if (const auto model = line.find("RN2"); model != std::string_view::npos && model > 0)
    line.remove_prefix(model);
  if (line.empty()) return malformed("empty line");
  for (char c : line) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7E)
      return malformed("non-printable byte 0x" + std::string(1, "0123456789ABCDEF"[u >> 4]) +
                       std::string(1, "0123456789ABCDEF"[u & 0xF]) + " in reply");
  }
  if (line == "ok") return simple(ReplyKind::ok);
  if (line == "invalid_param") return simple(ReplyKind::invalid_param);
  if (line == "busy") return simple(ReplyKind::busy);
  if (line == "radio_tx_ok") return simple(ReplyKind::radio_tx_ok);
  if (line == "radio_err") return simple(ReplyKind::radio_err);
  constexpr std::string_view kRx = "radio_rx";
  if (line.substr(0, kRx.size()) == kRx) {
    std::string_view rest = line.substr(kRx.size());
    // The module prints two spaces before the data; accept any positive number.
    std::size_t spaces = 0;
    while (spaces < rest.size() && rest[spaces] == ' ') ++spaces;
    if (spaces == 0) return malformed("radio_rx without a space before the data");
    rest.remove_prefix(spaces);
    if (rest.empty()) return malformed("radio_rx without data");
    if (rest.size() % 2 != 0)
      return malformed("radio_rx data has an odd number of hex digits (" +
                       std::to_string(rest.size()) + ")");
    if (rest.size() / 2 > kMaxRadioPayload)
      return malformed("radio_rx data is " + std::to_string(rest.size() / 2) +
                       " bytes, more than the 255-byte maximum");
    Rn2903Reply r;
    r.kind = ReplyKind::radio_rx;
    r.data.reserve(rest.size() / 2);
    for (std::size_t i = 0; i < rest.size(); i += 2) {
      const int hi = hex_digit(rest[i]), lo = hex_digit(rest[i + 1]);
      if (hi < 0 || lo < 0)
        return malformed("radio_rx data has a non-hex character at position " + std::to_string(i));
      r.data.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
    }
    return r;
  }
  constexpr std::string_view kVersion = "RN2903 ";
  if (line.substr(0, kVersion.size()) == kVersion) {
    Rn2903Reply r;
    r.kind = ReplyKind::version;
    r.text = std::string(line);
    return r;
  }
  const bool looks_numeric =
      (line[0] == '-' || (line[0] >= '0' && line[0] <= '9')) && line.size() <= 20;
  if (looks_numeric) {
    std::int64_t value = 0;
    const char* end = line.data() + line.size();
    const auto [ptr, ec] = std::from_chars(line.data(), end, value);
    if (ec == std::errc() && ptr == end) {
      Rn2903Reply r;
      r.kind = ReplyKind::number;
      r.number = value;
      return r;
    }
    if (ec == std::errc::result_out_of_range)
      return malformed("number out of range: " + std::string(line));
  }
  Rn2903Reply r;
  r.kind = ReplyKind::other;
  r.text = std::string(line);
  return r;
}

std::string Rn2903Version::number_text() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

std::optional<Rn2903Version> parse_rn2903_version(std::string_view banner) {
  auto word = [&banner]() {
    while (!banner.empty() && banner.front() == ' ') banner.remove_prefix(1);
    const std::size_t end = std::min(banner.find(' '), banner.size());
    const std::string_view w = banner.substr(0, end);
    banner.remove_prefix(end);
    return w;
  };
  Rn2903Version v;
  v.model = std::string(word());
  if (v.model.rfind("RN", 0) != 0) return std::nullopt;
  // Up to one band word ("AS923"), then the version, maybe with a letter prefix ("SA1.0.3").
  for (int words = 0; words < 2; ++words) {
    std::string_view w = word();
    std::size_t letters = 0;
    while (letters < w.size() &&
           ((w[letters] >= 'A' && w[letters] <= 'Z') || (w[letters] >= 'a' && w[letters] <= 'z')))
      ++letters;
    const std::string_view number = w.substr(letters);
    unsigned parts[3] = {0, 0, 0};
    const char* p = number.data();
    const char* end = number.data() + number.size();
    bool ok = !number.empty();
    for (int i = 0; i < 3 && ok; ++i) {
      const auto [next, ec] = std::from_chars(p, end, parts[i]);
      ok = ec == std::errc() && parts[i] <= 999 &&
           (i < 2 ? next < end && *next == '.' : next == end);
      if (ok && i < 2) p = next + 1;
    }
    if (ok) {
      if (letters > 0) v.band = std::string(w.substr(0, letters));
      v.major = static_cast<int>(parts[0]);
      v.minor = static_cast<int>(parts[1]);
      v.patch = static_cast<int>(parts[2]);
      return v;
    }
    if (words > 0 || w.empty()) return std::nullopt;
    v.band = std::string(w);
  }
  return std::nullopt;
}

const char* to_string(ReplyKind kind) {
  switch (kind) {
    case ReplyKind::ok:
      return "ok";
    case ReplyKind::invalid_param:
      return "invalid_param";
    case ReplyKind::busy:
      return "busy";
    case ReplyKind::radio_tx_ok:
      return "radio_tx_ok";
    case ReplyKind::radio_rx:
      return "radio_rx";
    case ReplyKind::radio_err:
      return "radio_err";
    case ReplyKind::number:
      return "number";
    case ReplyKind::version:
      return "version";
    case ReplyKind::other:
      return "other";
    case ReplyKind::malformed:
      return "malformed";
  }
  return "unknown";
}

std::vector<std::string> LineAssembler::feed(std::string_view bytes) {
  std::vector<std::string> lines;
  for (char c : bytes) {
    if (c == '\n') {
      if (!discarding_) lines.push_back(partial_);
      partial_.clear();
      discarding_ = false;
      continue;
    }
    if (c == '\r') continue;
    if (discarding_) continue;
    if (partial_.size() >= max_line_) {
      partial_.clear();
      discarding_ = true;
      ++overlong_;
      continue;
    }
    partial_.push_back(c);
  }
  return lines;
}

}  // namespace rb5::radio
