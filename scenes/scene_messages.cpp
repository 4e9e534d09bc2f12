/// @file
/// @brief The scene parser's messages: values, keys and paths as a user reads them, "did you mean", file:line.
#include "scenes/scene_messages.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace sph::scene_detail {

std::string quoteString(std::string_view text) {
    std::string out = "\"";
    for (const char c : text) {
        switch (c) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\t':
            out += "\\t";
            break;
        case '\r':
            out += "\\r";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out + "\"";
}

std::string formatKey(std::string_view key) {
    const bool bare = !key.empty() && std::ranges::all_of(key, [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
    return bare ? std::string(key) : quoteString(key);
}

// The value as TOML text on one line (tables inline; floats in their shortest round-trip form).
std::string formatNode(const toml::node& node) {
    if (const auto* t = node.as_table()) {
        std::string out = "{";
        bool first = true;
        for (auto&& [k, v] : *t) {
            out += (first ? " " : ", ") + formatKey(k.str()) + " = " + formatNode(v);
            first = false;
        }
        return out + (first ? "}" : " }");
    }
    if (const auto* a = node.as_array()) {
        std::string out = "[";
        for (std::size_t i = 0; i < a->size(); ++i)
            out += (i ? ", " : " ") + formatNode((*a)[i]);
        return out + (a->empty() ? "]" : " ]");
    }
    if (const auto* s = node.as_string()) return quoteString(s->get());
    if (const auto* i = node.as_integer()) return std::to_string(i->get());
    if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* f = node.as_floating_point()) {
        std::string text = formatExact(f->get());
        if (std::isfinite(f->get()) && text.find_first_of(".eE") == std::string::npos) text += ".0";
        return text;
    }
    std::ostringstream os; // dates and times
    node.visit([&](const auto& n) { os << n; });
    return os.str();
}

std::string typeName(const toml::node& node) {
    switch (node.type()) {
    case toml::node_type::table:
        return "a table";
    case toml::node_type::array:
        return "an array";
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a float";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::date:
        return "a date";
    case toml::node_type::time:
        return "a time";
    case toml::node_type::date_time:
        return "a date-time";
    default:
        return "nothing";
    }
}

std::string joinKey(const std::string& parent, std::string_view key) {
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string joinIndex(const std::string& parent, std::size_t i) {
    return parent + "[" + std::to_string(i) + "]";
}

std::string joinNames(const std::vector<std::string_view>& names) {
    std::string s;
    for (auto n : names)
        s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
}

namespace {

// Optimal-string-alignment distance (Levenshtein with adjacent transpositions).
std::size_t editDistance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i)
        d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j)
        d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

} // namespace

// "; did you mean 'x'?" for the closest allowed name (a small edit or a prefix), else "".
std::string suggestion(std::string_view given, const std::vector<std::string_view>& allowed) {
    std::string_view best;
    std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
    for (auto a : allowed) {
        const std::size_t d = editDistance(given, a);
        if (d < bestDistance) bestDistance = d, best = a;
    }
    if (!best.empty() && bestDistance <= std::max<std::size_t>(2, given.size() / 3)) {
        return "; did you mean '" + std::string(best) + "'?";
    }
    for (auto a : allowed)
        if (given.size() >= 3 && (a.starts_with(given) || given.starts_with(a)))
            return "; did you mean '" + std::string(a) + "'?";
    return "";
}

// Where a table sits, for messages: "at the top level", "in [scene]", "in passes[2]".
// "line N: " for a node read from the file (loadScene turns it into "file:N: "); "" for one set by --set.
std::string lineOf(const toml::node* n) {
    const bool fromFile = n && n->source().path && n->source().begin.line > 0; // --set values have no path
    return fromFile ? "line " + std::to_string(n->source().begin.line) + ": " : "";
}

// "file:LINE: " of a node read from a scene file, for the messages of buildSetup (after loadScene); "" for --set.
std::string fileLineOf(const toml::node* n) {
    if (!n || !n->source().path || n->source().begin.line == 0) return "";
    return *n->source().path + ":" + std::to_string(n->source().begin.line) + ": ";
}

std::string where(const std::string& path) {
    if (path.empty()) return "at the top level";
    if (path.find_first_of(".[") == std::string::npos) return "in [" + path + "]";
    return "in " + path;
}

} // namespace sph::scene_detail
