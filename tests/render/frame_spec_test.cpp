#include "marssim/render/frame_spec.hpp"

#include <gtest/gtest.h>

#include "marssim/core/error.hpp"

namespace marssim::render {
namespace {

TEST(FrameSize, ParsesWidthByHeight) {
  int w = 0, h = 0;
  ParseFrameSize("1280x720", &w, &h);
  EXPECT_EQ(w, 1280);
  EXPECT_EQ(h, 720);
  for (const char* bad : {"1280", "1280x", "x720", "0x720", "1280x720x3", "99999x10", "1280X720", "-5x100"}) {
    EXPECT_THROW(ParseFrameSize(bad, &w, &h), core::InputError) << bad;
  }
}

TEST(FrameTimes, DefaultIsOneFrameAtTheEnd) {
  const FrameSpec defaults;
  const auto t = FrameTimes(defaults, 12.0);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], core::FromSeconds(12.0));
}

TEST(FrameTimes, EveryCountsFromZeroToTheEnd) {
  FrameSpec s;
  s.every_s = 5.0;
  const auto t = FrameTimes(s, 12.0);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[2], core::FromSeconds(10.0));
}

TEST(FrameTimes, SortsGivenTimesAndRefusesOnePastTheEnd) {
  FrameSpec s;
  s.at_s = {6.0, 1.5};
  const auto t = FrameTimes(s, 12.0);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], core::FromSeconds(1.5));
  s.at_s = {3.0, 12.5};
  try {
    FrameTimes(s, 12.0);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame time 12.5 s is outside the scene (0 to 12 s"), std::string::npos)
        << e.what();
  }
  s.at_s = {-1.0};
  EXPECT_THROW(FrameTimes(s, 12.0), core::InputError);
  s.at_s = {1.0};
  s.every_s = 2.0;
  EXPECT_THROW(FrameTimes(s, 12.0), core::InputError);
}

}  // namespace
}  // namespace marssim::render
