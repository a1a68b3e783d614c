#include "wsr/config/node.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace wsr::config {

const char* ToString(ConfigErrorKind kind) {
  switch (kind) {
    case ConfigErrorKind::kFileNotFound:
      return "file_not_found";
    case ConfigErrorKind::kYamlSyntax:
      return "yaml_syntax";
    case ConfigErrorKind::kUnknownKey:
      return "unknown_key";
    case ConfigErrorKind::kMissingKey:
      return "missing_key";
    case ConfigErrorKind::kWrongType:
      return "wrong_type";
    case ConfigErrorKind::kOutOfRange:
      return "out_of_range";
    case ConfigErrorKind::kNotFinite:
      return "not_finite";
    case ConfigErrorKind::kInvalidValue:
      return "invalid_value";
  }
  return "unknown";
}

namespace {

// What every Node of one file shares: the name for messages, and the keys the loaders asked for.
struct Document {
  std::string file;
  std::string dir;
  bool flags = false;                                  // from the command line: keys are shown as --flags
  std::map<std::string, std::set<std::string>> asked;  // section path -> keys looked up in it
  std::set<std::string> skipped;                       // full key paths accepted unread
};

// A position in the file: 0-based line and column as yaml-cpp reports them; -1 = none.
struct Position {
  int line = -1;
  int column = -1;
};

Position PositionOf(const YAML::Mark& m) { return {m.line, m.column}; }

std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string DirOf(const std::string& file) {
  const auto slash = file.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return file.substr(0, slash);
}

// A bound for messages: whole numbers without an exponent, others with 6 significant digits.
std::string FormatBound(double v) {
  char buf[64];
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  } else {
    std::snprintf(buf, sizeof(buf), "%g", v);
  }
  return buf;
}

bool SpellsNonFinite(const std::string& text) {
  std::string t = AsciiLower(text);
  while (!t.empty() && (t[0] == '+' || t[0] == '-' || t[0] == '.')) t.erase(0, 1);
  return t == "nan" || t == "inf" || t == "infinity";
}

// Rejects keys that are not plain values and keys given twice, anywhere in the tree.
void CheckKeys(const YAML::Node& node, const std::string& file) {
  if (node.IsMap()) {
    std::map<std::string, int> seen;
    for (const auto& kv : node) {
      const YAML::Mark m = kv.first.Mark();
      const std::string where = file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
      if (!kv.first.IsScalar()) throw ConfigError(ConfigErrorKind::kYamlSyntax, where + ": a key must be a name");
      const auto [it, fresh] = seen.emplace(kv.first.Scalar(), m.line + 1);
      if (!fresh) {
        throw ConfigError(
            ConfigErrorKind::kYamlSyntax,
            where + ": '" + kv.first.Scalar() + "' is given twice (first at line " + std::to_string(it->second) + ")");
      }
      CheckKeys(kv.second, file);
    }
  } else if (node.IsSequence()) {
    for (const auto& e : node) CheckKeys(e, file);
  }
}

}  // namespace

struct Node::Impl {
  std::shared_ptr<Document> doc;
  YAML::Node node;  // always a map
  std::string path;
  Position position;  // of the key that names this section (or of the list element)

  // "file:line:col: " (or "file: ") for a position; nothing for flags.
  std::string Location(Position p) const {
    if (doc->flags) return "";
    if (p.line < 0) return doc->file + ": ";
    return doc->file + ":" + std::to_string(p.line + 1) + ":" + std::to_string(p.column + 1) + ": ";
  }
  std::string Display(const std::string& full_path) const {
    if (!doc->flags) return full_path;
    std::string flag = "--" + full_path;
    for (char& c : flag) {
      if (c == '.' || c == '_') c = '-';
    }
    return flag;
  }
  [[noreturn]] void Throw(ConfigErrorKind kind, Position p, const std::string& full_path,
                          const std::string& why) const {
    const std::string shown = Display(full_path);
    throw ConfigError(kind, Location(p) + (shown.empty() ? "" : shown + ": ") + why);
  }

