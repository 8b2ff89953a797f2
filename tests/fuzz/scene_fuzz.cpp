// Fuzz target for the scene loader: any text either loads as a scene or is an
// InputError whose message is one line. Any other exception, a crash, a hang or
// an out-of-bounds access (under the sanitizers) is a defect.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "marssim/app/scene_config.hpp"
#include "marssim/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    marssim::app::ParseScene(text, "fuzz/scene.yaml");
  } catch (const marssim::core::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
