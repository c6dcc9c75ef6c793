#include "core/json_locate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/fnv1a.h"
#include "core/format.h"

namespace sssval {
namespace {

const char* TypeName(const nlohmann::json& v) {
    if (v.is_boolean()) return "a boolean";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_array()) return "an array";
    if (v.is_object()) return "an object";
    return "null";
}

// Recursive-descent scan of a JSON text that nlohmann::json has already accepted, so the scan
// only needs to find token boundaries, not to validate.
class Scanner {
  public:
    Scanner(std::string_view text, std::string& paths, std::vector<JsonLocator::Entry>& entries)
        : text_(text), paths_(paths), entries_(entries) {}

    void Run() {
        SkipSpace();
        Value(0);
    }

  private:
    // Deeper documents are legal JSON but nothing sssval reads nests this far; stop recording
    // rather than risk the stack.
    static constexpr int kMaxDepth = 256;

    void SkipSpace() {
        while (pos_ < text_.size()) {
            const char c = text_[pos_];
            if (c == '\n') {
                ++line_;
            } else if (c != ' ' && c != '\t' && c != '\r') {
                return;
            }
            ++pos_;
        }
    }

    // Returns the raw token of a string, quotes included.
    std::string_view StringToken() {
        const std::size_t start = pos_++;
        while (pos_ < text_.size() && text_[pos_] != '"') pos_ += text_[pos_] == '\\' ? 2 : 1;
        ++pos_;
        return text_.substr(start, pos_ - start);
    }

    // The scan holds the current value's pointer as one string, path_ (JsonPointer's
    // to_string form), extended and cut back in place: copying a JsonPointer per member made
    // the scan of a 10^5-layer file cost more than linearly (issue 14, point 2).
    void Value(int depth) {
        if (pos_ >= text_.size() || depth > kMaxDepth) {
            pos_ = text_.size();
            return;
        }
        const char c = text_[pos_];
        if (c == '{') {
            Object(depth);
        } else if (c == '[') {
            Array(depth);
        } else if (c == '"') {
            StringToken();
        } else {
            while (pos_ < text_.size() &&
                   std::string_view(",]} \t\r\n").find(text_[pos_]) == std::string_view::npos)
                ++pos_;
        }
    }

    void Object(int depth) {
        ++pos_;  // '{'
        SkipSpace();
        std::unordered_map<std::string, int> seen;
        const std::size_t parent = path_.size();
        while (pos_ < text_.size() && text_[pos_] != '}') {
            const int key_line = line_;
            // The token is valid JSON; let nlohmann decode its escapes (only when it has any:
            // a parser per key made large files slow, issue 14 point 2).
            const std::string_view token = StringToken();
            const std::string key = token.find('\\') == std::string_view::npos
                                        ? std::string(token.substr(1, token.size() - 2))
                                        : nlohmann::json::parse(token).get<std::string>();
            AppendToken(key);
            if (!seen.emplace(key, key_line).second)
                throw JsonInputError(
                    std::to_string(key_line) + ": key '" + DisplayPath(JsonPointer(path_)) +
                    "': duplicate key (first on line " + std::to_string(seen[key]) + ")");
            Record(key_line);
            SkipSpace();
            ++pos_;  // ':'
            SkipSpace();
            Value(depth + 1);
            path_.resize(parent);
            SkipSpace();
            if (pos_ < text_.size() && text_[pos_] == ',') ++pos_;
            SkipSpace();
        }
        ++pos_;  // '}'
    }

    void Array(int depth) {
        ++pos_;  // '['
        SkipSpace();
        const std::size_t parent = path_.size();
        for (std::size_t index = 0; pos_ < text_.size() && text_[pos_] != ']'; ++index) {
            path_ += '/';
            path_ += std::to_string(index);
            Record(line_);
            Value(depth + 1);
            path_.resize(parent);
            SkipSpace();
            if (pos_ < text_.size() && text_[pos_] == ',') ++pos_;
            SkipSpace();
        }
        ++pos_;  // ']'
    }

    void Record(int line) {
        entries_.push_back({Fnv1a64(path_), paths_.size(), path_.size(), line});
        paths_ += path_;
    }

