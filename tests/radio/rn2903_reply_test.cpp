#include "radio/rn2903_reply.hpp"

#include <gtest/gtest.h>

namespace rb5::radio {
namespace {

TEST(Rn2903Reply, KeywordsAndNumbers) {
  EXPECT_EQ(parse_rn2903_reply("ok").kind, ReplyKind::ok);
  EXPECT_EQ(parse_rn2903_reply("invalid_param").kind, ReplyKind::invalid_param);
  EXPECT_EQ(parse_rn2903_reply("busy").kind, ReplyKind::busy);
  EXPECT_EQ(parse_rn2903_reply("radio_tx_ok").kind, ReplyKind::radio_tx_ok);
  EXPECT_EQ(parse_rn2903_reply("radio_err").kind, ReplyKind::radio_err);
  const auto pause = parse_rn2903_reply("4294967245");
  EXPECT_EQ(pause.kind, ReplyKind::number);
  EXPECT_EQ(pause.number, 4294967245LL);
  const auto snr = parse_rn2903_reply("-12");
  EXPECT_EQ(snr.kind, ReplyKind::number);
  EXPECT_EQ(snr.number, -12);
  const auto ver = parse_rn2903_reply("RN2903 1.0.5 Nov 06 2018 10:45:27");
  EXPECT_EQ(ver.kind, ReplyKind::version);
  EXPECT_EQ(ver.text, "RN2903 1.0.5 Nov 06 2018 10:45:27");
  EXPECT_EQ(parse_rn2903_reply("4/5").kind, ReplyKind::other);
}

TEST(Rn2903Reply, RadioRxCarriesTheData) {
  const auto r = parse_rn2903_reply("radio_rx  41070100E2B5C3D4");
  ASSERT_EQ(r.kind, ReplyKind::radio_rx);
  EXPECT_EQ(r.data, (std::vector<std::uint8_t>{0x41, 0x07, 0x01, 0x00, 0xE2, 0xB5, 0xC3, 0xD4}));
  EXPECT_EQ(parse_rn2903_reply("radio_rx 0a0B").data, (std::vector<std::uint8_t>{0x0A, 0x0B}));
}

TEST(Rn2903Reply, GarbageIsMalformedWithAReason) {
  EXPECT_NE(parse_rn2903_reply("radio_rx  ABC").error.find("odd"), std::string::npos);
  EXPECT_NE(parse_rn2903_reply("radio_rx  ZZ").error.find("non-hex"), std::string::npos);
  EXPECT_NE(parse_rn2903_reply("radio_rx").error.find("without"), std::string::npos);
  EXPECT_NE(parse_rn2903_reply("radio_rxAB").error.find("space"), std::string::npos);
  EXPECT_NE(parse_rn2903_reply("radio_rx  " + std::string(512, 'A')).error.find("255"),
            std::string::npos);
  EXPECT_EQ(parse_rn2903_reply("").kind, ReplyKind::malformed);
  EXPECT_NE(parse_rn2903_reply(std::string("o\x01k", 3)).error.find("non-printable"),
            std::string::npos);
  EXPECT_EQ(parse_rn2903_reply("99999999999999999999").kind, ReplyKind::malformed);
}

TEST(LineAssembler, SplitsOnCrLfAcrossChunks) {
  LineAssembler a;
  EXPECT_TRUE(a.feed("o").empty());
  EXPECT_EQ(a.feed("k\r\nradio_tx"), (std::vector<std::string>{"ok"}));
  EXPECT_EQ(a.feed("_ok\r\n\r\n"), (std::vector<std::string>{"radio_tx_ok", ""}));
}

TEST(LineAssembler, DropsOverlongLinesWhole) {
  LineAssembler a(8);
  EXPECT_TRUE(a.feed("0123456789abcdef").empty());
  EXPECT_EQ(a.feed("xyz\r\nok\r\n"), (std::vector<std::string>{"ok"}));
  EXPECT_EQ(a.overlong_lines(), 1u);
}

}  // namespace
}  // namespace rb5::radio
