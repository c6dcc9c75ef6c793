#include "compare/markup_escape.h"

namespace sssval {

std::string XmlEscape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default: {
                const auto u = static_cast<unsigned char>(c);
                // XML 1.0 allows only tab, LF and CR below 0x20 (and not even as references).
                out += (u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f ? '?' : c;
            }
        }
    }
    return out;
}

}  // namespace sssval
