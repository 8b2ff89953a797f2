#include "marssim/render/layers.hpp"

#include "marssim/core/error.hpp"
#include "marssim/core/text_fields.hpp"

namespace marssim::render {

LayerSet LayerSet::All() {
  LayerSet s;
  s.bits_.set();
  return s;
}

LayerSet LayerSet::Parse(const std::string& list) {
  LayerSet s;
  for (const std::string& name : core::SplitFields(list)) {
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
