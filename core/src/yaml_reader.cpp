#include "marssim/core/yaml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "marssim/core/error.hpp"

namespace marssim::core {
namespace {

std::string Position(const std::string& file, const YAML::Mark& mark) {
  std::ostringstream s;
  s << file;
  // Every parsed node has a position; only an override's nodes have none.
  if (mark.line >= 0) {
    s << ":" << mark.line + 1 << ":" << mark.column + 1;
  } else {
    s << " (command-line override)";
  }
  return s.str();
}

std::string Shown(const YAML::Node& value) {
  if (value.IsScalar()) return "'" + value.Scalar() + "'";
  if (value.IsSequence()) return "a list";
  if (value.IsMap()) return "a mapping";
  return "nothing";
}

std::string RangeText(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

}  // namespace

std::string YamlReader::FileText(const std::string& path) {
  // yaml-cpp reads a folder as a stream that fails mid-read ("basic_filebuf::underflow").
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a folder, expected a YAML scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

YamlReader YamlReader::LoadFile(const std::string& path, const std::vector<YamlOverride>& overrides) {
  return Parse(FileText(path), path, overrides);
}

YamlReader YamlReader::Parse(const std::string& text, const std::string& file_name,
                             const std::vector<YamlOverride>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {  // DeepRecursion included
    throw InputError(Position(file_name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  auto file = std::make_shared<const std::string>(file_name);
  if (!root.IsMap()) throw InputError(file_name + ": expected a YAML mapping at the top level");
  for (const YamlOverride& o : overrides) ApplyOverride(root, o);
  return YamlReader(root, file, "", root.Mark());
}

YamlReader::YamlReader(YAML::Node node, std::shared_ptr<const std::string> file, std::string path,
                       YAML::Mark mark)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      mark_(mark),
      used_(std::make_shared<std::set<std::string>>()) {
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      throw InputError(Position(*file_, kv.first.Mark()) + ": key '" + KeyPath(key) +
                       "' appears twice");
    }
  }
}

std::string YamlReader::KeyPath(const std::string& key) const {
  if (path_.empty()) return key;
  if (key.empty()) return path_;
  return path_ + "." + key;
}

std::string YamlReader::Where(const std::string& key) const {
  YAML::Mark mark = mark_;
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == key) {
      mark = kv.second.Mark();  // none when an override gave the value: Position says so
      break;
    }
  }
  return Position(*file_, mark) + ": key '" + KeyPath(key) + "'";
}

void YamlReader::Fail(const std::string& key, const std::string& expected) const {
  if (key.empty()) throw InputError(Position(*file_, mark_) + ": '" + path_ + "': " + expected);
  throw InputError(Where(key) + ": " + expected);
}

bool YamlReader::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

YAML::Node YamlReader::Get(const std::string& key) const {
  used_->insert(key);
  return node_[key];
}

double YamlReader::ToReal(const std::string& key, const YAML::Node& value, double lo,
                          double hi) const {
  double x = 0.0;
  bool ok = value.IsScalar();
  if (ok) {
    try {
      x = value.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(x) || x < lo || x > hi) {
    Fail(key, "expected a number in " + RangeText(lo, hi) + ", got " + Shown(value));
  }
  return x;
}

double YamlReader::Real(const std::string& key, double lo, double hi) const {
  if (!Has(key)) Fail(key, "is required (a number in " + RangeText(lo, hi) + ")");
  return ToReal(key, Get(key), lo, hi);
}

double YamlReader::Real(const std::string& key, double fallback, double lo, double hi) const {
  if (!Has(key)) return fallback;
  return ToReal(key, Get(key), lo, hi);
}

std::int64_t YamlReader::Integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                 std::int64_t hi) const {
  if (!Has(key)) return fallback;
  const YAML::Node value = Get(key);
  std::int64_t x = 0;
  bool ok = value.IsScalar();
  if (ok) {
    try {
      x = value.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || x < lo || x > hi) {
    Fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + Shown(value));
  }
  return x;
}

std::string YamlReader::Text(const std::string& key) const {
  if (!Has(key)) Fail(key, "is required (a string)");
  const YAML::Node value = Get(key);
  if (!value.IsScalar() || value.Scalar().empty()) {
    Fail(key, "expected a non-empty string, got " + Shown(value));
  }
  return value.Scalar();
}

std::string YamlReader::Text(const std::string& key, const std::string& fallback) const {
  return Has(key) ? Text(key) : fallback;
}

std::string YamlReader::Choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& options) const {
  const std::string value = Text(key, fallback);
  for (const auto& o : options) {
    if (o == value) return value;
  }
  std::string list;
  for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
  Fail(key, "expected one of " + list + ", got '" + value + "'");
}

bool YamlReader::Flag(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  const YAML::Node value = Get(key);
  try {
    if (value.IsScalar()) return value.as<bool>();
  } catch (const YAML::Exception&) {
  }
  Fail(key, "expected true or false, got " + Shown(value));
}

std::vector<double> YamlReader::Reals(const std::string& key, std::size_t count, double lo,
                                      double hi) const {
  if (!Has(key)) Fail(key, "is required (a list of " + std::to_string(count) + " numbers)");
  const YAML::Node value = Get(key);
  if (!value.IsSequence() || value.size() != count) {
    Fail(key, "expected a list of " + std::to_string(count) + " numbers, got " + Shown(value));
  }
  std::vector<double> out;
  for (const auto& item : value) out.push_back(ToReal(key, item, lo, hi));
  return out;
}

std::vector<double> YamlReader::Reals(const std::string& key, const std::vector<double>& fallback,
                                      double lo, double hi) const {
  return Has(key) ? Reals(key, fallback.size(), lo, hi) : fallback;
}

std::vector<double> YamlReader::RealList(const std::string& key, double lo, double hi) const {
  if (!Has(key)) return {};
  const YAML::Node value = Get(key);
  if (!value.IsSequence()) Fail(key, "expected a list of numbers, got " + Shown(value));
  std::vector<double> out;
  for (const auto& item : value) out.push_back(ToReal(key, item, lo, hi));
  return out;
}

YamlReader YamlReader::Map(const std::string& key) const {
  if (!Has(key)) Fail(key, "is required (a mapping)");
  const YAML::Node value = Get(key);
  if (!value.IsMap()) Fail(key, "expected a mapping, got " + Shown(value));
  return YamlReader(value, file_, KeyPath(key), value.Mark());
}

std::vector<YamlReader> YamlReader::Sequence(const std::string& key, bool allow_empty) const {
  if (!Has(key)) {
    if (allow_empty) return {};
    Fail(key, "is required (a list of mappings)");
  }
  const YAML::Node value = Get(key);
  if (!value.IsSequence()) Fail(key, "expected a list of mappings, got " + Shown(value));
  if (value.size() == 0 && !allow_empty) Fail(key, "expected at least one entry");
  std::vector<YamlReader> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item_path = KeyPath(key) + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) {
      throw InputError(Position(*file_, value[i].Mark()) + ": key '" + item_path +
                       "': expected a mapping, got " + Shown(value[i]));
    }
    out.push_back(YamlReader(value[i], file_, item_path, value[i].Mark()));
  }
  return out;
}

void YamlReader::Finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_->count(key)) {
      throw InputError(Position(*file_, kv.first.Mark()) + ": unknown key '" + KeyPath(key) +
                       "' (see docs/scene-format.md)");
    }
  }
}

}  // namespace marssim::core
