#pragma once
// Text for XML and HTML files we write (JUnit reports, report.html): one escape for both, so
// that a message, title or heading id can never break out of its element or attribute.

#include <string>
#include <string_view>

namespace sssval {

/// \brief text with & < > " ' escaped as entities, and the characters XML 1.0 forbids (control
///        characters other than tab, LF and CR, and DEL) replaced by '?': valid XML 1.0 and
///        HTML text or attribute value (inside double or single quotes) for any input.
std::string XmlEscape(std::string_view text);

}  // namespace sssval
