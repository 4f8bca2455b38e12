// Config: a view of one node of a YAML document, with its dotted path, for reading options
// structs (DESIGN decision 6).
//
// - Every read is recorded; CheckAllUsed() then rejects keys nobody read ("unknown key
//   'roller.sped' (did you mean 'roller.speed_mps'?)").
// - Defaults are written into the document when a key is absent, so Dump() gives the fully
//   resolved config that every output file stores.
// - Numbers must be finite; the typed helpers check bounds and name the key and the bound broken.
// - Overrides "a.b.c=value" (the CLI's --set) are applied before anything is read; the value is
//   parsed as YAML, so lists and maps work too. A sequence element is addressed by its index
//   ("probes.0.x=0.1").
// - Includes: a top-level `include: [base.yaml, material.yaml]` (or one file name) pulls other
//   config files in. They are merged in the order listed (a later file wins over an earlier
//   one), then the including file is merged on top (it wins over everything it includes).
//   Mappings merge key by key; any other value (a number, a string, a list such as
//   contact.pairs) replaces the one below it as a whole. Paths are relative to the including
//   file's folder; included files may include others (a cycle is an error). The `include` key
//   itself is removed, so Dump() shows the merged document. Overrides apply after the merge.
//   Messages about a key name the file the key came from (OriginOf).
//
// Failures throw seedbed::Error with the file name (when loaded from a file) and the key path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "seedbed/core/error.h"

namespace seedbed {

class Config {
 public:
  // Parses a YAML file and applies overrides. A missing or unreadable file, a YAML syntax error
  // (with its line) or a malformed override throws Error.
  static Config LoadFile(const std::string& path, const std::vector<std::string>& overrides = {});
  // Same for a YAML string; `origin` names it in messages.
  static Config FromString(const std::string& yaml, const std::vector<std::string>& overrides = {},
                           const std::string& origin = "<string>");
  // An empty mapping (all defaults).
  static Config Empty();

  // Dotted path of this node ("" for the document root).
  const std::string& Path() const { return path_; }
  // Path of a key below this node, for messages: "roller.speed_mps".
  std::string KeyPath(std::string_view key) const;
  // File (or origin) the document came from: the top-level file, not an included one.
  const std::string& Origin() const;
  // File a key below this node came from: the included file that set it, else Origin().
  std::string OriginOf(std::string_view key) const;
  // Files pulled in by `include`, in the order they were read (empty without includes).
  const std::vector<std::string>& IncludedFiles() const;

  bool Has(std::string_view key) const;
  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsNull() const { return !node_ || node_.IsNull(); }
  std::size_t Size() const { return node_.size(); }

  // A required mapping below this node.
  Config Child(std::string_view key) const;
  // An optional mapping: an empty mapping (inserted into the document) when absent.
  Config ChildOrEmpty(std::string_view key) const;
  // A sequence below this node (required / empty when absent); read it with Size() and Element().
  Config List(std::string_view key) const;
  Config ListOrEmpty(std::string_view key) const;
  // Element i of this node when it is a sequence.
  Config Element(std::size_t i) const;
  // Keys of this mapping in document order.
  std::vector<std::string> Keys() const;

  // Typed reads. T is double, int, long, bool, std::string, or std::vector of those.
  template <class T>
  T Get(std::string_view key, const T& default_value) const;
  template <class T>
  T Require(std::string_view key) const;
  template <class T>
  std::optional<T> Optional(std::string_view key) const;
  // This node's own scalar value.
  template <class T>
  T As() const;

  // Numbers with bounds; the message names the key and the bound it broke.
  double Positive(std::string_view key, double default_value) const;
  double NonNegative(std::string_view key, double default_value) const;
  double InRange(std::string_view key, double default_value, double lo, double hi) const;
  double RequirePositive(std::string_view key) const;
  // A string that must be one of `choices`.
  std::string OneOf(std::string_view key, const std::string& default_value,
                    const std::vector<std::string>& choices) const;

  // Writes `yaml` (parsed as YAML) under `key` if the key is absent; for values a command derives
  // from other keys (the domain of a soil bin). Returns true if it was written.
  bool SetDefault(std::string_view key, const std::string& yaml) const;

  // Marks this whole subtree as read (for nodes handed on verbatim, e.g. to a plugin that
  // validates its own keys).
  void MarkUsed() const;
  // Throws Error naming the first key in the document that nobody read.
  void CheckAllUsed() const;

  // The resolved document (with defaults filled in) as YAML text.
  std::string Dump() const;
  // The underlying node (read-only use).
  const YAML::Node& Node() const { return node_; }

 private:
  struct State;
  Config(std::shared_ptr<State> state, YAML::Node node, std::string path);
  YAML::Node Lookup(std::string_view key) const;
  void MarkKey(std::string_view key) const;
  [[noreturn]] void FailAt(std::string_view key, const std::string& what) const;
  template <class T>
  T Convert(const YAML::Node& node, const std::string& path) const;

  std::shared_ptr<State> state_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace seedbed