  // The value of 'key' (undefined when absent); records that the key was asked for.
  YAML::Node Value(const std::string& key) const {
    doc->asked[path].insert(key);
    const YAML::Node& map = node;
    return map[key];
  }
  bool Present(const YAML::Node& v) const { return v.IsDefined() && !v.IsNull(); }
  Position KeyPosition(const std::string& key) const {
    for (const auto& kv : node) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return PositionOf(kv.first.Mark());
    }
    return position;
  }
  Position ValuePosition(const std::string& key) const {
    const YAML::Node& map = node;
    const YAML::Node v = map[key];
    if (!v.IsDefined()) return position;
    const Position p = PositionOf(v.Mark());
    return p.line >= 0 ? p : KeyPosition(key);
  }

  // The scalar text of a required key.
  std::string Scalar(const std::string& key) const {
    const YAML::Node v = Value(key);
    if (!Present(v)) Throw(ConfigErrorKind::kMissingKey, position, Join(path, key), "required key is missing");
    if (!v.IsScalar()) {
      Throw(ConfigErrorKind::kWrongType, ValuePosition(key), Join(path, key),
            "must be a single value, not a list or a section");
    }
    return v.Scalar();
  }

  double ParseDouble(const YAML::Node& v, Position p, const std::string& full_path) const {
    if (!v.IsScalar()) Throw(ConfigErrorKind::kWrongType, p, full_path, "must be a number");
    const std::string& text = v.Scalar();
    double d = 0.0;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      if (SpellsNonFinite(text)) Throw(ConfigErrorKind::kNotFinite, p, full_path, "'" + text + "' is not finite");
      Throw(ConfigErrorKind::kWrongType, p, full_path, "'" + text + "' is not a number");
    }
    if (!std::isfinite(d)) Throw(ConfigErrorKind::kNotFinite, p, full_path, "'" + text + "' is not finite");
    return d;
  }

  double Number(const std::string& key, double min, double max) const {
    Scalar(key);  // present, a single value
    const YAML::Node v = Value(key);
    const Position p = ValuePosition(key);
    const double d = ParseDouble(v, p, Join(path, key));
    if (d < min || d > max) {
      Throw(ConfigErrorKind::kOutOfRange, p, Join(path, key),
            v.Scalar() + " is outside [" + FormatBound(min) + ", " + FormatBound(max) + "]");
    }
    return d;
  }

  int64_t Whole(const std::string& key, int64_t min, int64_t max) const {
    const std::string text = Scalar(key);
    const YAML::Node v = Value(key);
    const Position p = ValuePosition(key);
    int64_t n = 0;
    try {
      n = v.as<long long>();
    } catch (const YAML::Exception&) {
      // "360.0" or "1e3" are whole numbers written as reals; "3.5" is not.
      double d = 0.0;
      try {
        d = v.as<double>();
      } catch (const YAML::Exception&) {
        if (SpellsNonFinite(text))
          Throw(ConfigErrorKind::kNotFinite, p, Join(path, key), "'" + text + "' is not finite");
        Throw(ConfigErrorKind::kWrongType, p, Join(path, key), "'" + text + "' is not a whole number");
      }
      if (!std::isfinite(d)) Throw(ConfigErrorKind::kNotFinite, p, Join(path, key), "'" + text + "' is not finite");
      if (d != std::floor(d) || std::abs(d) > 9007199254740992.0) {
        Throw(ConfigErrorKind::kWrongType, p, Join(path, key), "'" + text + "' is not a whole number");
      }
      n = static_cast<int64_t>(d);
    }
    if (n < min || n > max) {
      Throw(ConfigErrorKind::kOutOfRange, p, Join(path, key),
            text + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return n;
  }

  Node MakeChild(const YAML::Node& v, const std::string& full_path, Position p) const {
    auto impl = std::make_shared<Impl>();
    impl->doc = doc;
    impl->node = v;
    impl->path = full_path;
    impl->position = p;
    return Node(std::move(impl));
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const std::string& key) const {
    const YAML::Node v = Value(key);
    if (!Present(v)) Throw(ConfigErrorKind::kMissingKey, position, Join(path, key), "required key is missing");
    if (!v.IsSequence() || v.size() != N) {
      Throw(ConfigErrorKind::kWrongType, ValuePosition(key), Join(path, key),
            N == 2 ? "must be a list of 2 numbers [x, y]" : "must be a list of 3 numbers [x, y, z]");
    }
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) {
      const YAML::Node e = v[i];
      Position p = PositionOf(e.Mark());
      if (p.line < 0) p = ValuePosition(key);
      out[i] = ParseDouble(e, p, Join(path, key) + "[" + std::to_string(i) + "]");
    }
    return out;
  }

  void CloseMap(const YAML::Node& map, const std::string& map_path) const {
    const std::set<std::string>& asked = doc->asked[map_path];
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      const std::string full = Join(map_path, key);
      if (doc->skipped.count(full)) continue;
      if (!asked.count(key)) {
        std::string known;
        for (const auto& k : asked) known += (known.empty() ? "" : ", ") + k;
        Throw(ConfigErrorKind::kUnknownKey, PositionOf(kv.first.Mark()), full,
              "unknown key" +
                  (known.empty() ? std::string(" (this section takes no keys)") : " (known here: " + known + ")"));
      }
      CloseValue(kv.second, full);
    }
  }
  void CloseValue(const YAML::Node& v, const std::string& full) const {
    if (v.IsMap()) {
      CloseMap(v, full);
    } else if (v.IsSequence()) {
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (v[i].IsMap()) CloseMap(v[i], full + "[" + std::to_string(i) + "]");
      }
    }
  }
};

