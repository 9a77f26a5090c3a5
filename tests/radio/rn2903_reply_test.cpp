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

TEST(Rn2903Reply, BannerIsFoundAfterANonPrintableByte) {
  // UART noise at power-up before the banner.
  for (const std::string& prefix : {std::string("\xFF"), std::string(1, '\0'), std::string("U")}) {
    const auto ver = parse_rn2903_reply(prefix + "RN2903 1.0.5 Nov 06 2018 10:45:27");
    EXPECT_EQ(ver.kind, ReplyKind::version) << ver.error;
    EXPECT_EQ(ver.text, "RN2903 1.0.5 Nov 06 2018 10:45:27");
  }
  const auto other = parse_rn2903_reply("\x80RN2483 1.0.5 Oct 31 2018 15:06:52");
  EXPECT_EQ(other.kind, ReplyKind::other);
  EXPECT_EQ(other.text, "RN2483 1.0.5 Oct 31 2018 15:06:52");
}

TEST(Rn2903Version, TakesTheBannersOfTheFirmwaresApart) {
  const auto na = parse_rn2903_version("RN2903 1.0.5 Nov 06 2018 10:45:27");
  ASSERT_TRUE(na);
  EXPECT_EQ(na->model, "RN2903");
  EXPECT_EQ(na->band, "");
  EXPECT_EQ(na->number_text(), "1.0.5");
  EXPECT_TRUE(na->at_least(1, 0, 5));
  const auto old_fw = parse_rn2903_version("RN2903 1.0.3 Aug 10 2017 10:43:22");
  ASSERT_TRUE(old_fw);
  EXPECT_FALSE(old_fw->at_least(1, 0, 5));
  EXPECT_TRUE(old_fw->at_least(1, 0, 3));
  const auto as923 = parse_rn2903_version("RN2903 AS923 1.0.6 Jul 02 2019 14:29:44");
  ASSERT_TRUE(as923);
  EXPECT_EQ(as923->band, "AS923");
  EXPECT_EQ(as923->number_text(), "1.0.6");
  const auto sa = parse_rn2903_version("RN2903 SA1.0.3 Jan 17 2018 09:31:03");
  ASSERT_TRUE(sa);
  EXPECT_EQ(sa->band, "SA");
  EXPECT_EQ(sa->number_text(), "1.0.3");
  EXPECT_TRUE(parse_rn2903_version("RN2483 1.0.5 Oct 31 2018 15:06:52"));
  for (const char* bad : {"", "RN2903", "RN2903 x.y.z", "RN2903 1.0", "RN2903 AS923 EU 1.0.6", "ok",
                          "RN2903 1.0.5x", "RN2903 -1.0.5", "RN2903 1.0.99999999999"})
    EXPECT_FALSE(parse_rn2903_version(bad)) << bad;
}

TEST(Rn2903Reply, RssiRepliesAboveZeroAreWrappedInt8) {
  EXPECT_EQ(unwrap_rn2903_rssi(-80), -80);
  EXPECT_EQ(unwrap_rn2903_rssi(-128), -128);
  EXPECT_EQ(unwrap_rn2903_rssi(121), -135);
  EXPECT_EQ(unwrap_rn2903_rssi(67), -189);  // the firmware's lowest: 0 - 157 - 32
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