    // RFC 6901's escaping, as JsonPointer::to_string writes it: '~' -> "~0", '/' -> "~1".
    void AppendToken(const std::string& token) {
        path_ += '/';
        for (const char c : token) {
            if (c == '~')
                path_ += "~0";
            else if (c == '/')
                path_ += "~1";
            else
                path_ += c;
        }
    }

    std::string_view text_;
    std::string& paths_;
    std::vector<JsonLocator::Entry>& entries_;
    std::string path_;
    std::size_t pos_ = 0;
    int line_ = 1;
};

}  // namespace

int LineOfOffset(std::string_view text, std::size_t offset) {
    if (offset > text.size()) offset = text.size();
    int line = 1;
    for (std::size_t i = 0; i < offset; ++i)
        if (text[i] == '\n') ++line;
    return line;
}

std::string DisplayPath(const JsonPointer& pointer) {
    if (pointer.empty()) return "(top level)";
    // Rebuild from the root: array indices are the tokens whose parent is an array; without
    // the document we print all-digit tokens as indices, which is what sssval files use.
    std::string out;
    JsonPointer p = pointer;
    std::vector<std::string> tokens;
    while (!p.empty()) {
        tokens.push_back(p.back());
        p.pop_back();
    }
    for (auto it = tokens.rbegin(); it != tokens.rend(); ++it) {
        const bool index = !it->empty() && it->find_first_not_of("0123456789") == std::string::npos;
        if (index) {
            out += "[" + *it + "]";
        } else {
            if (!out.empty()) out += '.';
            out += *it;
        }
    }
    return out;
}

JsonLocator::JsonLocator(std::string_view text) {
    Scanner(text, paths_, entries_).Run();
    // Equal hashes keep text order, so a lookup meets the entries of one hash in a fixed order.
    std::stable_sort(entries_.begin(), entries_.end(),
                     [](const Entry& a, const Entry& b) { return a.hash < b.hash; });
}

int JsonLocator::Line(const JsonPointer& pointer) const {
    JsonPointer p = pointer;
    while (!p.empty()) {
        const std::string key = p.to_string();
        const std::uint64_t hash = Fnv1a64(key);
        auto it = std::lower_bound(entries_.begin(), entries_.end(), hash,
                                   [](const Entry& e, std::uint64_t h) { return e.hash < h; });
        for (; it != entries_.end() && it->hash == hash; ++it)
            if (std::string_view(paths_).substr(it->offset, it->length) == key) return it->line;
        p.pop_back();
    }
    return 1;
}

void CheckJsonDepth(std::string_view text, const std::string& name, int max_depth) {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i;  // the escaped character cannot end the string
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth)
                throw JsonInputError(EscapeForMessage(name) + ":" +
                                     std::to_string(LineOfOffset(text, i)) +
                                     ": nesting deeper than " + std::to_string(max_depth) +
                                     " levels (the nesting-depth limit)");
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

JsonDocument JsonDocument::Load(const std::string& path, const JsonLimits& limits) {
    return Parse(ReadFileBounded(path, limits.max_bytes, limits.kind), path, limits.max_depth);
}

JsonDocument JsonDocument::Parse(std::string text, std::string name, int max_depth) {
    CheckJsonDepth(text, name, max_depth);
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        // e.byte is the 1-based offset of the offending character.
        const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
        std::string what = e.what();
        // Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 5: ".
        const std::size_t colon = what.find(": ");
        if (colon != std::string::npos) what = what.substr(colon + 2);
        throw JsonInputError(EscapeForMessage(
            name + ":" + std::to_string(LineOfOffset(text, offset)) + ": malformed JSON: " + what));
    } catch (const nlohmann::json::out_of_range& e) {
        // A number literal beyond the range of a double ("1e999"): nlohmann reports the token
        // but not its offset, so find the token's first occurrence.
        std::string what = e.what();
        const std::size_t open = what.find('\'');
        const std::size_t close = what.rfind('\'');
        std::size_t offset = 0;
        if (open != std::string::npos && close > open) {
            const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
            if (at != std::string::npos) offset = at;
        }
        const std::size_t colon = what.find("] ");
        if (colon != std::string::npos) what = what.substr(colon + 2);
        throw JsonInputError(
            EscapeForMessage(name + ":" + std::to_string(LineOfOffset(text, offset)) +
                             ": malformed JSON: " + what + " (not a finite double)"));
    }
    try {
        JsonLocator locator(text);
        return JsonDocument(std::move(root), std::move(locator), std::move(name));
    } catch (const JsonInputError& e) {
        throw JsonInputError(EscapeForMessage(name + ":" + e.what()));
    }
}

