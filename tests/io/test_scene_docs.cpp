// docs/scenes.md and the parser's key tables must agree: every key the parser knows has a row
// with the same type, default and allowed values, and every row names a key the parser knows.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tribomc/io/scene.hpp"
#include "tribomc/model/params.hpp"
#include "tribomc/model/plausibility.hpp"

namespace {

struct Row {
    std::string type, default_value, allowed, doc;
};

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
    std::size_t i = 0;
    while (i < s.size() && s[i] == ' ') ++i;
    return s.substr(i);
}

std::string unquote(std::string s) {  // `x` → x
    if (s.size() >= 2 && s.front() == '`' && s.back() == '`') return s.substr(1, s.size() - 2);
    return s;
}

// Rows of the key tables: "### [section]" headings, then "| `key` | type | default | allowed | meaning |".
std::map<std::string, std::map<std::string, Row>> read_docs() {
    std::ifstream in(TRIBOMC_SOURCE_DIR "/docs/scenes.md");
    REQUIRE(in.good());
    std::map<std::string, std::map<std::string, Row>> docs;
    std::string line, section;
    while (std::getline(in, line)) {
        if (line.rfind("### [", 0) == 0) {
            section = line.substr(5, line.find(']') - 5);
            continue;
        }
        if (section.empty() || line.rfind("| `", 0) != 0) continue;
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream ls(line.substr(1));
        while (std::getline(ls, cell, '|')) cells.push_back(trim(cell));
        REQUIRE(cells.size() >= 5);
        docs[section][unquote(cells[0])] = {cells[1], unquote(cells[2]), cells[3], cells[4]};
    }
    return docs;
}

std::string expected_row(const tribomc::io::KeyDoc& k) {
    return "| `" + k.key + "` | " + k.type + " | " + k.default_value + " | " + k.allowed + " | " + k.doc + " |";
}

}  // namespace

TEST_CASE("docs/scenes.md documents every key the parser knows, with its default", "[io][scene][docs]") {
    const auto docs = read_docs();
    const auto& keys = tribomc::io::scene_key_docs();
    REQUIRE(keys.size() > 50);
    for (const auto& k : keys) {
        INFO(k.section << "." << k.key << " should read (default in backticks when it is a TOML value):\n"
                       << expected_row(k));
        REQUIRE(docs.count(k.section) == 1);
        const auto& sec = docs.at(k.section);
        REQUIRE(sec.count(k.key) == 1);
        const Row& r = sec.at(k.key);
        CHECK(r.type == k.type);
        CHECK(r.default_value == k.default_value);
        CHECK(r.allowed == k.allowed);
        CHECK(r.doc == k.doc);
        CHECK_FALSE(k.doc.empty());
    }
}

TEST_CASE("docs/scenes.md has no rows for keys the parser does not know", "[io][scene][docs]") {
    const auto& keys = tribomc::io::scene_key_docs();
    for (const auto& [section, rows] : read_docs())
        for (const auto& [key, row] : rows) {
            INFO(section << "." << key);
            bool known = false;
            for (const auto& k : keys) known = known || (k.section == section && k.key == key);
            CHECK(known);
        }
}

TEST_CASE("Every canonical model parameter is a documented [model] key", "[io][scene][docs]") {
    const auto& keys = tribomc::io::scene_key_docs();
    for (const auto& name : tribomc::model::scalar_param_names()) {
        INFO(name);
        bool found = false;
        for (const auto& k : keys) found = found || (k.section == "model" && k.key == name && !k.doc.empty());
        CHECK(found);
    }
}

