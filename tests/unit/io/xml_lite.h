// A minimal, strict XML reader for tests: elements, attributes, character data, the XML
// declaration, DOCTYPE and comments. It rejects mismatched or unclosed tags, duplicate
// attributes, unknown entities and text outside the root element, which is what checking a
// generated XDMF file for well-formedness needs.
#pragma once

#include <cctype>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace seedbed::io::testing {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // concatenated character data directly inside this element
  std::vector<std::unique_ptr<XmlElement>> children;

  std::vector<const XmlElement*> Children(const std::string& tag) const {
    std::vector<const XmlElement*> out;
    for (const auto& c : children) {
      if (c->name == tag) out.push_back(c.get());
    }
    return out;
  }
  const XmlElement& Child(const std::string& tag) const {
    const auto all = Children(tag);
    if (all.size() != 1) {
      throw std::runtime_error(name + ": expected one <" + tag + ">, found " +
                               std::to_string(all.size()));
    }
    return *all.front();
  }
  const std::string& Attr(const std::string& key) const {
    const auto it = attributes.find(key);
    if (it == attributes.end()) throw std::runtime_error(name + ": no attribute " + key);
    return it->second;
  }
};

class XmlReader {
 public:
  static std::unique_ptr<XmlElement> Parse(const std::string& text) {
    XmlReader r(text);
    return r.Document();
  }

 private:
  explicit XmlReader(const std::string& text) : s_(text) {}

  [[noreturn]] void Error(const std::string& what) const {
    throw std::runtime_error("XML offset " + std::to_string(i_) + ": " + what);
  }
  bool StartsWith(const char* p) const { return s_.compare(i_, std::string(p).size(), p) == 0; }
  void SkipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void SkipPast(const char* end) {
    const auto pos = s_.find(end, i_);
    if (pos == std::string::npos) Error(std::string("missing ") + end);
    i_ = pos + std::string(end).size();
  }
  void SkipMisc() {
    while (true) {
      SkipSpace();
      if (StartsWith("<?")) {
        SkipPast("?>");
      } else if (StartsWith("<!--")) {
        SkipPast("-->");
      } else if (StartsWith("<!DOCTYPE")) {
        SkipPast(">");
      } else {
        return;
      }
    }
  }
  std::string Name() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' ||
                              s_[i_] == ':' || s_[i_] == '-' || s_[i_] == '.')) {
      ++i_;
    }
    if (i_ == start) Error("expected a name");
    return s_.substr(start, i_ - start);
  }
  std::string Decode(const std::string& raw) const {
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') throw std::runtime_error("'<' in character data or attribute");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const auto semi = raw.find(';', k);
      if (semi == std::string::npos) throw std::runtime_error("unterminated entity");
      const std::string ent = raw.substr(k + 1, semi - k - 1);
      if (ent == "amp") {
        out += '&';
      } else if (ent == "lt") {
        out += '<';
      } else if (ent == "gt") {
        out += '>';
      } else if (ent == "quot") {
        out += '"';
      } else if (ent == "apos") {
        out += '\'';
      } else {
        throw std::runtime_error("unknown entity &" + ent + ";");
      }
      k = semi;
    }
    return out;
  }
  std::unique_ptr<XmlElement> Element() {
    if (!StartsWith("<")) Error("expected '<'");
    ++i_;
    auto e = std::make_unique<XmlElement>();
    e->name = Name();
    while (true) {
      SkipSpace();
      if (StartsWith("/>")) {
        i_ += 2;
        return e;
      }
      if (StartsWith(">")) {
        ++i_;
        break;
      }
      const std::string key = Name();
      SkipSpace();
      if (!StartsWith("=")) Error("expected '=' after attribute " + key);
      ++i_;
      SkipSpace();
      const char quote = i_ < s_.size() ? s_[i_] : '\0';
      if (quote != '"' && quote != '\'') Error("attribute value must be quoted");
      const auto end = s_.find(quote, i_ + 1);
      if (end == std::string::npos) Error("unterminated attribute value");
      if (!e->attributes.emplace(key, Decode(s_.substr(i_ + 1, end - i_ - 1))).second) {
        Error("duplicate attribute " + key);
      }
      i_ = end + 1;
    }
    while (true) {
      const auto lt = s_.find('<', i_);
      if (lt == std::string::npos) Error("unclosed <" + e->name + ">");
      e->text += Decode(s_.substr(i_, lt - i_));
      i_ = lt;
      if (StartsWith("<!--")) {
        SkipPast("-->");
      } else if (StartsWith("</")) {
        i_ += 2;
        const std::string closing = Name();
        if (closing != e->name) Error("</" + closing + "> closes <" + e->name + ">");
        SkipSpace();
        if (!StartsWith(">")) Error("expected '>'");
        ++i_;
        return e;
      } else {
        e->children.push_back(Element());
      }
    }
  }
  std::unique_ptr<XmlElement> Document() {
    SkipMisc();
    auto root = Element();
    SkipMisc();
    if (i_ != s_.size()) Error("content after the root element");
    return root;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace seedbed::io::testing
