/// @file analysis/Compare.h
/// @brief Beds side by side (`vdbpack compare`): beds measured the same way (one voxel
/// size, one set of [analysis] parameters), each one run or the replicates of one bed
/// (mean and spread), compared with the first: the bed figures and their differences, the
/// profiles overlaid, the rms of the radial difference. writeComparison() writes
/// compare.html and summary.json (docs/analysis.md, *Comparing beds*).
///
/// Preconditions: the beds are in the same column (inner radius and tubes), measured with
/// the same rings and slice thickness; compareBeds() checks this.
#pragma once

#include <vdbpack/analysis/AnalysisOutput.h>

#include <string>
#include <vector>

namespace vdbpack {

/// One bed of a comparison.
struct ComparedBed {
    std::string label;                  ///< "A", "B", ... (tables, plots)
    std::string input;                  ///< the input as given (a folder, a .vdb, a pose table)
    std::string kind;                   ///< "folder", "replicates", "vdb" or "poses"
    std::vector<std::string> measured;  ///< per run: what was measured, in words
    AggregateResult result;             ///< the run, or the mean and spread of the replicates
};

/// One bed figure over the beds of a comparison.
struct FigureComparison {
    std::string key;                 ///< summary.json key (JSON pointer), e.g. "/bulk_voidage"
    std::string label;               ///< for people, with unit
    std::vector<double> mean;        ///< per bed: the value, or the mean over its replicates (NaN: none)
    std::vector<double> stdev;       ///< per bed: sample stdev across its replicates (0 for one run)
    std::vector<int> runs;           ///< per bed: runs with a value
    std::vector<double> difference;  ///< per bed: mean - the first bed's mean (0 for the first)
};

/// Beds compared with the first.
struct Comparison {
    std::vector<ComparedBed> beds;
    AnalysisParams params;                  ///< the parameters every bed was measured with
    double voxelSize = 0;                   ///< the lattice every bed was measured on (mm)
    std::string voxelSizeRule;              ///< where voxelSize came from, in words
    int orientationBins = 9;
    std::vector<FigureComparison> figures;  ///< in the order of runFigureKeys(); figures no bed has are left out
    std::vector<double> radialRms;          ///< per bed: rms over the rings of its radial voidage minus the first bed's
    std::vector<double> radialMaxDifference;///< per bed: the largest |difference| of a ring
    std::vector<std::string> notes;
};

/// Compare @a beds (at least one) with the first.
/// @param voxelSize  the lattice every bed was measured on (mm), with @a voxelSizeRule saying why
/// @throws AnalysisError naming the beds when they are not in the same column (inner
///         radius, tubes) or were not measured with the same rings, slices or voxel size
Comparison compareBeds(std::vector<ComparedBed> beds, double voxelSize, const std::string& voxelSizeRule,
                       int orientationBins);

/// Create @a outDir if needed and write compare.html (with options.report) and
/// summary.json into it.
/// @return the paths written
/// @throws IoError naming the folder or file that cannot be written
std::vector<std::string> writeComparison(const std::string& outDir, const Comparison& comparison,
                                         const WriteOptions& options = {});

/// @return the comparison as a few lines for a terminal: the main figures per bed with
///         their differences, and the rms of the radial differences
std::string comparisonText(const Comparison& comparison);

} // namespace vdbpack
