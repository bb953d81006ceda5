#pragma once
// Escaping of campaign text (run ids, check messages, notes, bench errors) for the JUnit XML and
// the reports. Every function here returns valid UTF-8 without control characters other than
// tab and newline: invalid UTF-8 bytes and other control characters (including CR) become
// U+FFFD, since XML 1.0 cannot carry them at all.
#include <string>
#include <string_view>

namespace hilbench::server::campaign {

/// Valid UTF-8; invalid bytes and control characters other than tab/newline become U+FFFD.
std::string sanitize_text(std::string_view text);
/// XML/HTML character data and attribute values: & < > " ' as entities. Tab and newline are
/// written as &#9; / &#10; so that they survive attribute-value normalization.
std::string xml_escape(std::string_view text);
/// Markdown inline text: the characters that start markup (\ ` * _ [ ] < > |) backslash-escaped,
/// newlines and tabs as spaces, so a value can sit in a table cell.
std::string markdown_escape(std::string_view text);
/// A relative path as a URL path: bytes outside [A-Za-z0-9-._~/] percent-encoded.
std::string url_encode_path(std::string_view path);
/// A number in the shortest form that reads back exactly ("0.1", "3", "nan", "inf", "-inf"),
/// independent of the locale.
std::string format_number(double value);

}  // namespace hilbench::server::campaign
