#pragma once
// The one YAML reader of wsr (docs/configuration.md). Every loader reads its section through a Node:
// typed getters with ranges and defaults, and one error type that names the file, the line and column
// of the offending node and the dotted key path:
//   config/robots/rx.yaml:97:13: aoa_engine.bearing.method: 'foo' is not one of: planar_free_scale, ...
// Unknown keys: every lookup records the key it asked for (present or not); Close() then rejects any
// key of the section, at any depth, that no loader asked for (typos must not fall back to defaults).
// A loader closes the section it owns; the service shell closes the whole file.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "wsr/core/error.hpp"

namespace wsr::config {

enum class ConfigErrorKind {
  kFileNotFound,  // the file cannot be opened
  kYamlSyntax,    // not valid YAML (or a key given twice)
  kUnknownKey,    // a key no loader asked for (usually a typo)
  kMissingKey,    // a required key is absent
  kWrongType,     // e.g. a word where a number is expected, a fraction where a whole number is
  kOutOfRange,    // a number outside its range
  kNotFinite,     // NaN or infinity
  kInvalidValue,  // a value not among the choices, or failing a loader's own check
};
const char* ToString(ConfigErrorKind kind);

class ConfigError : public InputError {
 public:
  ConfigError(ConfigErrorKind kind, const std::string& message) : InputError(message), kind_(kind) {}
  ConfigErrorKind kind() const { return kind_; }

 private:
  ConfigErrorKind kind_;
};

// A YAML map (a section) with its dotted path. Cheap to copy; copies share the file's record of the
// keys asked for. Not thread-safe.
class Node {
 public:
  // Loads a file; relative paths in it resolve against its directory.
  static Node LoadFile(const std::string& path);
  // YAML text; 'source_name' stands for the file name in messages, 'base_dir' for its directory.
  static Node Parse(const std::string& text, const std::string& source_name, const std::string& base_dir = ".");
  // Command-line values as a section: ("peaks.max_count", "3") is peaks: {max_count: "3"}. The values
  // are parsed exactly as YAML scalars are; messages name the flag (--peaks-max-count).
  static Node FromFlags(const std::vector<std::pair<std::string, std::string>>& dotted_keys_and_values);

  // Present and not null (`key:` with no value counts as absent).
  bool Has(const std::string& key) const;

  Node Child(const std::string& key) const;  // a required section
  std::optional<Node> OptionalChild(const std::string& key) const;
  std::vector<Node> List(const std::string& key) const;  // a list of sections; absent = empty

  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  // Finite numbers in [min, max].
  double Double(const std::string& key, double min, double max) const;
  double Double(const std::string& key, double fallback, double min, double max) const;
  // Whole numbers in [min, max] ("3.5" is an error, "360.0" is 360).
  int Int(const std::string& key, int min, int max) const;
  int Int(const std::string& key, int fallback, int min, int max) const;
  int64_t Int64(const std::string& key, int64_t fallback, int64_t min, int64_t max) const;
  bool Bool(const std::string& key) const;
  bool Bool(const std::string& key, bool fallback) const;
  // One of 'choices', compared case-insensitively; returns the choice as spelled in 'choices'. The
  // error lists them.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback) const;
  template <typename E>
  E Enum(const std::string& key, const std::vector<std::pair<std::string, E>>& choices) const {
    return Lookup(choices, Choice(key, Names(choices)));
  }
  template <typename E>
  E Enum(const std::string& key, const std::vector<std::pair<std::string, E>>& choices, E fallback) const {
    return Has(key) ? Enum(key, choices) : fallback;
  }
  // [x, y] / [x, y, z] of finite numbers.
  Eigen::Vector2d Vector2(const std::string& key) const;
  Eigen::Vector3d Vector3(const std::string& key) const;
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback) const;
  // A non-empty path; relative ones resolve against the config file's directory. With a fallback, an
  // absent key or "" gives the fallback as it is.
  std::string Path(const std::string& key) const;
  std::string Path(const std::string& key, const std::string& fallback) const;

  // Accepts 'key' without reading it (another service's section in a shared file).
  void Skip(const std::string& key) const;
  // Throws for the first key under this section, at any depth, that no lookup asked for.
  void Close() const;

  // An error at 'key' (its value's line when present, else this section's).
  [[noreturn]] void Fail(const std::string& key, const std::string& why,
                         ConfigErrorKind kind = ConfigErrorKind::kInvalidValue) const;
  // An error at this section itself.
  [[noreturn]] void FailHere(const std::string& why, ConfigErrorKind kind = ConfigErrorKind::kInvalidValue) const;
  // "file:line:column: path.key" for messages of a loader's own (e.g. a cross-check of two keys);
  // without a key, this section's.
  std::string Where(const std::string& key) const;
  std::string Where() const;

  const std::string& path() const;  // dotted path of this section ("" at the top)
  const std::string& file() const;  // the file as given (or the source name)
  const std::string& dir() const;   // where relative paths resolve

  struct Impl;

 private:
  explicit Node(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  template <typename E>
  static std::vector<std::string> Names(const std::vector<std::pair<std::string, E>>& choices) {
    std::vector<std::string> names;
    for (const auto& c : choices) names.push_back(c.first);
    return names;
  }
  template <typename E>
  static E Lookup(const std::vector<std::pair<std::string, E>>& choices, const std::string& name) {
    for (const auto& c : choices) {
      if (c.first == name) return c.second;
    }
    return choices.front().second;  // unreachable: Choice() returns one of the names
  }

  std::shared_ptr<const Impl> impl_;
};

// ASCII lower case: config spellings (enum names, roles) compare case-insensitively.
std::string AsciiLower(std::string s);

}  // namespace wsr::config