void JsonDocument::Fail(const JsonPointer& pointer, const std::string& problem) const {
    // Keys and echoed values may hold control characters: never write them raw to a terminal.
    throw JsonInputError(EscapeForMessage(name_ + ":" + std::to_string(Line(pointer)) + ": key '" +
                                          DisplayPath(pointer) + "': " + problem));
}

const nlohmann::json& JsonDocument::At(const JsonPointer& pointer) const {
    if (!root_.contains(pointer)) Fail(pointer, "missing required key");
    return root_.at(pointer);
}

void JsonDocument::CheckObject(const JsonPointer& pointer,
                               std::initializer_list<std::string_view> allowed) const {
    const nlohmann::json& v = At(pointer);
    if (!v.is_object()) Fail(pointer, std::string("must be an object, got ") + TypeName(v));
    for (const auto& [key, value] : v.items()) {
        if (!key.empty() && key[0] == '_') continue;  // comment member
        bool known = false;
        for (std::string_view a : allowed) known = known || a == key;
        if (known) continue;
        std::string list;
        for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        Fail(pointer / key, "unknown key (allowed here: " + list + ")");
    }
}

std::size_t JsonDocument::ArraySize(const JsonPointer& pointer) const {
    const nlohmann::json& v = At(pointer);
    if (!v.is_array()) Fail(pointer, std::string("must be an array, got ") + TypeName(v));
    if (v.empty()) Fail(pointer, "must not be empty");
    return v.size();
}

double JsonDocument::Number(const JsonPointer& pointer) const {
    const nlohmann::json& v = At(pointer);
    if (!v.is_number()) Fail(pointer, std::string("must be a number, got ") + TypeName(v));
    const double x = v.get<double>();
    // nlohmann accepts no NaN literal, but a huge literal like 1e999 parses to inf.
    if (!std::isfinite(x)) Fail(pointer, "must be finite, got " + FormatSignificant(x, 10));
    return x;
}

double JsonDocument::NumberOrInfinity(const JsonPointer& pointer) const {
    const nlohmann::json& v = At(pointer);
    if (v.is_string()) {
        const std::string s = v.get<std::string>();
        if (s == "inf" || s == "infinity") return std::numeric_limits<double>::infinity();
        Fail(pointer, "must be a number or \"inf\", got \"" + s + "\"");
    }
    return Number(pointer);
}

std::uint64_t JsonDocument::Unsigned(const JsonPointer& pointer) const {
    const nlohmann::json& v = At(pointer);
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    if (v.is_number_integer()) Fail(pointer, "must be >= 0, got " + v.dump());
    const double x = Number(pointer);
    // 2^63: larger counts are rejected here rather than wrapped.
    if (x < 0 || x != std::floor(x) || x >= 9.2233720368547758e18)
        Fail(pointer, "must be a non-negative integer, got " + FormatSignificant(x, 10));
    return static_cast<std::uint64_t>(x);
}

std::string JsonDocument::String(const JsonPointer& pointer) const {
    const nlohmann::json& v = At(pointer);
    if (!v.is_string()) Fail(pointer, std::string("must be a string, got ") + TypeName(v));
    return v.get<std::string>();
}

bool JsonDocument::Bool(const JsonPointer& pointer) const {
    const nlohmann::json& v = At(pointer);
    if (!v.is_boolean()) Fail(pointer, std::string("must be true or false, got ") + TypeName(v));
    return v.get<bool>();
}

std::optional<double> JsonDocument::OptionalNumber(const JsonPointer& pointer) const {
    if (!Has(pointer)) return std::nullopt;
    return Number(pointer);
}

}  // namespace sssval
