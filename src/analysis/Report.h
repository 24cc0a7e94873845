/// @file analysis/Report.h
/// @brief report.html of one analysis and of an aggregate: self-contained HTML with the
/// bed figures in a table, SVG plots and the pictures as base64 PNG. Private.
#pragma once

#include <vdbpack/analysis/AnalysisOutput.h>

#include <string>
#include <vector>

namespace vdbpack::detail {

/// @return report.html for one analysed bed; @a meshFiles (names relative to the report's
///         folder: surface meshes written by `vdbpack export`) are linked in their own section
std::string analysisReportHtml(const VoidageResult& result, const std::vector<std::string>& meshFiles = {});

/// @return report.html for the aggregate of several runs; @a images are shown below the
///         plots (e.g. the first run's pictures)
std::string aggregateReportHtml(const AggregateResult& aggregate, const std::vector<VoidageResult::Image>& images);

} // namespace vdbpack::detail