namespace {

// Member names of `struct NAME { ... };` in a header: lines "    TYPE name = default;".
std::vector<std::string> struct_fields(const std::string& header, const std::string& name) {
    std::ifstream in(std::string(TRIBOMC_SOURCE_DIR "/include/tribomc/") + header);
    REQUIRE(in.good());
    std::vector<std::string> fields;
    std::string line;
    bool inside = false;
    while (std::getline(in, line)) {
        if (line.rfind("struct " + name + " {", 0) == 0) inside = true;
        else if (inside && line.rfind("};", 0) == 0) break;
        else if (inside) {
            const auto t = trim(line.substr(0, line.find("//")));
            if (t.empty() || t.find('(') != std::string::npos || t.find(';') == std::string::npos) continue;  // methods
            // Drop template arguments (their commas are not declarator commas) and initialisers'
            // braces, then "TYPE a = 1, b = 2" declares a and b.
            std::string d;
            int depth = 0;
            for (char c : t.substr(0, t.find(';'))) {
                if (c == '<' || c == '{') ++depth;
                else if (c == '>' || c == '}') --depth;
                else if (depth == 0) d += c;
            }
            std::istringstream parts(d);
            std::string part;
            while (std::getline(parts, part, ',')) {
                std::string p = trim(part.substr(0, part.find('=')));
                fields.push_back(p.substr(p.find_last_of(' ') + 1));
            }
        }
    }
    return fields;
}

}  // namespace

TEST_CASE("Every field of the solver, classify and output options is a scene key", "[io][scene][docs]") {
    // A field added to options.hpp without a key cannot be set from a scene or --set: add one
    // entry to solver_keys()/classify_keys()/outputs_keys() in src/io/scene_keys.cpp and its row
    // here in docs/scenes.md.
    const auto& keys = tribomc::io::scene_key_docs();
    auto is_key = [&](const std::string& section, const std::string& key) {
        for (const auto& k : keys)
            if (k.section == section && k.key == key) return true;
        return false;
    };
    const std::vector<std::pair<std::string, std::string>> structs = {
        {"SolverOptions", "solver"}, {"ClassifyOptions", "classify"}, {"OutputOptions", "outputs"}};
    for (const auto& [name, section] : structs) {
        const auto fields = struct_fields("solver/options.hpp", name);
        REQUIRE(fields.size() >= 2);
        for (const auto& f : fields) {
            const std::string key = f.rfind("grid_", 0) == 0 ? "grid" : f;  // grid_start/stop/points: outputs.grid
            INFO(name << "::" << f << " needs the scene key " << section << "." << key);
            CHECK(is_key(section, key));
        }
    }
}

TEST_CASE("docs/scenes.md lists every plausible range of [physical] with the code's bounds", "[io][scene][docs]") {
    std::ifstream in(TRIBOMC_SOURCE_DIR "/docs/scenes.md");
    REQUIRE(in.good());
    std::map<std::string, std::string> rows;  // key → its "plausible (SI)" cell
    std::string line;
    bool inside = false;
    while (std::getline(in, line)) {
        if (line.rfind("### ", 0) == 0) inside = line == "### Plausible ranges";
        if (!inside || line.rfind("| `", 0) != 0) continue;
        const auto a = line.find('`') + 1, b = line.find('`', a);
        const auto c1 = line.find('|', b) + 1, c2 = line.find('|', c1);
        rows[line.substr(a, b - a)] = trim(line.substr(c1, c2 - c1));
    }
    for (const auto& r : tribomc::model::plausible_ranges()) {
        INFO(r.key);
        REQUIRE(rows.count(r.key) == 1);
        std::string cell = rows.at(r.key);
        double lo = 0.0, hi = 0.0;
        if (cell.rfind("0, or up to ", 0) == 0) {
            hi = std::stod(cell.substr(12));
        } else {
            if (cell.rfind("0, or ", 0) == 0) cell = cell.substr(6);
            const auto dots = cell.find("…");
            REQUIRE(dots != std::string::npos);
            lo = std::stod(cell.substr(0, dots));
            hi = std::stod(cell.substr(dots + std::string("…").size()));
        }
        CHECK(lo == r.lo);
        CHECK(hi == r.hi);
        CHECK(rows.at(r.key).rfind("0, or", 0) == (r.zero_ok ? 0u : std::string::npos));
    }
}
