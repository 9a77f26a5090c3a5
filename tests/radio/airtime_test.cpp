#include "radio/airtime.hpp"

#include <gtest/gtest.h>

namespace rb5::radio {
namespace {

LoraParams lora(int sf, int bw_khz) {
  LoraParams p;
  p.spreading_factor = sf;
  p.bandwidth_khz = bw_khz;
  return p;
}

// The values: CR 4/5, 8-symbol preamble, explicit header, CRC on.
TEST(Airtime, SemtechFormulaMatchesReferenceValues) {
  EXPECT_NEAR(airtime_ms(lora(7, 125), 2), 30.976, 1e-9);
  EXPECT_NEAR(airtime_ms(lora(7, 125), 10), 41.216, 1e-9);
  EXPECT_NEAR(airtime_ms(lora(7, 125), 20), 56.576, 1e-9);
  EXPECT_NEAR(airtime_ms(lora(9, 125), 13), 164.864, 1e-9);
  EXPECT_NEAR(airtime_ms(lora(10, 125), 20), 370.688, 1e-9);
  EXPECT_NEAR(airtime_ms(lora(11, 125), 10), 577.536, 1e-9);
  EXPECT_NEAR(airtime_ms(lora(12, 125), 10), 991.232, 1e-9);
  EXPECT_NEAR(airtime_ms(lora(7, 500), 10), 10.304, 1e-9);
}

TEST(Airtime, LowDataRateOptimisationOnlyForLongSymbols) {
  EXPECT_FALSE(low_data_rate_optimize(lora(10, 125)));
  EXPECT_TRUE(low_data_rate_optimize(lora(11, 125)));
  EXPECT_TRUE(low_data_rate_optimize(lora(12, 125)));
  EXPECT_FALSE(low_data_rate_optimize(lora(12, 500)));
}

TEST(Airtime, CodingRateAndHeaderChangeTheResult) {
  LoraParams p = lora(7, 125);
  const double base = airtime_ms(p, 10);
  p.coding_rate_denominator = 8;
  EXPECT_GT(airtime_ms(p, 10), base);
  p = lora(7, 125);
  p.crc_on = false;
  EXPECT_LT(airtime_ms(p, 10), base);
}

TEST(Airtime, DwellLimitPayload) {
  // SF10/125 20 B is 370.688 ms: under 400 ms. SF11 and SF12 at 125 kHz fit hardly anything.
  const std::size_t sf10 = max_payload_under_dwell(lora(10, 125));
  EXPECT_GE(sf10, 20u);
  EXPECT_LT(airtime_ms(lora(10, 125), sf10), 400.0);
  EXPECT_GE(airtime_ms(lora(10, 125), sf10 + 1), 400.0);
  EXPECT_EQ(max_payload_under_dwell(lora(12, 125)), 0u);
}

TEST(LoraParams, ValidateNamesTheBadField) {
  LoraParams p;
  EXPECT_EQ(p.validate(), "");
  p.spreading_factor = 13;
  EXPECT_NE(p.validate().find("spreading factor 13"), std::string::npos);
  p = {};
  p.bandwidth_khz = 200;
  EXPECT_NE(p.validate().find("bandwidth 200"), std::string::npos);
  p = {};
  p.frequency_hz = 868'000'000;
  EXPECT_NE(p.validate().find("US915"), std::string::npos);
}

}  // namespace
}  // namespace rb5::radio
