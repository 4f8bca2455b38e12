#include "seedbed/core/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace seedbed {

struct Config::State {
  std::string origin;
  YAML::Node root;
  std::set<std::string> used;  // dotted paths read (maps, sequences and scalars)
  // With includes: the file every dotted path came from (absent: `origin`).
  std::map<std::string, std::string> key_origin;
  std::vector<std::string> included;
  std::string OriginOfPath(const std::string& path) const;
};

std::string Config::State::OriginOfPath(const std::string& path) const {
  if (key_origin.empty()) return origin;
  std::string p = path;
  while (true) {
    auto it = key_origin.find(p);
    if (it != key_origin.end()) return it->second;
    const std::size_t dot = p.rfind('.');
    if (dot == std::string::npos) return origin;
    p.resize(dot);
  }
}

namespace {

std::string Join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::vector<std::string> Split(std::string_view s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    std::size_t pos = s.find(sep, start);
    parts.emplace_back(s.substr(start, pos - start));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return parts;
}

bool IsIndex(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

void ApplyOverride(YAML::Node root, const std::string& text, const std::string& origin) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    Fail("--set '", text, "': expected key.path=value");
  }
  std::string path = text.substr(0, eq);
  std::string value_text = text.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    Fail("--set '", text, "': value is not valid YAML: ", e.msg);
  }
  auto parts = Split(path, '.');
  YAML::Node node = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (part.empty()) Fail("--set '", text, "': empty key in path");
    bool last = i + 1 == parts.size();
    if (node.IsSequence()) {
      if (!IsIndex(part) || std::stoul(part) >= node.size()) {
        Fail("--set '", text, "': '", part, "' is not an index of the sequence (size ", node.size(),
             ") in ", origin);
      }
      std::size_t index = std::stoul(part);
      if (last) {
        node[index] = value;
      } else {
        node.reset(node[index]);
      }
      continue;
    }
    if (!node.IsMap() && !node.IsNull()) {
      Fail("--set '", text, "': '", part, "' is below a scalar in ", origin);
    }
    if (last) {
      node[part] = value;
    } else {
      YAML::Node next = node[part];
      if (!next.IsDefined() || next.IsNull()) {
        node[part] = YAML::Node(YAML::NodeType::Map);
      }
      YAML::Node child = node[part];
      node.reset(child);
    }
  }
}

// ---- include: --------------------------------------------------------------------------------

using Origins = std::map<std::string, std::string>;

YAML::Node ParseDocument(const std::string& yaml, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    Fail(origin, ": YAML syntax error at line ", e.mark.line + 1, ", column ", e.mark.column + 1,
         ": ", e.msg);
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) Fail(origin, ": the document must be a mapping of keys to values");
  return root;
}

bool IsUnder(const std::string& key, const std::string& path) {
  return key == path || (key.size() > path.size() && key.compare(0, path.size(), path) == 0 &&
                         key[path.size()] == '.');
}

void EraseBelow(Origins& origins, const std::string& path) {
  for (auto it = origins.begin(); it != origins.end();) {
    it = IsUnder(it->first, path) ? origins.erase(it) : std::next(it);
  }
}

// Records `file` as the origin of every path in `node` below `path`.
void RecordAll(const YAML::Node& node, const std::string& path, const std::string& file,
               Origins& origins) {
  if (!path.empty()) origins[path] = file;
  if (node.IsMap()) {
    for (const auto& kv : node) RecordAll(kv.second, Join(path, kv.first.Scalar()), file, origins);
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      RecordAll(node[i], StrCat(path, path.empty() ? "" : ".", i), file, origins);
    }
  }
}

// Merges `over` onto the mapping `base` in place: mappings key by key, any other value replaces
// the one in `base` whole. The origins of replaced paths become those of `over`.
void MergeInto(YAML::Node base, Origins& base_origins, const YAML::Node& over,
               const Origins& over_origins, const std::string& path) {
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    const std::string sub = Join(path, key);
    const YAML::Node& const_base = base;
    YAML::Node existing = const_base[key];
    if (existing.IsDefined() && existing.IsMap() && kv.second.IsMap()) {
      MergeInto(existing, base_origins, kv.second, over_origins, sub);
      continue;
    }
    base[key] = YAML::Clone(kv.second);
    EraseBelow(base_origins, sub);
    for (const auto& [p, file] : over_origins) {
      if (IsUnder(p, sub)) base_origins[p] = file;
    }
  }
}

struct Document {
  YAML::Node node;
  Origins origins;
};

