/// @file analysis/CompareReport.cpp
/// @brief compare.html: the beds, the parameters they were measured with, the bed figures
/// with their differences to the first bed, and the radial, radial-difference, axial and
/// tilt plots overlaid (one colour per bed, a band of +/- 1 stdev for replicates).
#include "analysis/CompareReport.h"

#include "analysis/SvgPlot.h"

#include <vdbpack/Version.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace vdbpack::detail {

namespace {

/// One colour per bed (matplotlib's tab10), the first bed's first.
const char* const COLOURS[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                               "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

const char* colour(size_t bed) { return COLOURS[bed % (sizeof COLOURS / sizeof COLOURS[0])]; }

std::string f(double v, int digits = 4)
{
    if (!std::isfinite(v)) return "&ndash;";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

/// A signed difference, "0" when exactly zero.
std::string signedValue(double v)
{
    if (!std::isfinite(v)) return "&ndash;";
    if (v == 0) return "0";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%+.3g", v);
    return buf;
}

const char* const STYLE = R"(
body { font-family: sans-serif; max-width: 1120px; margin: 24px auto; padding: 0 16px; color: #222; }
h1 { font-size: 24px; margin-bottom: 4px; } h2 { font-size: 18px; margin-top: 28px; border-bottom: 1px solid #ddd; }
p.sub { color: #666; margin-top: 0; }
table { border-collapse: collapse; font-size: 14px; width: 100%; }
td, th { border: 1px solid #d4d4d4; padding: 3px 9px; text-align: left; vertical-align: top; }
th { background: #f4f4f4; }
td.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.d { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; color: #555; }
th.l { white-space: nowrap; }
span.key { display: inline-block; width: 12px; height: 12px; margin-right: 6px; vertical-align: -1px; }
ul.notes { font-size: 14px; color: #444; }
)";

/// Profiles in d_pv when every bed has the same d_pv, else in mm.
double commonDpv(const Comparison& c)
{
    const double dpv = c.beds.front().result.geometry.dpv;
    if (!(dpv > 0)) return 0;
    for (const ComparedBed& b : c.beds)
        if (std::abs(b.result.geometry.dpv - dpv) > 1e-6 * dpv) return 0;
    return dpv;
}

void distanceAxis(PlotSpec& p, double dpv, const char* what)
{
    if (dpv > 0) {
        p.xLabel = std::string(what) + " (pellet diameters d_pv = " + f(dpv) + " mm)";
        p.topLabel = std::string(what) + " (mm)";
        p.topScale = dpv;
    } else {
        p.xLabel = std::string(what) + " (mm)";
    }
}

/// The legend names a bed by its label (the beds table gives its input and colour).
std::string legendName(const ComparedBed& b)
{
    const size_t runs = b.result.runs.size();
    return runs > 1 ? b.label + " (mean of " + std::to_string(runs) + " runs)" : b.label;
}

std::string radialPlot(const Comparison& c)
{
    const double dpv = commonDpv(c);
    const double scale = dpv > 0 ? 1.0 / dpv : 1.0;
    PlotSpec p;
    p.id = "compare-radial";
    p.title = "Radial voidage, " + std::to_string(c.params.rings) + " rings over 0 < z < H of each bed";
    distanceAxis(p, dpv, "distance from the wall");
    p.yLabel = "voidage";
    p.xMin = 0;
    p.xMax = c.beds.front().result.geometry.innerRadius * scale;
    p.yMin = 0;
    p.yMax = 1.05;
    for (size_t n = 0; n < c.beds.size(); ++n) {
        const AggregateResult& r = c.beds[n].result;
        PlotSeries s;
        s.label = legendName(c.beds[n]);
        s.colour = colour(n);
        s.markers = true;
        for (size_t k = 0; k < r.radial.size(); ++k) {
            s.x.push_back(r.radial[k].wallDistance * scale);
            s.y.push_back(r.radial[k].voidage);
            if (r.runs.size() > 1) {
                s.lo.push_back(r.radial[k].voidage - r.radialStdev[k]);
                s.hi.push_back(r.radial[k].voidage + r.radialStdev[k]);
            }
        }
        p.series.push_back(s);
    }
    return svgPlot(p);
}

std::string radialDifferencePlot(const Comparison& c)
{
    const double dpv = commonDpv(c);
    const double scale = dpv > 0 ? 1.0 / dpv : 1.0;
    PlotSpec p;
    p.id = "compare-radial-difference";
    p.title = "Radial voidage minus " + c.beds.front().label + "'s, ring by ring";
    distanceAxis(p, dpv, "distance from the wall");
    p.yLabel = "voidage difference";
    p.xMin = 0;
    p.xMax = c.beds.front().result.geometry.innerRadius * scale;
    p.height = 320;
    const AggregateResult& a = c.beds.front().result;
    for (size_t n = 1; n < c.beds.size(); ++n) {
        const AggregateResult& r = c.beds[n].result;
        PlotSeries s;
        s.label = c.beds[n].label + ", rms " + f(c.radialRms[n], 2);
        s.colour = colour(n);
        s.markers = true;
        for (size_t k = 0; k < r.radial.size() && k < a.radial.size(); ++k) {
            s.x.push_back(r.radial[k].wallDistance * scale);
            s.y.push_back(r.radial[k].voidage - a.radial[k].voidage);
        }
        p.series.push_back(s);
    }
    p.hLines.push_back({0.0, "", "#555555"});
    return svgPlot(p);
}

std::string axialPlot(const Comparison& c)
{
    const double dpv = commonDpv(c);
    const double scale = dpv > 0 ? 1.0 / dpv : 1.0;
    PlotSpec p;
    p.id = "compare-axial";
    p.title = "Axial voidage, " + f(c.params.sliceVoxels * c.voxelSize, 3) + " mm slices";
    distanceAxis(p, dpv, "height above the base");
    p.yLabel = "voidage";
    p.xMin = 0;
    p.yMin = 0;
    p.yMax = 1.05;
    double xMax = 0;
    for (size_t n = 0; n < c.beds.size(); ++n) {
        const AggregateResult& r = c.beds[n].result;
        PlotSeries s;
        s.label = legendName(c.beds[n]);
        s.colour = colour(n);
        s.markers = r.axial.size() < 150;
        for (size_t k = 0; k < r.axial.size(); ++k) {
            xMax = std::max(xMax, r.axial[k].z1 * scale);
            s.x.push_back(r.axial[k].z * scale);
            s.y.push_back(r.axial[k].voidage);
            if (r.runs.size() > 1) {
                s.lo.push_back(r.axial[k].voidage - r.axialStdev[k]);
                s.hi.push_back(r.axial[k].voidage + r.axialStdev[k]);
            }
        }
        p.series.push_back(s);
    }
    if (xMax > 0) p.xMax = xMax;
    return svgPlot(p);
}

/// The tilt histograms of all pellets, as fractions, bars side by side per bin.
std::string tiltPlot(const Comparison& c)
{
    PlotSpec p;
    p.id = "compare-tilt";
    p.title = "Angle between pellet axis and column axis, all pellets";
    p.xLabel = "angle (degrees): 0 upright, 90 lying";
    p.yLabel = "fraction of pellets";
    p.xMin = 0;
    p.xMax = 90;
    p.yMin = 0;
    const double w = 90.0 / double(std::max(1, c.orientationBins));
    std::vector<size_t> with;
    for (size_t n = 0; n < c.beds.size(); ++n)
        if (c.beds[n].result.orientation.available && c.beds[n].result.orientation.all.total > 0) with.push_back(n);
    const double bar = 0.8 * w / double(std::max<size_t>(1, with.size()));
    const OrientationStats* any = nullptr;
    for (size_t m = 0; m < with.size(); ++m) {
        const OrientationStats& o = c.beds[with[m]].result.orientation;
        any = &o;
        PlotSeries s;
        s.kind = PlotSeries::BARS;
        s.label = c.beds[with[m]].label + " (" + std::to_string(o.all.total) + " pellets)";
        s.colour = colour(with[m]);
        s.barWidth = bar;
        s.barOffset = (double(m) - 0.5 * double(with.size() - 1)) * bar;
        for (size_t b = 0; b < o.all.counts.size(); ++b) {
            s.x.push_back(o.all.edgesDeg[b] + 0.5 * w);
            s.y.push_back(double(o.all.counts[b]) / double(o.all.total));
        }
        p.series.push_back(s);
    }
    if (any) {
        PlotSeries random;
        random.label = "random orientation";
        random.colour = "#555555";
        random.dashed = true;
        random.markers = true;
        for (size_t b = 0; b < any->randomFraction.size(); ++b) {
            random.x.push_back(any->all.edgesDeg[b] + 0.5 * w);
            random.y.push_back(any->randomFraction[b]);
        }
        p.series.push_back(random);
    }
    return svgPlot(p);
}

std::string tubesText(const std::vector<Tube>& tubes)
{
    if (tubes.empty()) return "none";
    std::string s;
    for (const Tube& t : tubes) s += (s.empty() ? "" : "; ") + f(t.diameter) + " mm at (" + f(t.x) + ", " + f(t.y) + ")";
    return s;
}

void bedsTable(std::ostringstream& o, const Comparison& c)
{
    o << "<table>\n<tr><th>bed</th><th>input</th><th>kind</th><th>runs</th><th>measured</th><th>d_pv</th></tr>\n";
    for (size_t n = 0; n < c.beds.size(); ++n) {
        const ComparedBed& b = c.beds[n];
        o << "<tr><th class=\"l\"><span class=\"key\" style=\"background:" << colour(n) << "\"></span>" << htmlEscape(b.label)
          << "</th><td>" << htmlEscape(b.input) << "</td><td>" << htmlEscape(b.kind) << "</td><td class=\"n\">"
          << b.result.runs.size() << "</td><td>";
        for (size_t k = 0; k < b.measured.size(); ++k) o << (k ? "<br>" : "") << htmlEscape(b.measured[k]);
        o << "</td><td class=\"n\">" << (b.result.geometry.dpv > 0 ? f(b.result.geometry.dpv) + " mm" : "&ndash;")
          << "</td></tr>\n";
    }
    o << "</table>\n";
}

void parametersTable(std::ostringstream& o, const Comparison& c)
{
    const BedGeometry& g = c.beds.front().result.geometry;
    auto row = [&](const std::string& label, const std::string& value) {
        o << "<tr><th class=\"l\">" << label << "</th><td>" << value << "</td></tr>\n";
    };
    o << "<table>\n";
    row("voxel size h", f(c.voxelSize) + " mm (" + htmlEscape(c.voxelSizeRule) + ")");
    row("column inner diameter D", f(2 * g.innerRadius) + " mm");
    row("internal tubes", htmlEscape(tubesText(g.tubes)));
    row("rings, slices", std::to_string(c.params.rings) + " rings, " + std::to_string(c.params.sliceVoxels) + "-voxel slices (" +
                             f(c.params.sliceVoxels * c.voxelSize, 3) + " mm)");
    row("packing height H", c.params.height > 0 ? f(c.params.height) + " mm for every bed" : "found in each bed (auto)");
    row("end exclusion", f(c.params.endExclusion) + " d_pv at the base and below H");
    row("orientation bins", std::to_string(c.orientationBins) + " over 0..90&deg;");
    o << "</table>\n";
}

void figuresTable(std::ostringstream& o, const Comparison& c)
{
    o << "<table>\n<tr><th>figure</th>";
    for (size_t n = 0; n < c.beds.size(); ++n) {
        o << "<th>" << htmlEscape(c.beds[n].label) << "</th>";
        if (n > 0) o << "<th>" << htmlEscape(c.beds[n].label) << " &minus; " << htmlEscape(c.beds.front().label) << "</th>";
    }
    o << "</tr>\n";
    for (const FigureComparison& fig : c.figures) {
        o << "<tr><th class=\"l\">" << htmlEscape(fig.label) << "</th>";
        for (size_t n = 0; n < c.beds.size(); ++n) {
            o << "<td class=\"n\">" << f(fig.mean[n]);
            if (fig.runs[n] > 1) o << " &plusmn; " << f(fig.stdev[n], 2);
            o << "</td>";
            if (n > 0) o << "<td class=\"d\">" << signedValue(fig.difference[n]) << "</td>";
        }
        o << "</tr>\n";
    }
    o << "<tr><th class=\"l\">radial voidage, rms of the difference to " << htmlEscape(c.beds.front().label)
      << " over the rings</th>";
    for (size_t n = 0; n < c.beds.size(); ++n) {
        o << "<td class=\"n\"></td>";
        if (n > 0) o << "<td class=\"d\">" << f(c.radialRms[n], 3) << "</td>";
    }
    o << "</tr>\n<tr><th class=\"l\">radial voidage, largest difference of a ring</th>";
    for (size_t n = 0; n < c.beds.size(); ++n) {
        o << "<td class=\"n\"></td>";
        if (n > 0) o << "<td class=\"d\">" << f(c.radialMaxDifference[n], 3) << "</td>";
    }
    o << "</tr>\n</table>\n";
}

} // namespace

std::string compareReportHtml(const Comparison& c)
{
    std::ostringstream o;
    const std::string title = "Comparison of " + std::to_string(c.beds.size()) + " beds";
    o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << title
      << "</title>\n<style>" << STYLE << "</style>\n</head>\n<body>\n<h1>" << title << "</h1>\n<p class=\"sub\">vdbpack "
      << version() << ". Every bed measured on the same lattice with the same parameters; differences are to bed "
      << htmlEscape(c.beds.front().label) << "; replicates show mean &plusmn; sample stdev across runs. Definitions: "
      << "docs/analysis.md.</p>\n";

    o << "<h2>Beds</h2>\n";
    bedsTable(o, c);
    o << "<h2>Measured with</h2>\n";
    parametersTable(o, c);
    o << "<h2>Bed figures</h2>\n";
    figuresTable(o, c);
    o << "<h2>Radial profile</h2>\n" << radialPlot(c);
    if (c.beds.size() > 1) o << radialDifferencePlot(c);
    o << "<h2>Axial profile</h2>\n" << axialPlot(c);
    bool tilt = false;
    for (const ComparedBed& b : c.beds) tilt = tilt || (b.result.orientation.available && b.result.orientation.all.total > 0);
    if (tilt) o << "<h2>Tilt of the pellets</h2>\n" << tiltPlot(c);

    std::vector<std::string> notes = c.notes;
    for (const ComparedBed& b : c.beds)
        for (const std::string& n : b.result.notes) notes.push_back(b.label + ": " + n);
    if (!notes.empty()) {
        o << "<h2>Notes</h2>\n<ul class=\"notes\">\n";
        for (const std::string& n : notes) o << "<li>" << htmlEscape(n) << "</li>\n";
        o << "</ul>\n";
    }
    o << "</body>\n</html>\n";
    return o.str();
}

} // namespace vdbpack::detail
