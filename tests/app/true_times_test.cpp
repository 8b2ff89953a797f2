// records/<vehicle>.times round-trips its true times, and refuses a file that is
// not one, one from another version, or one cut inside a time.
#include "true_times.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "test_support.hpp"

namespace marssim::app {

TEST(TrueTimes, RoundTripAndRefuseWhatIsNotOne) {
  marssim::testing::TempDir dir;
  const std::vector<core::Time> times = {0, 5'000'000, -3, 7'200'000'000'000};
  TrueTimesWriter w(dir / "v.times");
  for (const core::Time t : times) w.Add(t);
  w.Close();
  EXPECT_EQ(ReadTrueTimes(dir / "v.times"), times);

  const std::string bytes = marssim::testing::ReadFile(dir / "v.times");
  ASSERT_EQ(bytes.size(), 16u + 8u * times.size());
  marssim::testing::WriteFile(dir / "cut.times", bytes.substr(0, bytes.size() - 3));
  std::string e = marssim::testing::InputErrorOf([&] { ReadTrueTimes(dir / "cut.times"); });
  EXPECT_NE(e.find("cut.times: byte 40: truncated time (5 of 8 bytes)"), std::string::npos) << e;
  std::string other = bytes;
  other[8] = 2;
  marssim::testing::WriteFile(dir / "other.times", other);
  e = marssim::testing::InputErrorOf([&] { ReadTrueTimes(dir / "other.times"); });
  EXPECT_NE(e.find("byte 8: true-times format 2, expected 1"), std::string::npos) << e;
  marssim::testing::WriteFile(dir / "not.times", "hello");
  e = marssim::testing::InputErrorOf([&] { ReadTrueTimes(dir / "not.times"); });
  EXPECT_NE(e.find("byte 0: expected a marssim true-times file"), std::string::npos) << e;
}

}  // namespace marssim::app
