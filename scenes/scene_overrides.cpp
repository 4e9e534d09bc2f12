/// @file
/// @brief `--set a.b.c=value` overrides: a dotted path into the scene's table, checked against its schema.
#include <charconv>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_messages.hpp"
#include "scenes/scene_reader.hpp"

namespace sph {
using namespace scene_detail;
namespace {

// The value of an override: a TOML value if it parses as one, else the text as a bare-word string.
toml::table overrideValue(std::string_view text) {
    try {
        toml::table t = toml::parse("v = " + std::string(text));
        if (t.size() == 1 && t.get("v")) return t;
    } catch (const toml::parse_error&) {
    }
    toml::table t;
    t.insert("v", std::string(text));
    return t;
}

bool parseIndex(std::string_view seg, std::size_t& index) {
    if (seg.empty()) return false;
    const auto r = std::from_chars(seg.data(), seg.data() + seg.size(), index);
    return r.ec == std::errc() && r.ptr == seg.data() + seg.size();
}

} // namespace

void applyOverride(toml::table& root, std::string_view assignment) {
    const std::string prefix = "--set '" + std::string(assignment) + "': ";
    const std::size_t eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0)
        throw InvalidArgument(prefix + "expected key=value, e.g. time_step.dt=0.001 or passes.2.viscosity=0.1");
    std::string_view keyText = assignment.substr(0, eq);
    while (!keyText.empty() && keyText.back() == ' ')
        keyText.remove_suffix(1);
    std::string_view valueText = assignment.substr(eq + 1);
    while (!valueText.empty() && valueText.front() == ' ')
        valueText.remove_prefix(1);
    std::vector<std::string> segments;
    for (std::size_t start = 0;;) {
        const std::size_t dot = keyText.find('.', start);
        segments.emplace_back(
            keyText.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
        if (segments.back().empty())
            throw InvalidArgument(prefix + "empty key in the path '" + std::string(keyText) + "'");
        if (dot == std::string_view::npos) break;
        start = dot + 1;
    }

    toml::node* cur = &root;
    Kind kind = Kind::Root;
    std::string path;
    for (std::size_t s = 0; s < segments.size(); ++s) {
        const std::string& seg = segments[s];
        const bool last = s + 1 == segments.size();
        if (toml::table* t = cur->as_table()) {
            const auto allowed = allowedKeys(kind, *t);
            toml::node* child = t->get(seg);
            const std::string childPath = joinKey(path, seg);
            if (!child && kind == Kind::None) throw InvalidArgument(prefix + "'" + childPath + "' does not exist");
            if (!child && std::ranges::find(allowed, seg) == allowed.end()) {
                try {
                    unknownKey(seg, path, allowed, *t, kind);
                } catch (const InvalidArgument& e) {
                    throw InvalidArgument(prefix + e.what());
                }
            }
            bool isArray = false;
            const auto ck = childKind(kind, seg, &isArray);
            if (last) {
                toml::table value = overrideValue(valueText);
                t->insert_or_assign(seg, std::move(*value.get("v")));
                return;
            }
            if (!child) {
                if (!ck || isArray)
                    throw InvalidArgument(
                        prefix + "'" + childPath + "' does not exist" +
                        (isArray ? " (add the [[" + seg + "]] block to the scene file)" : " and is not a table"));
                t->insert(seg, toml::table{});
                child = t->get(seg);
            }
            cur = child;
            kind = ck.value_or(Kind::None);
            path = childPath;
        } else if (toml::array* a = cur->as_array()) {
            std::size_t index = 0;
            if (!parseIndex(seg, index))
                throw InvalidArgument(prefix + "'" + path + "' is an array: expected an index 0.." +
                                      std::to_string(a->empty() ? 0 : a->size() - 1) + ", got '" + seg + "'");
            if (index >= a->size())
                throw InvalidArgument(prefix + "index " + seg + " is out of range: '" + path + "' has " +
                                      std::to_string(a->size()) + " element(s)");
            const std::string childPath = joinIndex(path, index);
            if (last) {
                toml::table value = overrideValue(valueText);
                a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(index), std::move(*value.get("v")));
                return;
            }
            cur = a->get(index);
            if (!cur->is_table() && !cur->is_array())
                throw InvalidArgument(prefix + "'" + childPath + "' is " + typeName(*cur) + ", not a table");
            if (!cur->is_table()) kind = Kind::None;
            path = childPath;
        } else {
            throw InvalidArgument(prefix + "'" + path + "' is " + typeName(*cur) + ", not a table: cannot set '" +
                                  std::string(keyText) + "'");
        }
    }
}

} // namespace sph
