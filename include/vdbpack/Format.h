/// @file Format.h
/// @brief Numbers as text, in the few forms vdbpack writes them: the one place each form
/// is defined (messages, help, TOML, CSV, JSON side files, SVG all use these). All are
/// independent of the C locale (std::to_chars): a decimal point, never a comma.
#pragma once

#include <string>

namespace vdbpack {

/// @return @a v like printf's %.*g with @a digits significant digits ("0.38", "1e-06");
///         17 digits read back as the same double
std::string formatNumber(double v, int digits = 6);

/// @return @a v like printf's %.*f: @a decimals digits after the point
std::string formatFixed(double v, int decimals);

/// @return the shortest text that reads back as the same double, always with a decimal
///         point or exponent, so that TOML reads it as a float ("103.0", "0.2"); "nan",
///         "inf", "-inf" for those
std::string tomlNumber(double v);

/// @return tomlNumber() without a trailing ".0", for messages and help ("103", "0.2")
std::string shortNumber(double v);

} // namespace vdbpack
