#pragma once
// Command-line overrides of a YAML document's values (`--set KEY=VALUE`),
// applied before the strict reader sees the document, so an overridden key is
// checked exactly as one written in the file would be.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace marssim::core {

/// One override: a dotted key path with list indices, e.g.
/// `vehicles[0].lasers[1].turret_period_s`, and its value as YAML text
/// (`2.5`, `true`, `[1, 2, 3]`, `ugv`).
struct YamlOverride {
  std::string key_path;
  std::string value;

  /// "KEY=VALUE" as the command line writes it.
  std::string Text() const { return key_path + "=" + value; }
  bool operator==(const YamlOverride& o) const { return key_path == o.key_path && value == o.value; }
};

/// Splits "KEY=VALUE" (the first '=' ends the key); an InputError names the
/// text when the key path is malformed or the value is empty.
YamlOverride ParseOverride(const std::string& text);

/// Sets `o.key_path` in the mapping `root` to `o.value` parsed as YAML. A
/// missing mapping key on the way is created (the strict reader then refuses
/// it if no such key exists); a list index must name an existing entry. The
/// new nodes carry no file position, so messages about them say "command-line override".
/// Throws an InputError naming the key path.
void ApplyOverride(YAML::Node root, const YamlOverride& o);

}  // namespace marssim::core
