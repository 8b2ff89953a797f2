#pragma once
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "marssim/core/interval.hpp"
#include "marssim/core/yaml_override.hpp"

namespace marssim::core {

/// Strict reader for one YAML mapping (Cartographer-style: every key must be
/// used). A missing required key, a wrong type, an out-of-range value, a
/// duplicate key or a key nobody read is an InputError of the form
///   scenes/x.yaml:12:5: key 'vehicles[0].lasers[0].period_s': expected a number in [1, 40], got '0.5'
class YamlReader {
 public:
  /// A YAML file's text; an InputError when it is a folder or cannot be read.
  static std::string FileText(const std::string& path);
  /// Parses a file; a syntax error names the file, line and column. `overrides`
  /// (`--set`) are applied in order first (ApplyOverride); a message about a
  /// value an override gave names the file and "command-line override".
  static YamlReader LoadFile(const std::string& path, const std::vector<YamlOverride>& overrides = {});
  /// Parses YAML text; messages name `file_name`.
  static YamlReader Parse(const std::string& text, const std::string& file_name,
                          const std::vector<YamlOverride>& overrides = {});

  const std::string& file() const { return *file_; }
  bool Has(const std::string& key) const;

  double Real(const std::string& key, double lo, double hi) const;
  double Real(const std::string& key, double fallback, double lo, double hi) const;
  double Real(const std::string& key, double fallback, const Interval& allowed) const {
    return Real(key, fallback, allowed.min, allowed.max);
  }
  std::int64_t Integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi) const;
  std::string Text(const std::string& key) const;
  std::string Text(const std::string& key, const std::string& fallback) const;
  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& options) const;
  bool Flag(const std::string& key, bool fallback) const;
  /// A fixed-length list of numbers, e.g. a position [e, n, u].
  std::vector<double> Reals(const std::string& key, std::size_t count, double lo, double hi) const;
  std::vector<double> Reals(const std::string& key, const std::vector<double>& fallback, double lo,
                            double hi) const;
  /// A list of numbers of any length (e.g. frame times); empty when the key is absent.
  std::vector<double> RealList(const std::string& key, double lo, double hi) const;

  YamlReader Map(const std::string& key) const;
  /// A list of mappings; an empty list is an error unless allow_empty.
  std::vector<YamlReader> Sequence(const std::string& key, bool allow_empty = false) const;

  /// Throws on the first key that was never read (a typo or an unsupported key).
  void Finish() const;

  /// Throws an InputError at `key` (or at this mapping when key is empty).
  [[noreturn]] void Fail(const std::string& key, const std::string& expected) const;

 private:
  YamlReader(YAML::Node node, std::shared_ptr<const std::string> file, std::string path,
             YAML::Mark mark);
  YAML::Node Get(const std::string& key) const;  // marks the key used
  std::string Where(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;
  double ToReal(const std::string& key, const YAML::Node& value, double lo, double hi) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  YAML::Mark mark_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace marssim::core
