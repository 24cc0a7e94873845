/// @file Format.cpp
/// @brief Numbers as text (Format.h).
#include <vdbpack/Format.h>

#include <charconv>
#include <cmath>
#include <algorithm>

namespace vdbpack {

// std::to_chars formats as printf does in the "C" locale, whatever the program's locale:
// a file vdbpack writes reads the same everywhere.

std::string formatNumber(double v, int digits)
{
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
    return std::string(buf, res.ptr);
}

std::string formatFixed(double v, int decimals)
{
    std::string buf(size_t(std::max(decimals, 0)) + 330, '\0'); // 309 integer digits at most, sign, point
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, decimals);
    buf.resize(size_t(res.ptr - buf.data()));
    return buf;
}

std::string tomlNumber(double v)
{
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof(buf), v);
    std::string s(buf, res.ptr);
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
}

std::string shortNumber(double v)
{
    std::string n = tomlNumber(v);
    if (n.size() > 2 && n.compare(n.size() - 2, 2, ".0") == 0) n.resize(n.size() - 2);
    return n;
}

} // namespace vdbpack
