#include "marssim/core/yaml_override.hpp"

#include <cctype>
#include <variant>

#include "marssim/core/error.hpp"

namespace marssim::core {
namespace {

/// A key path's steps: a mapping key, or a list index.
using Step = std::variant<std::string, std::size_t>;

[[noreturn]] void Refuse(const std::string& key_path, const std::string& why) {
  throw InputError("--set " + key_path + ": " + why);
}

bool IsKeyChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }

/// `name[3].other` → "name", 3, "other"; the grammar of YamlReader's key paths.
std::vector<Step> Steps(const std::string& path) {
  std::vector<Step> steps;
  std::size_t i = 0;
  const auto malformed = [&] {
    Refuse(path, "expected a key path such as vehicles[0].lasers[0].turret_period_s");
  };
  while (i < path.size() || steps.empty()) {
    const std::size_t start = i;
    while (i < path.size() && IsKeyChar(path[i])) ++i;
    if (i == start) malformed();
    steps.emplace_back(path.substr(start, i - start));
    while (i < path.size() && path[i] == '[') {
      const std::size_t digits = ++i;
      while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i]))) ++i;
      if (i == digits || i - digits > 6 || i == path.size() || path[i] != ']') malformed();
      steps.emplace_back(static_cast<std::size_t>(std::stoul(path.substr(digits, i - digits))));
      ++i;
    }
    if (i == path.size()) break;
    if (path[i] != '.' || ++i == path.size()) malformed();
  }
  return steps;
}

/// A copy of `value` made of new nodes, which carry no file position (a parsed
/// node would claim line 1, column 1 of the scene file).
YAML::Node Unplaced(const YAML::Node& value) {
  if (value.IsScalar()) return YAML::Node(value.Scalar());
  YAML::Node copy(value.Type());
  if (value.IsSequence()) {
    for (const auto& item : value) copy.push_back(Unplaced(item));
  } else if (value.IsMap()) {
    for (const auto& kv : value) copy[kv.first.Scalar()] = Unplaced(kv.second);
  }
  return copy;
}

}  // namespace

YamlOverride ParseOverride(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw InputError("--set '" + text + "': expected KEY=VALUE");
  YamlOverride o{text.substr(0, eq), text.substr(eq + 1)};
  Steps(o.key_path);
  if (o.value.empty()) Refuse(o.key_path, "expected a value after '='");
  return o;
}

void ApplyOverride(YAML::Node root, const YamlOverride& o) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    Refuse(o.key_path, "the value '" + o.value + "' is not valid YAML (" + e.msg + ")");
  }
  if (!parsed.IsDefined() || parsed.IsNull()) Refuse(o.key_path, "expected a value, got '" + o.value + "'");
  const std::vector<Step> steps = Steps(o.key_path);
  YAML::Node node = root;
  std::string walked;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const bool last = s + 1 == steps.size();
    if (const auto* key = std::get_if<std::string>(&steps[s])) {
      if (!node.IsMap()) Refuse(o.key_path, "'" + walked + "' is not a mapping");
      walked += (walked.empty() ? "" : ".") + *key;
      if (last) {
        node[*key] = Unplaced(parsed);
        return;
      }
      if (!node[*key]) {
        if (std::holds_alternative<std::size_t>(steps[s + 1])) Refuse(o.key_path, "the scene has no list '" + walked + "'");
        node[*key] = YAML::Node(YAML::NodeType::Map);
      }
      node.reset(node[*key]);
    } else {
      const std::size_t index = std::get<std::size_t>(steps[s]);
      if (!node.IsSequence()) Refuse(o.key_path, "'" + walked + "' is not a list");
      if (index >= node.size()) {
        Refuse(o.key_path, "'" + walked + "' has " + std::to_string(node.size()) + " entries, no index " +
                               std::to_string(index));
      }
      walked += "[" + std::to_string(index) + "]";
      if (last) {
        node[index] = Unplaced(parsed);
        return;
      }
      node.reset(node[index]);
    }
  }
}

}  // namespace marssim::core
