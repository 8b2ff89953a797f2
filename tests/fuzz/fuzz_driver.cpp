// A bounded, seeded mutation fuzzer for LLVMFuzzerTestOneInput, for compilers
// without libFuzzer (GCC): CI runs every fuzz target with it for a fixed time.
// It runs each seed file of a corpus folder, then mutated seeds: bit flips, byte
// writes, deletions, duplications, insertions, splices of two seeds, and tokens
// that break parsers (numbers at their limits, brackets, separators).
// For coverage-guided fuzzing build with clang and MARSSIM_LIBFUZZER=ON instead.
// Usage: FUZZER CORPUS_DIR [seconds=10] [seed=1]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "marssim/core/random.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

std::vector<Bytes> ReadCorpus(const std::string& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());  // a fixed order: the same seed gives the same run
  std::vector<Bytes> corpus;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return corpus;
}

const std::vector<std::string>& Tokens() {
  static const std::vector<std::string> tokens = {
      "0", "-1", "1e308", "-1e308", "nan", "inf", "4294967296", "9223372036854775807", "1e-320",
      "\n", "\r\n", " ", ":", "- ", "[", "]", "{", "}", ",", "\"", "'", "&a", "*a", "!!", "#", "\t",
      "/", "../", "\0", "\xff\xff\xff\xff", "\x7f\xff\xff\xff", "\0\0\0\0"};
  return tokens;
}

void Mutate(Bytes& b, marssim::core::RandomStream& r, const std::vector<Bytes>& corpus) {
  const int ops = 1 + static_cast<int>(r.NextU64() % 6);
  for (int k = 0; k < ops; ++k) {
    const std::size_t at = b.empty() ? 0 : r.NextU64() % (b.size() + 1);
    const std::size_t len = 1 + r.NextU64() % 16;
    const auto pos = b.begin() + static_cast<std::ptrdiff_t>(at);
    switch (r.NextU64() % 7) {
      case 0: if (at < b.size()) b[at] ^= static_cast<std::uint8_t>(1u << (r.NextU64() % 8)); break;
      case 1: if (at < b.size()) b[at] = static_cast<std::uint8_t>(r.NextU64()); break;
      case 2: b.erase(pos, b.begin() + static_cast<std::ptrdiff_t>(std::min(b.size(), at + len))); break;
      case 3: {  // duplicate a stretch in place
        const Bytes copy(pos, b.begin() + static_cast<std::ptrdiff_t>(std::min(b.size(), at + len)));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), copy.begin(), copy.end());
        break;
      }
      case 4: for (std::size_t q = 0; q < len; ++q) b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), static_cast<std::uint8_t>(r.NextU64())); break;
      case 5: {  // splice: this seed's head, another's tail
        const Bytes& other = corpus[r.NextU64() % corpus.size()];
        b.resize(at);
        if (!other.empty()) b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(r.NextU64() % other.size()), other.end());
        break;
      }
      default: {
        const std::string& t = Tokens()[r.NextU64() % Tokens().size()];
        const std::size_t n = t.empty() ? 1 : t.size();  // "\0" as a one-byte token
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), t.data(), t.data() + n);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [seconds=10] [seed=1]\n", argv[0]);
    return 2;
  }
  const std::vector<Bytes> corpus = ReadCorpus(argv[1]);
  if (corpus.empty()) {
    std::fprintf(stderr, "%s: no seed files in the corpus folder\n", argv[1]);
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10.0;
  marssim::core::RandomStream rng(argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1);
  for (const Bytes& s : corpus) LLVMFuzzerTestOneInput(s.data(), s.size());
  std::uint64_t runs = corpus.size();
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds) {
    for (int i = 0; i < 100; ++i, ++runs) {
      Bytes b = corpus[rng.NextU64() % corpus.size()];
      Mutate(b, rng, corpus);
      LLVMFuzzerTestOneInput(b.data(), b.size());
    }
  }
  std::printf("%s: %llu inputs in %.0f s, no crash\n", argv[0], static_cast<unsigned long long>(runs), seconds);
  return 0;
}
