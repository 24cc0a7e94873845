/// @file analysis/CompareReport.h
/// @brief compare.html of `vdbpack compare`: self-contained HTML (no scripts, no network),
/// the beds and their figures side by side, the profiles and tilt histograms overlaid
/// as inline SVG. Private to the library.
#pragma once

#include <vdbpack/analysis/Compare.h>

#include <string>

namespace vdbpack::detail {

/// @return compare.html for @a comparison
std::string compareReportHtml(const Comparison& comparison);

} // namespace vdbpack::detail
