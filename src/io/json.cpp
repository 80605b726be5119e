#include "tribomc/io/json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace tribomc::io {

namespace {

// Length of the valid UTF-8 sequence starting at s[i], or 0 when it is not valid
// (overlong forms, surrogates and code points above U+10FFFF are rejected, as RFC 3629 says).
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t j) { return static_cast<unsigned char>(s[j]); };
    const unsigned char c = b(i);
    std::size_t n;
    unsigned cp;
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1Fu;
    else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0Fu;
    else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07u;
    else return 0;
    if (i + n > s.size()) return 0;
    for (std::size_t j = 1; j < n; ++j) {
        if ((b(i + j) & 0xC0u) != 0x80u) return 0;
        cp = (cp << 6) | (b(i + j) & 0x3Fu);
    }
    if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        return 0;
    return n;
}

}  // namespace

std::string json_quote(std::string_view s) {
    std::string o;
    o.reserve(s.size() + 2);
    o += '"';
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        switch (c) {
            case '"': o += "\\\""; ++i; continue;
            case '\\': o += "\\\\"; ++i; continue;
            case '\b': o += "\\b"; ++i; continue;
            case '\f': o += "\\f"; ++i; continue;
            case '\n': o += "\\n"; ++i; continue;
            case '\r': o += "\\r"; ++i; continue;
            case '\t': o += "\\t"; ++i; continue;
            default: break;
        }
        if (c < 0x20 || c == 0x7F) {
            o += fmt::format("\\u{:04x}", c);
            ++i;
            continue;
        }
        const std::size_t n = utf8_sequence(s, i);
        if (n == 0) {
            o += "\\ufffd";
            ++i;
            continue;
        }
        o.append(s.substr(i, n));
        i += n;
    }
    o += '"';
    return o;
}

std::string json_number(double x) {
    if (!std::isfinite(x)) return "null";
    // fmt's "{}" is the shortest representation that round-trips (Ryu-like); its forms
    // ("1e-12", "1e+20", "-0", "0.1") are all valid JSON numbers.
    return fmt::format("{}", x);
}

void JsonWriter::newline_indent(std::size_t depth) {
    out_ += '\n';
    out_.append(depth * static_cast<std::size_t>(indent_), ' ');
}

void JsonWriter::before_value(bool container) {
    if (stack_.empty()) {
        if (top_done_) throw std::logic_error("JsonWriter: a second top-level value");
        top_done_ = true;
        return;
    }
    Level& l = stack_.back();
    if (l.object) {
        if (!l.have_key) throw std::logic_error("JsonWriter: a value inside an object needs key() first");
        l.have_key = false;
        return;  // key() already wrote the separator
    }
    if (l.count++ > 0) out_ += ',';
    if (indent_ < 0) return;
    // Pretty: numbers and strings of an array stay on one line ([0, 0.05, 0.1]); objects and
    // arrays inside an array start a line each, so a long series stays readable.
    if (container || l.has_container) {
        l.has_container = true;
        newline_indent(stack_.size());
    } else if (l.count > 1) {
        out_ += ' ';
    }
}

JsonWriter& JsonWriter::key(std::string_view k) {
    if (stack_.empty() || !stack_.back().object) throw std::logic_error("JsonWriter: key() outside an object");
    Level& l = stack_.back();
    if (l.have_key) throw std::logic_error("JsonWriter: two keys without a value");
    if (l.count++ > 0) out_ += ',';
    if (indent_ >= 0) newline_indent(stack_.size());
    out_ += json_quote(k);
    out_ += indent_ >= 0 ? ": " : ":";
    l.have_key = true;
    return *this;
}

JsonWriter& JsonWriter::begin_object() {
    before_value(true);
    out_ += '{';
    stack_.push_back({true});
    return *this;
}

JsonWriter& JsonWriter::begin_array() {
    before_value(true);
    out_ += '[';
    stack_.push_back({false});
    return *this;
}

JsonWriter& JsonWriter::end_object() {
    if (stack_.empty() || !stack_.back().object || stack_.back().have_key)
        throw std::logic_error("JsonWriter: end_object() without a matching begin_object()");
    const bool any = stack_.back().count > 0;
    stack_.pop_back();
    if (indent_ >= 0 && any) newline_indent(stack_.size());
    out_ += '}';
    return *this;
}

JsonWriter& JsonWriter::end_array() {
    if (stack_.empty() || stack_.back().object)
        throw std::logic_error("JsonWriter: end_array() without a matching begin_array()");
    const bool lines = stack_.back().has_container;
    stack_.pop_back();
    if (indent_ >= 0 && lines) newline_indent(stack_.size());
    out_ += ']';
    return *this;
}

JsonWriter& JsonWriter::null() {
    before_value();
    out_ += "null";
    return *this;
}

JsonWriter& JsonWriter::boolean(bool b) {
    before_value();
    out_ += b ? "true" : "false";
    return *this;
}

JsonWriter& JsonWriter::integer(long long x) {
    before_value();
    out_ += fmt::format("{}", x);
    return *this;
}

JsonWriter& JsonWriter::unsigned_integer(unsigned long long x) {
    before_value();
    out_ += fmt::format("{}", x);
    return *this;
}

JsonWriter& JsonWriter::value(double x) {
    before_value();
    out_ += json_number(x);
    return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
    before_value();
    out_ += json_quote(s);
    return *this;
}

JsonWriter& JsonWriter::raw(std::string_view json) {
    before_value();
    out_.append(json);
    return *this;
}

std::string JsonWriter::take() {
    std::string s = std::move(out_);
    out_.clear();
    stack_.clear();
    top_done_ = false;
    return s;
}

}  // namespace tribomc::io