// Resolves the top-level `include` of `node` (read from `origin`, whose folder is `dir`):
// the included files merged in order, then `node` on top. `stack` holds the files being read
// (for cycles); `included` collects every file read. The origins of `node`'s own keys are
// recorded only when `record_self` (an included file; the top file is the default origin).
Document ResolveIncludes(YAML::Node node, const std::string& origin,
                         const std::filesystem::path& dir, std::vector<std::string>& stack,
                         std::vector<std::string>& included, bool record_self) {
  namespace fs = std::filesystem;
  Document doc;
  const YAML::Node& const_node = node;
  const YAML::Node include = const_node["include"];
  Origins own;
  if (record_self) RecordAll(node, "", origin, own);
  if (!include.IsDefined()) {
    doc.node = node;
    doc.origins = std::move(own);
    return doc;
  }
  std::vector<std::string> names;
  if (include.IsScalar()) {
    names.push_back(include.Scalar());
  } else if (include.IsSequence()) {
    for (const auto& item : include) {
      if (!item.IsScalar()) Fail(origin, ": include: every element must be a file name");
      names.push_back(item.Scalar());
    }
  } else if (!include.IsNull()) {
    Fail(origin, ": include: must be a file name or a list of file names");
  }
  node.remove("include");
  EraseBelow(own, "include");
  YAML::Node merged(YAML::NodeType::Map);
  Origins merged_origins;
  for (const std::string& name : names) {
    if (name.empty()) Fail(origin, ": include: empty file name");
    fs::path path(name);
    if (path.is_relative()) path = dir / path;
    path = path.lexically_normal();
    const std::string shown = path.string();
    std::error_code ec;
    const std::string identity = fs::weakly_canonical(path, ec).string();
    for (std::size_t i = 0; i < stack.size(); ++i) {
      if (stack[i] != identity) continue;
      std::string chain;
      for (std::size_t j = i; j < stack.size(); ++j) chain += stack[j] + " -> ";
      Fail(origin, ": include: '", name, "' is already being read (include cycle: ", chain,
           identity, ")");
    }
    std::ifstream in(path);
    if (!in || fs::is_directory(path, ec)) {
      Fail(origin, ": include: cannot open '", name, "' (looked for ", shown, ")");
    }
    std::stringstream text;
    text << in.rdbuf();
    YAML::Node sub = ParseDocument(text.str(), shown);
    included.push_back(shown);
    stack.push_back(identity);
    Document d = ResolveIncludes(sub, shown, path.parent_path(), stack, included, true);
    stack.pop_back();
    MergeInto(merged, merged_origins, d.node, d.origins, "");
  }
  MergeInto(merged, merged_origins, node, own, "");
  doc.node = merged;
  doc.origins = std::move(merged_origins);
  return doc;
}

}  // namespace

Config::Config(std::shared_ptr<State> state, YAML::Node node, std::string path)
    : state_(std::move(state)), node_(node), path_(std::move(path)) {}

Config Config::FromString(const std::string& yaml, const std::vector<std::string>& overrides,
                          const std::string& origin) {
  namespace fs = std::filesystem;
  auto state = std::make_shared<State>();
  state->origin = origin;
  YAML::Node root = ParseDocument(yaml, origin);
  // Includes are relative to the folder of the file the text came from (else the working one).
  std::error_code ec;
  const fs::path dir =
      fs::is_regular_file(origin, ec) ? fs::path(origin).parent_path() : fs::current_path(ec);
  std::vector<std::string> stack{fs::weakly_canonical(origin, ec).string()};
  Document doc = ResolveIncludes(root, origin, dir, stack, state->included, false);
  state->root = doc.node;
  if (!state->included.empty()) state->key_origin = std::move(doc.origins);
  for (const auto& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    if (key == "include" || key.rfind("include.", 0) == 0) {
      Fail("--set '", o, "': includes are read from config files; write `include:` in ", origin);
    }
    ApplyOverride(state->root, o, origin);
    EraseBelow(state->key_origin, key);
  }
  return Config(state, state->root, "");
}

Config Config::LoadFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) Fail("cannot open config file '", path, "'");
  std::stringstream text;
  text << in.rdbuf();
  return FromString(text.str(), overrides, path);
}

Config Config::Empty() { return FromString("{}", {}, "<defaults>"); }

const std::string& Config::Origin() const { return state_->origin; }

std::string Config::OriginOf(std::string_view key) const {
  return state_->OriginOfPath(KeyPath(key));
}

const std::vector<std::string>& Config::IncludedFiles() const { return state_->included; }

std::string Config::KeyPath(std::string_view key) const { return Join(path_, key); }

void Config::FailAt(std::string_view key, const std::string& what) const {
  Fail(OriginOf(key), ": ", KeyPath(key), what.rfind("= ", 0) == 0 ? " " : ": ", what);
}

