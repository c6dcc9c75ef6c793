#pragma once
// A small, strict XML 1.0 reader for tests: elements, attributes, character data, the five
// predefined entities, numeric character references, comments and the XML declaration. It
// rejects what a real parser rejects in that subset (unbalanced tags, unquoted or duplicate
// attributes, raw '<' or '&' in text, undefined entities, forbidden control characters, text
// after the root), so a report that reads back here is well-formed. Written independently of
// compare/junit.cpp so the JUnit test does not read the writer's output with the writer's code.

#include <cctype>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sssval::test {

struct XmlElement {
    std::string name;
    std::map<std::string, std::string> attributes;
    std::string text;  ///< concatenated character data directly inside this element
    std::vector<std::unique_ptr<XmlElement>> children;

    std::vector<const XmlElement*> Children(std::string_view tag) const {
        std::vector<const XmlElement*> out;
        for (const auto& c : children)
            if (c->name == tag) out.push_back(c.get());
        return out;
    }
    std::string Attr(const std::string& key) const {
        const auto it = attributes.find(key);
        if (it == attributes.end())
            throw std::runtime_error("no attribute " + key + " on <" + name + ">");
        return it->second;
    }
};

class XmlReader {
  public:
    static std::unique_ptr<XmlElement> Parse(std::string_view text) {
        XmlReader r(text);
        r.Prolog();
        auto root = r.Element();
        r.Misc();
        if (r.pos_ != text.size()) r.Fail("content after the root element");
        return root;
    }

  private:
    explicit XmlReader(std::string_view text) : s_(text) {}

    [[noreturn]] void Fail(const std::string& why) const {
        throw std::runtime_error("XML error at byte " + std::to_string(pos_) + ": " + why);
    }
    bool Starts(std::string_view p) const { return s_.substr(pos_, p.size()) == p; }
    void Expect(std::string_view p) {
        if (!Starts(p)) Fail("expected '" + std::string(p) + "'");
        pos_ += p.size();
    }
    void Space() {
        while (pos_ < s_.size() &&
               (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
            ++pos_;
    }
    void CheckChar(unsigned char c) const {
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') Fail("forbidden control character");
    }
    void Prolog() {
        if (Starts("<?xml")) {
            const auto end = s_.find("?>", pos_);
            if (end == std::string_view::npos) Fail("unterminated XML declaration");
            pos_ = end + 2;
        }
        Misc();
    }
    void Misc() {
        while (true) {
            Space();
            if (!Starts("<!--")) return;
            const auto end = s_.find("-->", pos_ + 4);
            if (end == std::string_view::npos) Fail("unterminated comment");
            pos_ = end + 3;
        }
    }
    static bool NameChar(char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
               c == ':';
    }
    std::string Name() {
        const std::size_t start = pos_;
        if (pos_ >= s_.size() || !(std::isalpha(static_cast<unsigned char>(s_[pos_])) ||
                                   s_[pos_] == '_' || s_[pos_] == ':'))
            Fail("expected a name");
        while (pos_ < s_.size() && NameChar(s_[pos_])) ++pos_;
        return std::string(s_.substr(start, pos_ - start));
    }
    // Decodes one reference after '&'.
    std::string Reference() {
        const auto end = s_.find(';', pos_);
        if (end == std::string_view::npos) Fail("unterminated entity reference");
        const std::string_view ref = s_.substr(pos_, end - pos_);
        pos_ = end + 1;
        if (ref == "amp") return "&";
        if (ref == "lt") return "<";
        if (ref == "gt") return ">";
        if (ref == "quot") return "\"";
        if (ref == "apos") return "'";
        if (ref.size() > 1 && ref[0] == '#') {
            const bool hex = ref[1] == 'x';
            const std::uint32_t code = static_cast<std::uint32_t>(
                std::stoul(std::string(ref.substr(hex ? 2 : 1)), nullptr, hex ? 16 : 10));
            if (code < 0x20 && code != 9 && code != 10 && code != 13)
                Fail("forbidden character reference");
            if (code < 0x80) return std::string(1, static_cast<char>(code));
            Fail("non-ASCII character reference not supported by this reader");
        }
        Fail("undefined entity &" + std::string(ref) + ";");
    }
    std::string AttributeValue() {
        if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) Fail("unquoted attribute");
        const char quote = s_[pos_++];
        std::string value;
        while (pos_ < s_.size() && s_[pos_] != quote) {
            const char c = s_[pos_];
            if (c == '<') Fail("'<' in an attribute value");
            CheckChar(static_cast<unsigned char>(c));
            ++pos_;
            if (c == '&') {
                value += Reference();
            } else {
                value += c;
            }
        }
        Expect(std::string_view(&quote, 1));
        return value;
    }
    std::unique_ptr<XmlElement> Element() {
        Expect("<");
        auto e = std::make_unique<XmlElement>();
        e->name = Name();
        while (true) {
            Space();
            if (Starts("/>")) {
                pos_ += 2;
                return e;
            }
            if (Starts(">")) {
                ++pos_;
                break;
            }
            const std::string key = Name();
            Space();
            Expect("=");
            Space();
            if (!e->attributes.emplace(key, AttributeValue()).second)
                Fail("duplicate attribute " + key);
        }
        while (true) {
            if (pos_ >= s_.size()) Fail("unterminated element <" + e->name + ">");
            if (Starts("</")) {
                pos_ += 2;
                if (Name() != e->name) Fail("mismatched end tag for <" + e->name + ">");
                Space();
                Expect(">");
                return e;
            }
            if (Starts("<!--")) {
                const auto end = s_.find("-->", pos_ + 4);
                if (end == std::string_view::npos) Fail("unterminated comment");
                pos_ = end + 3;
            } else if (Starts("<")) {
                e->children.push_back(Element());
            } else if (s_[pos_] == '&') {
                ++pos_;
                e->text += Reference();
            } else {
                if (s_[pos_] == '>' && pos_ >= 2 && s_.substr(pos_ - 2, 2) == "]]")
                    Fail("']]>' in text");
                CheckChar(static_cast<unsigned char>(s_[pos_]));
                e->text += s_[pos_++];
            }
        }
    }

    std::string_view s_;
    std::size_t pos_ = 0;
};

}  // namespace sssval::test
