#include "marssim/render/layers.hpp"

#include <algorithm>

#include "marssim/core/error.hpp"

namespace marssim::render {

LayerSet LayerSet::All() {
  LayerSet s;
  s.bits_.set();
  return s;
}

LayerSet LayerSet::Parse(const std::string& list) {
  LayerSet s;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t comma = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, comma - begin);
    begin = comma + 1;
    bool known = false;
    for (std::size_t k = 0; k < kLayerCount; ++k) {
      if (name == kLayerNames[k]) {
        s.bits_.set(k);
        known = true;
      }
    }
    if (!known) {
      std::string names;
      for (const char* n : kLayerNames) names += std::string(names.empty() ? "" : ", ") + n;
      throw core::InputError("unknown layer '" + name + "' in '" + list + "' (expected a comma-separated list of " +
                             names + ")");
    }
  }
  if (s.bits_.none()) throw core::InputError("empty layer list '" + list + "'");
  return s;
}

std::string LayerSet::ToString() const {
  std::string out;
  for (std::size_t k = 0; k < kLayerCount; ++k) {
    if (bits_.test(k)) out += std::string(out.empty() ? "" : ",") + kLayerNames[k];
  }
  return out;
}

const char* LayerName(Layer l) { return kLayerNames[static_cast<std::size_t>(l)]; }

}  // namespace marssim::render