Node Node::LoadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError(ConfigErrorKind::kFileNotFound, path + ": cannot open the file (" + std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path, DirOf(path));
}

Node Node::Parse(const std::string& text, const std::string& source_name, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(ConfigErrorKind::kYamlSyntax, source_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                                                        std::to_string(e.mark.column + 1) +
                                                        ": not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // an empty file
  if (!root.IsMap()) {
    throw ConfigError(ConfigErrorKind::kWrongType,
                      source_name + ":1:1: the top level must be a section (key: value lines)");
  }
  CheckKeys(root, source_name);
  auto impl = std::make_shared<Impl>();
  impl->doc = std::make_shared<Document>();
  impl->doc->file = source_name;
  impl->doc->dir = base_dir;
  impl->node = root;
  impl->position = {0, 0};
  return Node(std::move(impl));
}

Node Node::FromFlags(const std::vector<std::pair<std::string, std::string>>& values) {
  YAML::Node root(YAML::NodeType::Map);
  for (const auto& [dotted, value] : values) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream ss(dotted);
    while (std::getline(ss, part, '.')) parts.push_back(part);
    YAML::Node at = root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!at[parts[i]].IsMap()) at[parts[i]] = YAML::Node(YAML::NodeType::Map);
      at.reset(at[parts[i]]);
    }
    at[parts.back()] = value;
  }
  auto impl = std::make_shared<Impl>();
  impl->doc = std::make_shared<Document>();
  impl->doc->file = "command line";
  impl->doc->dir = ".";
  impl->doc->flags = true;
  impl->node = root;
  return Node(std::move(impl));
}

bool Node::Has(const std::string& key) const { return impl_->Present(impl_->Value(key)); }

Node Node::Child(const std::string& key) const {
  const YAML::Node v = impl_->Value(key);
  if (!impl_->Present(v)) {
    impl_->Throw(ConfigErrorKind::kMissingKey, impl_->position, Join(impl_->path, key), "required section is missing");
  }
  if (!v.IsMap()) {
    impl_->Throw(ConfigErrorKind::kWrongType, impl_->ValuePosition(key), Join(impl_->path, key),
                 "must be a section (key: value lines), not a single value or a list");
  }
  return impl_->MakeChild(v, Join(impl_->path, key), impl_->KeyPosition(key));
}

std::optional<Node> Node::OptionalChild(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

std::vector<Node> Node::List(const std::string& key) const {
  std::vector<Node> out;
  const YAML::Node v = impl_->Value(key);
  if (!impl_->Present(v)) return out;
  const std::string full = Join(impl_->path, key);
  if (!v.IsSequence()) impl_->Throw(ConfigErrorKind::kWrongType, impl_->ValuePosition(key), full, "must be a list");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const YAML::Node e = v[i];
    const std::string element = full + "[" + std::to_string(i) + "]";
    Position p = PositionOf(e.Mark());
    if (p.line < 0) p = impl_->ValuePosition(key);
    if (!e.IsMap()) impl_->Throw(ConfigErrorKind::kWrongType, p, element, "must be a section (key: value lines)");
    out.push_back(impl_->MakeChild(e, element, p));
  }
  return out;
}

