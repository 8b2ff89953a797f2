#include "marssim/core/error.hpp"

#include <gtest/gtest.h>

namespace marssim::core {

// A message is one line by construction: a newline a user's input brought in
// (a YAML value, a file name) is shown escaped, and so is every control character.
TEST(InputError, ControlCharactersAreEscapedSoTheMessageIsOneLine) {
  const InputError e("s.yaml:3:9: key 'vehicles[0].name': got 'a\nb\r\tc\x01\x7f' ok");
  EXPECT_STREQ(e.what(), "s.yaml:3:9: key 'vehicles[0].name': got 'a\\nb\\r\\tc\\x01\\x7f' ok");
  EXPECT_EQ(InputError::OneLine("plain text, ünïcode kept"), "plain text, ünïcode kept");
}

}  // namespace marssim::core
