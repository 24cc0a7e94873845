/// @file analysis/AnalysisOutput.h
/// @brief The files of an analysis (radial.csv, axial.csv, summary.json, report.html and
/// the PNG pictures), and the aggregate of several runs (replicates) with the spread
/// across them. Every file is written atomically (temporary file, then rename).
/// docs/analysis.md lists the columns and keys.
#pragma once

#include <vdbpack/analysis/Voidage.h>

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace vdbpack {

struct WriteOptions {
    std::string commandLine;  ///< the command that made the analysis (recorded in summary.json)
    bool report = true;       ///< write report.html and the PNG pictures
};

/// @return summary.json: every bulk figure, the geometry, the parameters and the notes
nlohmann::json summaryJson(const VoidageResult& result, const WriteOptions& options = {});

/// @return the bulk figures as a few lines of text for a terminal
std::string bulkFiguresText(const VoidageResult& result);

/// Create @a outDir if needed and write radial.csv, axial.csv, summary.json and (with
/// options.report) report.html and the pictures of result.images into it.
/// @return the paths written
/// @throws IoError naming the folder or file that cannot be written
std::vector<std::string> writeAnalysis(const std::string& outDir, const VoidageResult& result,
                                       const WriteOptions& options = {});

/// A figure over several runs.
struct RunFigure {
    std::string key;              ///< summary.json key (JSON pointer), e.g. "/bulk_voidage"
    std::string label;            ///< for people, with unit
    std::vector<double> values;   ///< one per run (NaN where the run has none)
    int count = 0;                ///< runs with a value
    double mean = 0;              ///< over the runs with a value (NaN when none)
    double stdev = 0;             ///< sample standard deviation across runs (0 for one run)
};

/// The average of several analysed runs.
struct AggregateResult {
    std::vector<std::string> runs;       ///< the run folders, in the order given
    BedGeometry geometry;                ///< of the first run
    AnalysisParams params;               ///< of the first run
    std::vector<RunFigure> figures;      ///< bulk voidage first
    std::vector<RadialRing> radial;      ///< voidage = mean over runs (counts are sums)
    std::vector<double> radialStdev;     ///< stdev across runs, per ring
    std::vector<AxialSlice> axial;       ///< voidage = mean over the runs that reach the slice
    std::vector<double> axialStdev;      ///< stdev across those runs
    std::vector<int> axialRuns;          ///< runs that reach the slice
    ProfilePoint firstMinimum, firstPeak;///< of the mean radial profile
    OrientationStats orientation;        ///< histograms summed over the runs that have them
    std::vector<std::string> notes;
};

/// Average the radial and axial profiles and the bulk figures of @a dirs (each holding
/// summary.json, radial.csv and axial.csv written by writeAnalysis), and write the same
/// files, with the spread across runs, into @a outDir (report.html shows the spread as
/// a band; the pictures of the first run are reused when its folder holds them).
/// The runs must share the ring count, column radius and slice thickness.
/// @throws IoError for missing or malformed files; AnalysisError for runs that do not match
AggregateResult aggregateRuns(const std::vector<std::string>& dirs, const std::string& outDir,
                              const WriteOptions& options = {});

/// The same aggregate as aggregateRuns() of analyses in memory, written nowhere: the
/// figures and profiles of @a results as summaryJson() and the CSV files of
/// writeAnalysis() hold them. @a names name the runs (AggregateResult::runs, messages).
/// @throws AnalysisError when @a results is empty or the runs do not match
AggregateResult aggregateResults(const std::vector<VoidageResult>& results, const std::vector<std::string>& names);

} // namespace vdbpack
