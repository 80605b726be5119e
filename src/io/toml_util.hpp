// Internal helpers of the io room around toml++: parsing with one-line errors, the canonical
// (deterministic) TOML text, value text for messages, --set assignments. Not a public header.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace tribomc::io::detail {

/// Parse TOML text. Not TOML, binary (NUL bytes), too large → ConfigError keyed by
/// "origin" or "origin:line:column". Does not reject an empty document (the caller decides).
toml::table parse_toml(std::string_view text, const std::string& origin);

/// Apply one "--set KEY=VALUE" to the table: KEY dotted, VALUE parsed as a TOML value (a bare
/// string when it is not one). Creates missing tables; replaces the old value. ConfigError on a
/// malformed assignment or when a key on the path is not a table.
void apply_set(toml::table& root, std::string_view assignment);

/// Canonical TOML text of a whole document: top-level tables (and uncertain.NAME,
/// design.target) as [headers], everything else inline; keys in toml++'s (sorted) order;
/// floats in shortest round-trip form; comments and formatting of the source dropped.
std::string canonical_toml(const toml::table& root);

/// Inline TOML text of a value (floats shortest round-trip, always with '.' or an exponent).
std::string inline_toml(const toml::node& n);
/// Inline TOML text shortened to about `max_len` characters, for messages (one line).
std::string value_text(const toml::node& n, std::size_t max_len = 72);
/// "a string", "an integer", "a float", "a boolean", "an array", "a table", "a date/time".
std::string type_phrase(const toml::node& n);
/// A key as TOML writes it: bare when [A-Za-z0-9_-]+, else quoted.
std::string toml_key(std::string_view k);
/// TOML basic string literal with quotes.
std::string toml_string(std::string_view s);
/// Shortest round-trip float text that TOML reads as a float ("1.0", "0.1", "1e-12", "nan").
std::string toml_float(double x);

}  // namespace tribomc::io::detail
