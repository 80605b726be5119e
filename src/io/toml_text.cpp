// TOML text in and out (see toml_util.hpp), plus key-name suggestions.
//
// The canonical writer is hand-written rather than toml++'s formatter because the scene text is
// compared byte for byte by --resume and stored in result files: it must not depend on the
// library's formatting choices (toml++ 3.3 prints 0.1 as 0.10000000000000001).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <vector>

#include "toml_util.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/model/errors.hpp"

namespace tribomc::io {

namespace detail {

namespace {

constexpr std::size_t kMaxSceneBytes = 16u << 20;  // a scene is a few kB; 16 MiB is surely a wrong file

// One line: control characters (from a parse error quoting the input) become spaces.
std::string one_line(std::string_view s) {
    std::string o(s);
    for (char& c : o)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = ' ';
    return o;
}

bool valid_utf8(std::string_view s) {
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        std::size_t n = c < 0x80 ? 1 : (c >= 0xC2 && c <= 0xDF) ? 2 : (c >= 0xE0 && c <= 0xEF) ? 3 : (c >= 0xF0 && c <= 0xF4) ? 4 : 0;
        if (n == 0 || i + n > s.size()) return false;
        for (std::size_t j = 1; j < n; ++j)
            if ((static_cast<unsigned char>(s[i + j]) & 0xC0u) != 0x80u) return false;
        i += n;
    }
    return true;
}

bool header_children(const std::string& path) { return path.empty() || path == "uncertain" || path == "design"; }

void emit_table(std::string& out, const toml::table& t, const std::string& path) {
    const bool headers = header_children(path);
    std::string body;
    for (auto&& [k, v] : t) {
        if (headers && v.is_table()) continue;
        body += toml_key(k.str()) + " = " + inline_toml(v) + "\n";
    }
    bool has_header_children = false;
    for (auto&& [k, v] : t)
        if (headers && v.is_table()) has_header_children = true;
    if (!path.empty() && (!body.empty() || !has_header_children)) {
        if (!out.empty()) out += "\n";
        out += "[" + path + "]\n";
    }
    out += body;
    if (!headers) return;
    for (auto&& [k, v] : t)
        if (v.is_table()) emit_table(out, *v.as_table(), path.empty() ? toml_key(k.str()) : path + "." + toml_key(k.str()));
}

// Decimal digits with an optional sign, fraction and exponent (underscores as TOML allows).
bool looks_like_number(std::string_view t) {
    std::size_t i = 0, digits = 0;
    auto run = [&] {
        std::size_t n = 0;
        while (i < t.size() && (std::isdigit(static_cast<unsigned char>(t[i])) || (n > 0 && t[i] == '_'))) ++i, ++n;
        return n;
    };
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    digits += run();
    if (digits == 0) return false;
    if (i < t.size() && t[i] == '.') {
        ++i;
        if (run() == 0) return false;
    }
    if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
        ++i;
        if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
        if (run() == 0) return false;
    }
    return i == t.size();
}

}  // namespace

toml::table parse_toml(std::string_view text, const std::string& origin) {
    if (text.size() > kMaxSceneBytes)
        throw ConfigError(origin, fmt::format("{} bytes", text.size()), "a scene file of at most 16 MiB",
                          "file too large for a scene");
    if (const auto z = text.find('\0'); z != std::string_view::npos) {
        const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(z), '\n');
        throw ConfigError(origin, "", "a UTF-8 TOML text file",
                          fmt::format("binary data, not TOML (a NUL byte on line {})", line));
    }
    try {
        return toml::parse(text, std::string_view(origin));
    } catch (const toml::parse_error& e) {
        const auto& b = e.source().begin;
        throw ConfigError(fmt::format("{}:{}:{}", origin, b.line, b.column), "", "TOML 1.0 (https://toml.io)",
                          "not valid TOML: " + one_line(e.description()));
    }
}