std::string Node::String(const std::string& key) const { return impl_->Scalar(key); }

std::string Node::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

double Node::Double(const std::string& key, double min, double max) const { return impl_->Number(key, min, max); }

double Node::Double(const std::string& key, double fallback, double min, double max) const {
  return Has(key) ? Double(key, min, max) : fallback;
}

int Node::Int(const std::string& key, int min, int max) const { return static_cast<int>(impl_->Whole(key, min, max)); }

int Node::Int(const std::string& key, int fallback, int min, int max) const {
  return Has(key) ? Int(key, min, max) : fallback;
}

int64_t Node::Int64(const std::string& key, int64_t fallback, int64_t min, int64_t max) const {
  return Has(key) ? impl_->Whole(key, min, max) : fallback;
}

bool Node::Bool(const std::string& key) const {
  const std::string text = impl_->Scalar(key);
  try {
    return impl_->Value(key).as<bool>();
  } catch (const YAML::Exception&) {
    impl_->Throw(ConfigErrorKind::kWrongType, impl_->ValuePosition(key), Join(impl_->path, key),
                 "'" + text + "' is not true or false");
  }
}

bool Node::Bool(const std::string& key, bool fallback) const { return Has(key) ? Bool(key) : fallback; }

std::string Node::Choice(const std::string& key, const std::vector<std::string>& choices) const {
  const std::string text = impl_->Scalar(key);
  for (const auto& c : choices) {
    if (AsciiLower(c) == AsciiLower(text)) return c;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  impl_->Throw(ConfigErrorKind::kInvalidValue, impl_->ValuePosition(key), Join(impl_->path, key),
               "'" + text + "' is not one of: " + list);
}

std::string Node::Choice(const std::string& key, const std::vector<std::string>& choices,
                         const std::string& fallback) const {
  return Has(key) ? Choice(key, choices) : fallback;
}

Eigen::Vector2d Node::Vector2(const std::string& key) const { return impl_->Vector<2>(key); }

Eigen::Vector3d Node::Vector3(const std::string& key) const { return impl_->Vector<3>(key); }

Eigen::Vector3d Node::Vector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  return Has(key) ? Vector3(key) : fallback;
}

std::string Node::Path(const std::string& key) const {
  const std::string text = impl_->Scalar(key);
  if (text.empty()) Fail(key, "must not be empty");
  if (text[0] == '/') return text;
  const std::string& dir = impl_->doc->dir;
  return dir.back() == '/' ? dir + text : dir + "/" + text;
}

std::string Node::Path(const std::string& key, const std::string& fallback) const {
  if (!Has(key) || String(key).empty()) return fallback;
  return Path(key);
}

void Node::Skip(const std::string& key) const {
  impl_->doc->asked[impl_->path].insert(key);
  impl_->doc->skipped.insert(Join(impl_->path, key));
}

void Node::Close() const { impl_->CloseMap(impl_->node, impl_->path); }

void Node::Fail(const std::string& key, const std::string& why, ConfigErrorKind kind) const {
  impl_->Throw(kind, impl_->ValuePosition(key), Join(impl_->path, key), why);
}

void Node::FailHere(const std::string& why, ConfigErrorKind kind) const {
  impl_->Throw(kind, impl_->position, impl_->path, why);
}

std::string Node::Where(const std::string& key) const {
  return impl_->Location(impl_->ValuePosition(key)) + impl_->Display(Join(impl_->path, key));
}

std::string Node::Where() const { return impl_->Location(impl_->position) + impl_->Display(impl_->path); }

const std::string& Node::path() const { return impl_->path; }
const std::string& Node::file() const { return impl_->doc->file; }
const std::string& Node::dir() const { return impl_->doc->dir; }

std::string AsciiLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace wsr::config
