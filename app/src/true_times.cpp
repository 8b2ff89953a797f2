#include "true_times.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "marssim/core/error.hpp"

namespace marssim::app {
namespace {

constexpr std::array<char, 8> kMagic = {'M', 'S', 'I', 'M', 'T', 'I', 'M', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 16;

}  // namespace

TrueTimesWriter::TrueTimesWriter(const std::string& path) : path_(path), file_(CreateOutputFile(path)) {
  std::array<char, kHeaderBytes> h{};
  std::memcpy(h.data(), kMagic.data(), kMagic.size());
  std::memcpy(h.data() + 8, &kVersion, 4);  // little-endian hosts only (as the wire)
  std::fwrite(h.data(), 1, h.size(), file_.get());
}

void TrueTimesWriter::Add(core::Time t_true) {
  const std::int64_t ns = t_true;
  std::fwrite(&ns, sizeof ns, 1, file_.get());
}

void TrueTimesWriter::Close() { CloseOutputFile(file_, path_); }

std::vector<core::Time> ReadTrueTimes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path + ": cannot open the record's true times");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    throw core::InputError(path + ": byte 0: expected a marssim true-times file (\"MSIMTIM\" header of 16 bytes)");
  }
  std::uint32_t version;
  std::memcpy(&version, bytes.data() + 8, 4);
  if (version != kVersion) {
    throw core::InputError(path + ": byte 8: true-times format " + std::to_string(version) + ", expected " +
                           std::to_string(kVersion) + " (written by another marssim version)");
  }
  const std::size_t body = bytes.size() - kHeaderBytes;
  if (body % 8 != 0) {
    throw core::InputError(path + ": byte " + std::to_string(kHeaderBytes + body / 8 * 8) +
                           ": truncated time (" + std::to_string(body % 8) + " of 8 bytes)");
  }
  std::vector<core::Time> times(body / 8);
  for (std::size_t k = 0; k < times.size(); ++k) {
    std::int64_t ns;
    std::memcpy(&ns, bytes.data() + kHeaderBytes + 8 * k, 8);
    times[k] = ns;
  }
  return times;
}

}  // namespace marssim::app
