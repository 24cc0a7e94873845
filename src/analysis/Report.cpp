/// @file analysis/Report.cpp
/// @brief report.html: the bed figures in a table, the radial, axial and orientation
/// plots as inline SVG, the interactive 3-D view (ReportView.h: three.js and the data
/// inlined) and the pictures as base64 PNG. No network resources: the page works offline,
/// and everything but the 3-D view shows without scripts.
#include "analysis/Report.h"

#include "analysis/Output.h"
#include "analysis/Png.h"
#include "analysis/ReportView.h"
#include "analysis/SvgPlot.h"

#include <vdbpack/Version.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace vdbpack::detail {

namespace {

constexpr double NaN = PlotSpec::AUTO;

std::string f(double v, int digits = 4)
{
    if (!std::isfinite(v)) return "&ndash;";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

std::string fixed(double v, int decimals)
{
    if (!std::isfinite(v)) return "&ndash;";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

const char* const STYLE = R"(
body { font-family: sans-serif; max-width: 1120px; margin: 24px auto; padding: 0 16px; color: #222; }
h1 { font-size: 24px; margin-bottom: 4px; } h2 { font-size: 18px; margin-top: 28px; border-bottom: 1px solid #ddd; }
p.sub { color: #666; margin-top: 0; }
table { border-collapse: collapse; font-size: 14px; width: 100%; }
td, th { border: 1px solid #d4d4d4; padding: 3px 9px; text-align: left; vertical-align: top; }
th { background: #f4f4f4; }
td.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; width: 1%; }
th.l { width: 1%; white-space: nowrap; }
td.c { color: #555; font-size: 13px; }
figure { display: inline-block; vertical-align: top; margin: 8px 16px 8px 0; }
figcaption { font-size: 13px; color: #555; max-width: 720px; }
img.pic { border: 1px solid #ccc; image-rendering: pixelated; max-width: 100%; }
ul.notes { font-size: 14px; color: #444; }
)";

/// One row of the figures table.
void row(std::ostringstream& o, const std::string& label, const std::string& value, const std::string& comment = "")
{
    o << "<tr><th class=\"l\">" << label << "</th><td class=\"n\">" << value << "</td><td class=\"c\">" << comment << "</td></tr>\n";
}

/// A row whose value is text: it spans the value and comment columns.
void textRow(std::ostringstream& o, const std::string& label, const std::string& text)
{
    o << "<tr><th class=\"l\">" << label << "</th><td colspan=\"2\">" << text << "</td></tr>\n";
}

std::string tubesText(const std::vector<Tube>& tubes)
{
    if (tubes.empty()) return "none";
    std::string s;
    for (const Tube& t : tubes) s += (s.empty() ? "" : "; ") + f(t.diameter) + " mm at (" + f(t.x) + ", " + f(t.y) + ")";
    return s;
}

std::string radialPlot(const std::vector<RadialRing>& rings, const std::vector<double>& stdev, const BedGeometry& g,
                       const ProfilePoint& minimum, const ProfilePoint& peak, const std::string& title)
{
    PlotSpec p;
    p.id = "radial";
    p.title = title;
    const bool inDpv = g.dpv > 0;
    p.xLabel = inDpv ? "distance from the wall (pellet diameters d_pv = " + f(g.dpv) + " mm)" : "distance from the wall (mm)";
    p.yLabel = "voidage";
    if (inDpv) {
        p.topLabel = "distance from the wall (mm)";
        p.topScale = g.dpv;
    }
    p.xMin = 0;
    p.xMax = inDpv ? g.innerRadius / g.dpv : g.innerRadius;
    p.yMin = 0;
    p.yMax = 1.05;
    PlotSeries s;
    s.label = stdev.empty() ? "ring voidage" : "mean, band +/- 1 stdev";
    s.markers = true;
    for (size_t n = 0; n < rings.size(); ++n) {
        s.x.push_back(inDpv ? rings[n].overDpv : rings[n].wallDistance);
        s.y.push_back(rings[n].voidage);
        if (!stdev.empty()) {
            s.lo.push_back(rings[n].voidage - stdev[n]);
            s.hi.push_back(rings[n].voidage + stdev[n]);
        }
    }
    bool tubes = false;
    PlotSeries t;
    t.label = "tube fraction of the ring";
    t.colour = "#7f7f7f";
    t.dashed = true;
    for (size_t n = 0; n < rings.size(); ++n) {
        t.x.push_back(s.x[n]);
        t.y.push_back(rings[n].tubeFraction);
        tubes = tubes || rings[n].tubeFraction > 0;
    }
    p.series.push_back(s);
    if (tubes) p.series.push_back(t);
    const double scale = inDpv ? 1.0 / g.dpv : 1.0;
    if (minimum.found) p.vLines.push_back({minimum.wallDistance * scale, "first minimum " + f(minimum.voidage, 3), "#d62728"});
    if (peak.found) p.vLines.push_back({peak.wallDistance * scale, "first peak " + f(peak.voidage, 3), "#2ca02c"});
    return svgPlot(p);
}

std::string axialPlot(const std::vector<AxialSlice>& slices, const std::vector<double>& stdev, const BedGeometry& g,
                      double bulkZ0, double bulkZ1, double bulk, double H, const std::string& title)
{
    PlotSpec p;
    p.id = "axial";
    p.title = title;
    const bool inDpv = g.dpv > 0;
    const double scale = inDpv ? 1.0 / g.dpv : 1.0;
    p.xLabel = inDpv ? "height above the base (pellet diameters d_pv = " + f(g.dpv) + " mm)" : "height above the base (mm)";
    p.yLabel = "voidage";
    if (inDpv) {
        p.topLabel = "height above the base (mm)";
        p.topScale = g.dpv;
    }
    p.xMin = 0;
    p.yMin = 0;
    p.yMax = 1.05;
    PlotSeries s;
    s.label = stdev.empty() ? "slice voidage" : "mean, band +/- 1 stdev";
    s.colour = "#9467bd";
    s.markers = slices.size() < 150;
    double xMax = 0;
    for (size_t n = 0; n < slices.size(); ++n) {
        s.x.push_back(slices[n].z * scale);
        s.y.push_back(slices[n].voidage);
        xMax = std::max(xMax, slices[n].z1 * scale);
        if (!stdev.empty()) {
            s.lo.push_back(slices[n].voidage - stdev[n]);
            s.hi.push_back(slices[n].voidage + stdev[n]);
        }
    }
    p.xMax = std::max(xMax, H * scale);
    p.series.push_back(s);
    p.shaded.push_back({bulkZ0 * scale, bulkZ1 * scale, "bulk region"});
    p.hLines.push_back({bulk, "bulk voidage " + f(bulk, 3), "#d62728"});
    p.vLines.push_back({H * scale, "H", "#555555"});
    return svgPlot(p);
}

std::string orientationPlot(const OrientationStats& o)
{
    PlotSpec p;
    p.id = "orientation";
    p.title = "Angle between pellet axis and column axis";
    p.xLabel = "angle (degrees): 0 upright, 90 lying";
    p.yLabel = "fraction of pellets";
    p.xMin = 0;
    p.xMax = 90;
    p.yMin = 0;
    const size_t bins = o.all.counts.size();
    const double w = bins ? 90.0 / double(bins) : 90.0;
    PlotSeries all, wall, random;
    all.kind = wall.kind = PlotSeries::BARS;
    all.label = "all pellets (" + std::to_string(o.all.total) + ")";
    wall.label = "wall layer (" + std::to_string(o.wall.total) + ")";
    wall.colour = "#ff7f0e";
    random.label = "random orientation";
    random.colour = "#555555";
    random.dashed = true;
    random.markers = true;
    all.barWidth = wall.barWidth = 0.4 * w;
    all.barOffset = -0.2 * w;
    wall.barOffset = 0.2 * w;
    for (size_t b = 0; b < bins; ++b) {
        const double x = o.all.edgesDeg[b] + 0.5 * w;
        all.x.push_back(x);
        wall.x.push_back(x);
        random.x.push_back(x);
        all.y.push_back(o.all.total ? double(o.all.counts[b]) / double(o.all.total) : NaN);
        wall.y.push_back(o.wall.total ? double(o.wall.counts[b]) / double(o.wall.total) : NaN);
        random.y.push_back(o.randomFraction[b]);
    }
    p.series = {all, wall, random};
    return svgPlot(p);
}

std::string contactPlot(const ContactStats& c)
{
    PlotSpec p;
    p.id = "contacts";
    p.title = "Touching neighbours per pellet";
    p.xLabel = "neighbours (pellets touching face to face)";
    p.vLabelsTop = true;
    p.yLabel = "pellets";
    p.width = 520;
    p.height = 300;
    p.yMin = 0;
    PlotSeries s;
    s.kind = PlotSeries::BARS;
    s.barWidth = 0.7;
    s.colour = "#17becf";
    for (size_t n = 0; n < c.distribution.size(); ++n) {
        s.x.push_back(double(n));
        s.y.push_back(double(c.distribution[n]));
    }
    p.xMin = -0.5;
    p.xMax = double(std::max<size_t>(c.distribution.size(), 2)) - 0.5;
    p.series = {s};
    if (std::isfinite(c.coordination)) p.vLines.push_back({c.coordination, "mean " + f(c.coordination, 3), "#d62728"});
    return svgPlot(p);
}

void pictures(std::ostringstream& o, const std::vector<VoidageResult::Image>& images)
{
    if (images.empty()) return;
    o << "<h2>Pictures</h2>\n";
    for (const auto& img : images)
        o << "<figure><img class=\"pic\" alt=\"" << htmlEscape(img.name) << "\" src=\"data:image/png;base64,"
          << base64(img.png) << "\"><figcaption>" << htmlEscape(img.caption) << " (" << htmlEscape(img.name)
          << ")</figcaption></figure>\n";
}

void header(std::ostringstream& o, const std::string& title, const std::string& sub)
{
    o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << htmlEscape(title)
      << "</title>\n<style>" << STYLE << "</style>\n</head>\n<body>\n<h1>" << htmlEscape(title) << "</h1>\n<p class=\"sub\">"
      << sub << "</p>\n";
}

void notes(std::ostringstream& o, const std::vector<std::string>& list)
{
    if (list.empty()) return;
    o << "<h2>Notes</h2>\n<ul class=\"notes\">\n";
    for (const std::string& n : list) o << "<li>" << htmlEscape(n) << "</li>\n";
    o << "</ul>\n";
}

void geometryRows(std::ostringstream& o, const BedGeometry& g, const AnalysisParams& params)
{
    row(o, "voxel size h", f(g.voxelSize) + " mm");
    row(o, "column inner diameter D", f(2 * g.innerRadius) + " mm",
        g.height > 0 ? "interior height " + f(g.height) + " mm" : "height unknown");
    textRow(o, "internal tubes", tubesText(g.tubes));
    row(o, "pellet diameter d_pv", g.dpv > 0 ? f(g.dpv) + " mm" : "&ndash;", "volume-equivalent sphere diameter");
    row(o, "pellet diameter d_ps", g.dps > 0 ? f(g.dps) + " mm" : "&ndash;", "surface-volume (Sauter) diameter");
    row(o, "D / d_pv", f(g.dpv > 0 ? 2 * g.innerRadius / g.dpv : NaN, 4));
    if (!g.tubes.empty()) {
        const double dte = equivalentTubeDiameter(g.innerRadius, g.tubes);
        row(o, "equivalent tube diameter d_te", f(dte) + " mm", "4 A / P of the free cross-section; d_te / d_pv = " +
                                                                     f(g.dpv > 0 ? dte / g.dpv : NaN));
    }
    row(o, "analysis parameters",
        std::to_string(params.rings) + " rings, " + std::to_string(params.sliceVoxels) + "-voxel slices",
        "end exclusion " + f(params.endExclusion) + " d_pv at the base and below H; height " +
            (params.height > 0 ? f(params.height) + " mm (given)" : std::string("auto")));
}

} // namespace

std::string analysisReportHtml(const VoidageResult& r, const std::vector<std::string>& meshFiles)
{
    std::ostringstream o;
    const BedGeometry& g = r.geometry;
    header(o, "Voidage analysis: " + r.source,
           "vdbpack " + std::string(version()) + ", OpenVDB " + openvdbVersion() + ". Definitions: docs/analysis.md.");

    o << "<h2>Bed figures</h2>\n<table>\n<tr><th>figure</th><th>value</th><th>comment</th></tr>\n";
    row(o, "bulk voidage", fixed(r.bulkVoidage, 4) + " &plusmn; " + fixed(r.bulkStdev, 4),
        "mean &plusmn; stdev of " + std::to_string(r.bulkSlices) + " slices: " + htmlEscape(r.bulkRule));
    row(o, "overall voidage, 0 &le; z &lt; H", fixed(r.overallVoidage, 4), "all free voxels below H");
    row(o, "packing height H", f(r.packingHeight) + " mm",
        (g.dpv > 0 ? f(r.packingHeight / g.dpv, 3) + " d_pv; " : std::string()) + htmlEscape(r.heightRule));
    auto point = [&](const char* name, const ProfilePoint& p) {
        if (!p.found) return row(o, name, "&ndash;", "not found");
        row(o, name, fixed(p.voidage, 4),
            "at " + f(p.wallDistance) + " mm" + (g.dpv > 0 ? " = " + f(p.overDpv, 3) + " d_pv" : std::string()) +
                " from the wall (ring " + std::to_string(p.ring + 1) + ")");
    };
    point("radial first minimum", r.firstMinimum);
    point("radial first peak", r.firstPeak);
    if (r.contacts.available) {
        row(o, "pellets in the packing", std::to_string(r.contacts.pellets),
            r.contacts.pelletsAbove ? std::to_string(r.contacts.pelletsAbove) + " more above H" : "");
        row(o, "coordination number", fixed(r.contacts.coordination, 3),
            "mean touching neighbours per pellet (" + std::to_string(r.contacts.pairs) + " touching pairs)");
        row(o, "coordination number, interior", fixed(r.contacts.coordinationInterior, 3),
            std::to_string(r.contacts.interiorPellets) + " pellets more than 1 d_pv from walls, tubes, base and H");
    }
    if (r.orientation.available)
        row(o, "mean tilt of the pellet axis", f(r.orientation.all.meanDeg, 3) + "&deg;",
            "wall layer (" + f(r.orientation.wallLayer) + " mm): " + f(r.orientation.wall.meanDeg, 3) +
                "&deg;; random orientation: 57.3&deg;");
    geometryRows(o, g, r.params);
    textRow(o, "solid", htmlEscape(r.solidGrid));
    textRow(o, "geometry from", htmlEscape(r.geometrySource));
    if (!r.pelletsSource.empty()) textRow(o, "poses from", htmlEscape(r.pelletsSource));
    row(o, "analysis time", f(r.seconds, 3) + " s", "pictures: " + f(r.imageSeconds, 3) + " s");
    o << "</table>\n";

    o << "<h2>Structure of the bulk</h2>\n<table>\n<tr><th>figure</th><th>value</th><th>comment</th></tr>\n"
      << structureReportRows(r) << "</table>\n";

    o << "<h2>Radial profile</h2>\n"
      << radialPlot(r.radial, {}, g, r.firstMinimum, r.firstPeak,
                    "Radial voidage, " + std::to_string(r.radial.size()) + " rings over 0 < z < H")
      << "<h2>Axial profile</h2>\n"
      << axialPlot(r.axial, {}, g, r.bulkZ0, r.bulkZ1, r.bulkVoidage, r.packingHeight,
                   "Axial voidage, " + f(r.params.sliceVoxels * g.voxelSize, 3) + " mm slices");
    if (r.orientation.available || r.contacts.available) o << "<h2>Pellets</h2>\n";
    if (r.orientation.available) o << orientationPlot(r.orientation);
    if (r.contacts.available) o << contactPlot(r.contacts);
    if (!r.images.empty()) o << viewSectionHtml(r);
    pictures(o, r.images);
    if (!meshFiles.empty()) {
        o << "<h2>Surface meshes</h2>\n<p>Written by <code>vdbpack export</code> (docs/cli.md): open them in Blender, "
             "ParaView or a CFD mesher.</p>\n<ul>\n";
        for (const std::string& m : meshFiles) o << "<li><a href=\"" << htmlEscape(m) << "\">" << htmlEscape(m) << "</a></li>\n";
        o << "</ul>\n";
    }
    notes(o, r.notes);
    o << "</body>\n</html>\n";
    return o.str();
}

std::string aggregateReportHtml(const AggregateResult& a, const std::vector<VoidageResult::Image>& images)
{
    std::ostringstream o;
    const BedGeometry& g = a.geometry;
    header(o, "Voidage over " + std::to_string(a.runs.size()) + " runs",
           "vdbpack " + std::string(version()) + ". Mean and sample standard deviation across runs.");

    o << "<h2>Bed figures</h2>\n<table>\n<tr><th>figure</th><th>mean</th><th>stdev across runs</th><th>runs</th>";
    for (size_t n = 0; n < a.runs.size(); ++n) o << "<th>run " << n + 1 << "</th>";
    o << "</tr>\n";
    for (const RunFigure& fig : a.figures) {
        o << "<tr><th class=\"l\">" << htmlEscape(fig.label) << "</th><td class=\"n\">" << f(fig.mean, 4) << "</td><td class=\"n\">"
          << f(fig.stdev, 3) << "</td><td class=\"n\">" << fig.count << "</td>";
        for (double v : fig.values) o << "<td class=\"n\">" << f(v, 4) << "</td>";
        o << "</tr>\n";
    }
    o << "</table>\n<h2>Runs</h2>\n<table>\n";
    for (size_t n = 0; n < a.runs.size(); ++n)
        o << "<tr><th>run " << n + 1 << "</th><td>" << htmlEscape(a.runs[n]) << "</td></tr>\n";
    o << "</table>\n<h2>Geometry</h2>\n<table>\n";
    geometryRows(o, g, a.params);
    o << "</table>\n";
    double bulk = NaN, z0 = NaN, z1 = NaN, H = 0;
    for (const RunFigure& fig : a.figures) {
        if (fig.key == "/bulk_voidage") bulk = fig.mean;
        if (fig.key == "/bulk_z0_mm") z0 = fig.mean;
        if (fig.key == "/bulk_z1_mm") z1 = fig.mean;
        if (fig.key == "/packing_height_mm") H = fig.mean;
    }
    o << "<h2>Radial profile</h2>\n"
      << radialPlot(a.radial, a.radialStdev, g, a.firstMinimum, a.firstPeak,
                    "Radial voidage, mean of " + std::to_string(a.runs.size()) + " runs")
      << "<h2>Axial profile</h2>\n"
      << axialPlot(a.axial, a.axialStdev, g, z0, z1, bulk, H,
                   "Axial voidage, mean of the runs that reach each slice");
    if (a.orientation.available) o << "<h2>Pellets</h2>\n" << orientationPlot(a.orientation);
    pictures(o, images);
    notes(o, a.notes);
    o << "</body>\n</html>\n";
    return o.str();
}

} // namespace vdbpack::detail