void apply_set(toml::table& root, std::string_view assignment) {
    const auto usage = "KEY=VALUE with a dotted KEY, e.g. model.k=0.95 or outputs.series=[\"p\",\"theta\"]";
    const auto eq = assignment.find('=');
    auto trim = [](std::string_view s) {
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
        return s;
    };
    if (eq == std::string_view::npos)
        throw ConfigError("--set", std::string(assignment), usage, "missing '='");
    const std::string_view key = trim(assignment.substr(0, eq));
    const std::string_view text = trim(assignment.substr(eq + 1));
    std::vector<std::string> parts;
    for (std::size_t s = 0;;) {
        const auto d = key.find('.', s);
        parts.emplace_back(trim(key.substr(s, d == std::string_view::npos ? std::string_view::npos : d - s)));
        if (parts.back().empty()) throw ConfigError("--set", std::string(assignment), usage, "empty key part");
        if (d == std::string_view::npos) break;
        s = d + 1;
    }
    if (!valid_utf8(text)) throw ConfigError(std::string(key), one_line(text), "UTF-8 text", "--set value is not valid UTF-8");

    // VALUE as a TOML value: parse "v = VALUE" and accept it when that is the only key
    // (so a VALUE with a newline cannot smuggle in other keys). Otherwise a bare string.
    toml::table parsed;
    bool is_toml = false;
    try {
        parsed = toml::parse("v = " + std::string(text), std::string_view("--set"));
        is_toml = parsed.size() == 1 && parsed.contains("v");
    } catch (const toml::parse_error&) {
        is_toml = false;
    }
    // A number TOML cannot hold (99999999999999999999, 1e400) is not a string the user meant.
    if (!is_toml && looks_like_number(text))
        throw ConfigError(std::string(key), std::string(text),
                          "an integer within +-9223372036854775807 (64 bits) or a float within +-1.8e308",
                          "number out of range");

    toml::table* t = &root;
    std::string path;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        path += (i ? "." : "") + parts[i];
        toml::node* n = t->get(parts[i]);
        if (!n) {
            t->insert_or_assign(parts[i], toml::table{});
            n = t->get(parts[i]);
        }
        if (!n->is_table())
            throw ConfigError(path, value_text(*n), "a table to set " + std::string(key) + " in",
                              "--set " + std::string(key) + ": " + path + " is " + type_phrase(*n));
        t = n->as_table();
    }
    if (is_toml) {
        parsed.get("v")->visit([&](auto&& v) { t->insert_or_assign(parts.back(), v); });
    } else {
        t->insert_or_assign(parts.back(), std::string(text));
    }
}

std::string canonical_toml(const toml::table& root) {
    std::string out;
    emit_table(out, root, "");
    return out;
}

std::string toml_key(std::string_view k) {
    const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    return bare ? std::string(k) : toml_string(k);
}

std::string toml_string(std::string_view s) {
    std::string o = "\"";
    for (const char ch : s) {
        const unsigned char c = static_cast<unsigned char>(ch);
        switch (c) {
            case '"': o += "\\\""; break;
            case '\\': o += "\\\\"; break;
            case '\b': o += "\\b"; break;
            case '\t': o += "\\t"; break;
            case '\n': o += "\\n"; break;
            case '\f': o += "\\f"; break;
            case '\r': o += "\\r"; break;
            default:
                if (c < 0x20 || c == 0x7F) o += fmt::format("\\u{:04X}", c);
                else o += ch;
        }
    }
    return o + "\"";
}

std::string toml_float(double x) {
    std::string s = format_number(x);  // shortest round trip; "nan", "inf", "-inf"
    if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
    return s;
}

std::string inline_toml(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: return toml_string(n.as_string()->get());
        case toml::node_type::integer: return fmt::format("{}", n.as_integer()->get());
        case toml::node_type::floating_point: return toml_float(n.as_floating_point()->get());
        case toml::node_type::boolean: return n.as_boolean()->get() ? "true" : "false";
        case toml::node_type::array: {
            std::string s = "[";
            bool first = true;
            for (const auto& e : *n.as_array()) {
                s += (first ? "" : ", ") + inline_toml(e);
                first = false;
            }
            return s + "]";
        }
        case toml::node_type::table: {
            const auto& t = *n.as_table();
            if (t.empty()) return "{}";
            std::string s = "{ ";
            bool first = true;
            for (auto&& [k, v] : t) {
                s += (first ? "" : ", ") + toml_key(k.str()) + " = " + inline_toml(v);
                first = false;
            }
            return s + " }";
        }
        default: {  // dates and times: toml++ prints them in TOML form
            std::ostringstream os;
            n.visit([&](auto&& v) { os << v; });
            return os.str();
        }
    }
}

std::string value_text(const toml::node& n, std::size_t max_len) {
    std::string s = one_line(inline_toml(n));
    if (s.size() > max_len) {
        std::size_t cut = max_len;
        while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0u) == 0x80u) --cut;  // not inside a UTF-8 sequence
        s = s.substr(0, cut) + "...";
    }
    return s;
}

std::string type_phrase(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a float";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::array: return "an array";
        case toml::node_type::table: return "a table";
        default: return "a date/time";
    }
}

}  // namespace detail

std::size_t edit_distance(std::string_view a, std::string_view b) {
    // Optimal string alignment distance (insert, delete, substitute, swap neighbours), so
    // "horzion" is one edit from "horizon". Letters compare case-insensitively ("bi" ~ "Bi").
    auto eq = [](char x, char y) {
        return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
    };
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = eq(a[i - 1], b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && eq(a[i - 1], b[j - 2]) && eq(a[i - 2], b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::string nearest_name(std::string_view name, const std::vector<std::string>& known) {
    // Close enough to be a typo: at most a third of the name's length in edits (at least one,
    // at most three). Ties go to the first known name, i.e. table order.
    const std::size_t limit = std::clamp<std::size_t>(name.size() / 3, 1, 3);
    std::string best;
    std::size_t best_d = limit + 1;
    for (const auto& k : known) {
        const std::size_t d = edit_distance(name, k);
        if (d < best_d) best = k, best_d = d;
    }
    return best;
}

}  // namespace tribomc::io