YAML::Node Config::Lookup(std::string_view key) const {
  if (!node_.IsMap()) return YAML::Node();
  const YAML::Node& n = node_;
  YAML::Node child = n[std::string(key)];
  return child;
}

bool Config::Has(std::string_view key) const {
  YAML::Node child = Lookup(key);
  return child.IsDefined() && !child.IsNull();
}

void Config::MarkKey(std::string_view key) const { state_->used.insert(KeyPath(key)); }

Config Config::Child(std::string_view key) const {
  YAML::Node child = Lookup(key);
  if (!child.IsDefined() || child.IsNull()) FailAt(key, "missing (a mapping is required)");
  if (!child.IsMap()) FailAt(key, "must be a mapping of keys to values");
  MarkKey(key);
  return Config(state_, child, KeyPath(key));
}

Config Config::ChildOrEmpty(std::string_view key) const {
  if (!Has(key)) {
    if (!node_.IsMap()) FailAt(key, "parent is not a mapping");
    YAML::Node mutable_node = node_;
    mutable_node[std::string(key)] = YAML::Node(YAML::NodeType::Map);
  }
  return Child(key);
}

Config Config::List(std::string_view key) const {
  YAML::Node child = Lookup(key);
  if (!child.IsDefined() || child.IsNull()) FailAt(key, "missing (a list is required)");
  if (!child.IsSequence()) FailAt(key, "must be a list");
  MarkKey(key);
  return Config(state_, child, KeyPath(key));
}

Config Config::ListOrEmpty(std::string_view key) const {
  if (!Has(key)) {
    if (!node_.IsMap()) FailAt(key, "parent is not a mapping");
    YAML::Node mutable_node = node_;
    mutable_node[std::string(key)] = YAML::Node(YAML::NodeType::Sequence);
  }
  return List(key);
}

Config Config::Element(std::size_t i) const {
  if (!node_.IsSequence()) Fail(state_->OriginOfPath(path_), ": ", path_, ": must be a sequence");
  if (i >= node_.size()) {
    Fail(state_->OriginOfPath(path_), ": ", path_, ": index ", i, " out of range");
  }
  std::string path = StrCat(path_, ".", i);
  state_->used.insert(path);
  const YAML::Node& n = node_;
  return Config(state_, n[i], path);
}

std::vector<std::string> Config::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

namespace {

template <class T>
struct Name;
template <>
struct Name<double> {
  static constexpr const char* kValue = "a number";
};
template <>
struct Name<int> {
  static constexpr const char* kValue = "an integer";
};
template <>
struct Name<long> {
  static constexpr const char* kValue = "an integer";
};
template <>
struct Name<bool> {
  static constexpr const char* kValue = "true or false";
};
template <>
struct Name<std::string> {
  static constexpr const char* kValue = "a string";
};
template <class T>
struct Name<std::vector<T>> {
  static constexpr const char* kValue = "a list";
};

template <class T>
void CheckFinite(const T&, const std::string&, const std::string&) {}
void CheckFinite(const double& v, const std::string& origin, const std::string& path) {
  if (!std::isfinite(v)) Fail(origin, ": ", path, " = ", v, ": must be a finite number");
}
void CheckFinite(const std::vector<double>& v, const std::string& origin, const std::string& path) {
  for (double x : v) CheckFinite(x, origin, path);
}

}  // namespace

template <class T>
T Config::Convert(const YAML::Node& node, const std::string& path) const {
  T value;
  try {
    if constexpr (std::is_same_v<T, double>) {
      // yaml-cpp reads "nan"/"inf" spellings; report them as non-finite rather than as bad text.
      value = node.as<double>();
    } else {
      value = node.as<T>();
    }
  } catch (const YAML::Exception&) {
    std::string shown = node.IsScalar() ? "'" + node.Scalar() + "'" : "a non-scalar value";
    Fail(state_->OriginOfPath(path), ": ", path, ": expected ", Name<T>::kValue, ", got ", shown);
  }
  CheckFinite(value, state_->OriginOfPath(path), path);
  return value;
}

template <class T>
T Config::Get(std::string_view key, const T& default_value) const {
  if (!Has(key)) {
    if (!node_.IsMap()) FailAt(key, "parent is not a mapping");
    YAML::Node mutable_node = node_;
    mutable_node[std::string(key)] = default_value;
    MarkKey(key);
    return default_value;
  }
  MarkKey(key);
  return Convert<T>(Lookup(key), KeyPath(key));
}

template <class T>
T Config::Require(std::string_view key) const {
  if (!Has(key)) FailAt(key, "missing (required)");
  MarkKey(key);
  return Convert<T>(Lookup(key), KeyPath(key));
}

