/// @file analysis/Output.h
/// @brief Pieces of the analysis files shared by writeAnalysis() and aggregateRuns().
/// Private to the library.
#pragma once

#include <vdbpack/analysis/AnalysisOutput.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace vdbpack::detail {

/// %.8g; "" for NaN and infinities
std::string csvNumber(double v);
/// radial.csv text; @a stdev empty writes 0
std::string radialCsv(const std::vector<RadialRing>& rings, const std::vector<double>& stdev, int runs);
/// axial.csv text; @a stdev empty writes 0, @a runs empty writes 1
std::string axialCsv(const std::vector<AxialSlice>& slices, const std::vector<double>& stdev, const std::vector<int>& runs);
nlohmann::json geometryJson(const BedGeometry& g);
nlohmann::json paramsJson(const AnalysisParams& p, double voxelSize, int orientationBins);
nlohmann::json pointJson(const ProfilePoint& p);
nlohmann::json orientationJson(const OrientationStats& o);
/// summary.json "structure": the band voidages, envelope share, hole fill and tilt
nlohmann::json structureJson(const StructureStats& s);
/// summary.json "pose_table": how a pose table was voxelised (null for a .vdb)
nlohmann::json poseBedJson(const PoseBedStats& p, double voxelSize);
/// The structure figures (and the pose-table overlap) as lines for a terminal
std::string structureText(const VoidageResult& r);
/// The rows (<tr>...</tr>) of the structure table of report.html
std::string structureReportRows(const VoidageResult& r);
/// The bulk figures that aggregateRuns() averages: summary.json key (a JSON pointer) and
/// label with unit, in the order of the reports
const std::vector<std::pair<std::string, std::string>>& runFigureKeys();
/// Write each image into @a dir under its name; append the paths to @a written.
void writePictures(const std::filesystem::path& dir, const std::vector<VoidageResult::Image>& images,
                   std::vector<std::string>& written);

} // namespace vdbpack::detail
