#pragma once
/// @file
/// @brief The one way numbers and lists become text in sph's messages, descriptions and files.
/// formatNumber: a readable number ("%.6g" by default) for messages, `sph info` and descriptions; formatExact: the
/// shortest text that reads back to the same double, for values a user may copy back (scene TOML, file attributes);
/// join: items separated by ", " (or `sep`).
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace sph {

/// `v` with `digits` significant digits ("%.*g").
inline std::string formatNumber(double v, int digits = 6) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

/// The shortest text that parses back to exactly `v` ("inf", "-inf", "nan" for those).
inline std::string formatExact(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::array<char, 32> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return std::string(buf.data(), r.ptr);
}

/// The items (anything a std::string can be appended from) separated by `sep`.
template <class Range>
std::string join(const Range& items, std::string_view sep = ", ") {
    std::string s;
    bool first = true;
    for (const auto& item : items) {
        if (!first) s += sep;
        s += item;
        first = false;
    }
    return s;
}

} // namespace sph
