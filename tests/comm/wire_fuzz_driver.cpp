// A bounded, seeded mutation fuzzer for LLVMFuzzerTestOneInput (for compilers
// without libFuzzer). Starts from valid frames of every type and applies bit
// flips, byte writes, truncations, insertions and splices — then fixes the CRC
// on half of the inputs so mutations reach the payload parser too.
// Usage: wire_fuzz_driver [seconds=10] [seed=1]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "marssim/comm/wire.hpp"
#include "marssim/core/random.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using namespace marssim;

std::vector<std::vector<std::uint8_t>> Seeds() {
  comm::LaserScan scan;
  scan.range_m.assign(1081, 1.5f);
  scan.status.assign(1081, comm::BeamStatus::kOk);
  comm::ImuSample imu;
  imu.accel_mps2.z() = -3.71;
  return {comm::Encode(imu), comm::Encode(comm::BaroSample{5, 699.0}), comm::Encode(scan),
          comm::Encode(comm::TurretSync{1, 0.5, 0.6}), comm::Encode(comm::TruthPose{}),
          comm::Encode(comm::WheelEncoderSample{7, {1, -2, 3, 4096}})};
}

void Mutate(std::vector<std::uint8_t>& b, core::RandomStream& r, const std::vector<std::vector<std::uint8_t>>& seeds) {
  const int ops = 1 + static_cast<int>(r.NextU64() % 4);
  for (int k = 0; k < ops; ++k) {
    const std::size_t at = b.empty() ? 0 : r.NextU64() % b.size();
    switch (r.NextU64() % 6) {
      case 0: if (!b.empty()) b[at] ^= static_cast<std::uint8_t>(1u << (r.NextU64() % 8)); break;
      case 1: if (!b.empty()) b[at] = static_cast<std::uint8_t>(r.NextU64()); break;
      case 2: b.resize(at); break;
      case 3: b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), static_cast<std::uint8_t>(r.NextU64())); break;
      case 4: {  // splice the tail of another seed
        const auto& s = seeds[r.NextU64() % seeds.size()];
        b.resize(at);
        b.insert(b.end(), s.begin() + static_cast<std::ptrdiff_t>(r.NextU64() % s.size()), s.end());
        break;
      }
      default: if (b.size() > 12) { const std::uint32_t len = static_cast<std::uint32_t>(r.NextU64() % 70000); std::memcpy(b.data() + 8, &len, 4); }
    }
  }
  if (b.size() >= 16 && (r.NextU64() & 1)) {
    const std::uint32_t crc = comm::Crc32(b.data(), b.size() - 4);
    std::memcpy(b.data() + b.size() - 4, &crc, 4);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  core::RandomStream rng(argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1);
  const auto seeds = Seeds();
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t runs = 0;
  for (const auto& s : seeds) LLVMFuzzerTestOneInput(s.data(), s.size());
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds) {
    for (int i = 0; i < 1000; ++i, ++runs) {
      std::vector<std::uint8_t> b = seeds[rng.NextU64() % seeds.size()];
      Mutate(b, rng, seeds);
      LLVMFuzzerTestOneInput(b.data(), b.size());
    }
  }
  std::printf("wire fuzz: %llu inputs in %.0f s, no crash\n", static_cast<unsigned long long>(runs), seconds);
  return 0;
}
