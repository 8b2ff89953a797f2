#include "marssim/core/text_fields.hpp"

#include <gtest/gtest.h>

#include "marssim/core/error.hpp"

namespace marssim::core {
namespace {

TEST(SplitFields, KeepsEmptyFields) {
  EXPECT_EQ(SplitFields("a,,b"), (std::vector<std::string>{"a", "", "b"}));
  EXPECT_EQ(SplitFields(""), (std::vector<std::string>{""}));
  EXPECT_EQ(SplitFields("x,"), (std::vector<std::string>{"x", ""}));
  EXPECT_EQ(SplitFields("1:2", ':'), (std::vector<std::string>{"1", "2"}));
}

TEST(ParseNumberList, ReadsEveryField) {
  EXPECT_EQ(ParseNumberList("1.5,-2,3e4", "--x", "A,B,C"), (std::vector<double>{1.5, -2, 3e4}));
  EXPECT_EQ(ParseNumberList("7", "--x", "T"), (std::vector<double>{7}));
}

TEST(ParseNumberList, NamesTheFirstBadField) {
  try {
    ParseNumberList("1,2x,3", "--pose", "E,N,U");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--pose: '2x' is not a number (expected E,N,U)");
  }
  for (const char* bad : {"", "1,", ",1", "1,,2", "nan", "inf,1", "1 2"}) {
    EXPECT_THROW(ParseNumberList(bad, "--x", "T"), InputError) << bad;
  }
}

TEST(TextFields, ParsesSeedsOfDecimalDigitsOnly) {
  EXPECT_EQ(ParseSeed("0", "--seed"), 0u);
  EXPECT_EQ(ParseSeed("9223372036854775807", "--seed"), 9223372036854775807ull);
  for (const char* bad : {"", "-1", "+1", " 1", "1 ", "1.5", "0x10", "9223372036854775808", "abc"}) {
    try {
      ParseSeed(bad, "--seeds");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--seeds '" + std::string(bad) + "': expected an integer"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace marssim::core