template <class T>
std::optional<T> Config::Optional(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  MarkKey(key);
  return Convert<T>(Lookup(key), KeyPath(key));
}

template <class T>
T Config::As() const {
  state_->used.insert(path_);
  return Convert<T>(node_, path_);
}

#define SEEDBED_CONFIG_INSTANTIATE(T)                                    \
  template T Config::Get<T>(std::string_view, const T&) const;           \
  template T Config::Require<T>(std::string_view) const;                 \
  template std::optional<T> Config::Optional<T>(std::string_view) const; \
  template T Config::As<T>() const;

SEEDBED_CONFIG_INSTANTIATE(double)
SEEDBED_CONFIG_INSTANTIATE(int)
SEEDBED_CONFIG_INSTANTIATE(long)
SEEDBED_CONFIG_INSTANTIATE(bool)
SEEDBED_CONFIG_INSTANTIATE(std::string)
SEEDBED_CONFIG_INSTANTIATE(std::vector<double>)
SEEDBED_CONFIG_INSTANTIATE(std::vector<int>)
SEEDBED_CONFIG_INSTANTIATE(std::vector<std::string>)
#undef SEEDBED_CONFIG_INSTANTIATE

double Config::Positive(std::string_view key, double default_value) const {
  double v = Get<double>(key, default_value);
  if (!(v > 0)) FailAt(key, StrCat("= ", v, ": must be > 0"));
  return v;
}

double Config::NonNegative(std::string_view key, double default_value) const {
  double v = Get<double>(key, default_value);
  if (!(v >= 0)) FailAt(key, StrCat("= ", v, ": must be >= 0"));
  return v;
}

double Config::InRange(std::string_view key, double default_value, double lo, double hi) const {
  double v = Get<double>(key, default_value);
  if (!(v >= lo && v <= hi)) FailAt(key, StrCat("= ", v, ": must be in [", lo, ", ", hi, "]"));
  return v;
}

double Config::RequirePositive(std::string_view key) const {
  double v = Require<double>(key);
  if (!(v > 0)) FailAt(key, StrCat("= ", v, ": must be > 0"));
  return v;
}

std::string Config::OneOf(std::string_view key, const std::string& default_value,
                          const std::vector<std::string>& choices) const {
  std::string v = Get<std::string>(key, default_value);
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    FailAt(key, StrCat("= '", v, "': must be one of ", list));
  }
  return v;
}

bool Config::SetDefault(std::string_view key, const std::string& yaml) const {
  if (Has(key)) return false;
  if (!node_.IsMap()) FailAt(key, "parent is not a mapping");
  YAML::Node mutable_node = node_;
  mutable_node[std::string(key)] = YAML::Load(yaml);
  return true;
}

void Config::MarkUsed() const {
  std::vector<std::pair<YAML::Node, std::string>> stack{{node_, path_}};
  while (!stack.empty()) {
    auto [node, path] = stack.back();
    stack.pop_back();
    state_->used.insert(path);
    if (node.IsMap()) {
      for (const auto& kv : node) stack.push_back({kv.second, Join(path, kv.first.Scalar())});
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i)
        stack.push_back({node[i], StrCat(path, ".", i)});
    }
  }
}

void Config::CheckAllUsed() const {
  // Depth-first in document order so that the first unknown key in the file is reported.
  struct Item {
    YAML::Node node;
    std::string path;
  };
  std::vector<Item> stack{{node_, path_}};
  while (!stack.empty()) {
    Item item = stack.back();
    stack.pop_back();
    if (item.node.IsMap()) {
      std::vector<Item> children;
      for (const auto& kv : item.node) {
        std::string key = kv.first.Scalar();
        std::string path = Join(item.path, key);
        if (!state_->used.count(path)) {
          std::string best;
          std::size_t best_d = 4;
          for (const auto& other : item.node) {
            std::string cand = other.first.Scalar();
            if (cand == key || !state_->used.count(Join(item.path, cand))) continue;
            std::size_t d = EditDistance(key, cand);
            if (d < best_d) best_d = d, best = cand;
          }
          Fail(state_->OriginOfPath(path), ": unknown key '", path, "'",
               best.empty() ? std::string()
                            : StrCat(" (did you mean '", Join(item.path, best), "'?)"));
        }
        children.push_back({kv.second, path});
      }
      for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
    } else if (item.node.IsSequence()) {
      for (std::size_t i = item.node.size(); i-- > 0;) {
        stack.push_back({item.node[i], StrCat(item.path, ".", i)});
      }
    }
  }
}

std::string Config::Dump() const {
  YAML::Emitter out;
  out << node_;
  return out.c_str();
}

}  // namespace seedbed
