/// @file analysis/SvgPlot.cpp
/// @brief SVG plots for the report: frame, "nice" ticks on both axes, optional top
/// axis in other units, shaded ranges, reference lines, bands, lines and bars, legend.
#include "analysis/SvgPlot.h"

#include <vdbpack/Format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace vdbpack::detail {

namespace {

/// Tick step of about range / target, rounded to 1, 2 or 5 times a power of ten.
double niceStep(double range, int target)
{
    const double raw = range / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / mag;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

std::vector<double> ticks(double lo, double hi, int target)
{
    std::vector<double> t;
    if (!(hi > lo)) return t;
    const double step = niceStep(hi - lo, target);
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
        t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    return t;
}

void dataRange(const PlotSpec& s, bool xAxis, double& lo, double& hi)
{
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const PlotSeries& p : s.series) {
        const std::vector<double>& v = xAxis ? p.x : p.y;
        for (size_t n = 0; n < v.size(); ++n) {
            double a = v[n], b = v[n];
            if (xAxis && p.kind == PlotSeries::BARS) {
                a += p.barOffset - 0.5 * p.barWidth;
                b += p.barOffset + 0.5 * p.barWidth;
            }
            if (!xAxis && n < p.lo.size() && n < p.hi.size()) {
                if (std::isfinite(p.lo[n])) a = std::min(a, p.lo[n]);
                if (std::isfinite(p.hi[n])) b = std::max(b, p.hi[n]);
            }
            if (std::isfinite(a)) lo = std::min(lo, a);
            if (std::isfinite(b)) hi = std::max(hi, b);
        }
    }
    if (!std::isfinite(lo)) {
        lo = 0;
        hi = 1;
    }
    if (!xAxis && std::any_of(s.series.begin(), s.series.end(), [](const PlotSeries& p) { return p.kind == PlotSeries::BARS; }))
        lo = std::min(lo, 0.0);
    if (hi <= lo) hi = lo + 1;
}

} // namespace

std::string htmlEscape(const std::string& text)
{
    std::string out;
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string svgPlot(const PlotSpec& s)
{
    double x0, x1, y0, y1;
    dataRange(s, true, x0, x1);
    dataRange(s, false, y0, y1);
    if (std::isfinite(s.xMin)) x0 = s.xMin;
    if (std::isfinite(s.xMax)) x1 = s.xMax;
    if (std::isfinite(s.yMin)) y0 = s.yMin;
    if (std::isfinite(s.yMax)) y1 = s.yMax;
    if (!std::isfinite(s.yMin) || !std::isfinite(s.yMax)) {
        const double pad = 0.05 * (y1 - y0);
        if (!std::isfinite(s.yMin)) y0 -= pad;
        if (!std::isfinite(s.yMax)) y1 += pad;
    }
    // The legend goes right of the plot area, where it cannot hide data.
    const bool legend = std::any_of(s.series.begin(), s.series.end(), [](const PlotSeries& p) { return !p.label.empty(); });
    const double left = 70, right = legend ? 215 : 20, top = s.topScale > 0 ? 62 : 36, bottom = 52;
    const double W = s.width - left - right, H = s.height - top - bottom;
    auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * W; };
    auto Y = [&](double y) { return top + (y1 - y) / (y1 - y0) * H; };

    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << s.width << "\" height=\"" << s.height
      << "\" viewBox=\"0 0 " << s.width << ' ' << s.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    if (!s.title.empty())
        o << "<text x=\"" << formatFixed(left, 1) << "\" y=\"16\" font-size=\"14\" font-weight=\"bold\">" << htmlEscape(s.title) << "</text>\n";
    o << "<defs><clipPath id=\"clip-" << s.id << "\"><rect x=\"" << formatFixed(left, 1) << "\" y=\"" << formatFixed(top, 1) << "\" width=\"" << formatFixed(W, 1)
      << "\" height=\"" << formatFixed(H, 1) << "\"/></clipPath></defs>\n";
    const std::string clip = "clip-path=\"url(#clip-" + s.id + ")\"";

    // Shaded ranges, grid and ticks.
    for (const auto& r : s.shaded) {
        const double a = X(std::max(r.x0, x0)), b = X(std::min(r.x1, x1));
        if (b <= a) continue;
        o << "<rect x=\"" << formatFixed(a, 1) << "\" y=\"" << formatFixed(top, 1) << "\" width=\"" << formatFixed(b - a, 1) << "\" height=\"" << formatFixed(H, 1)
          << "\" fill=\"#f3efe0\"/>\n";
        if (!r.label.empty())
            o << "<text x=\"" << formatFixed(0.5 * (a + b), 1) << "\" y=\"" << formatFixed(top + 14, 1) << "\" text-anchor=\"middle\" fill=\"#8a7a40\">"
              << htmlEscape(r.label) << "</text>\n";
    }
    for (double t : ticks(x0, x1, 8)) {
        o << "<line x1=\"" << formatFixed(X(t), 1) << "\" x2=\"" << formatFixed(X(t), 1) << "\" y1=\"" << formatFixed(top, 1) << "\" y2=\"" << formatFixed(top + H, 1)
          << "\" stroke=\"#e6e6e6\"/>\n";
        o << "<line x1=\"" << formatFixed(X(t), 1) << "\" x2=\"" << formatFixed(X(t), 1) << "\" y1=\"" << formatFixed(top + H, 1) << "\" y2=\"" << formatFixed(top + H + 5, 1)
          << "\" stroke=\"black\"/>\n";
        o << "<text x=\"" << formatFixed(X(t), 1) << "\" y=\"" << formatFixed(top + H + 18, 1) << "\" text-anchor=\"middle\">" << formatNumber(t, 4) << "</text>\n";
    }
    for (double t : ticks(y0, y1, 6)) {
        o << "<line x1=\"" << formatFixed(left, 1) << "\" x2=\"" << formatFixed(left + W, 1) << "\" y1=\"" << formatFixed(Y(t), 1) << "\" y2=\"" << formatFixed(Y(t), 1)
          << "\" stroke=\"#e6e6e6\"/>\n";
        o << "<line x1=\"" << formatFixed(left - 5, 1) << "\" x2=\"" << formatFixed(left, 1) << "\" y1=\"" << formatFixed(Y(t), 1) << "\" y2=\"" << formatFixed(Y(t), 1)
          << "\" stroke=\"black\"/>\n";
        o << "<text x=\"" << formatFixed(left - 8, 1) << "\" y=\"" << formatFixed(Y(t) + 4, 1) << "\" text-anchor=\"end\">" << formatNumber(t, 4) << "</text>\n";
    }
    if (s.topScale > 0) {
        for (double t : ticks(x0 * s.topScale, x1 * s.topScale, 8)) {
            const double xp = X(t / s.topScale);
            o << "<line x1=\"" << formatFixed(xp, 1) << "\" x2=\"" << formatFixed(xp, 1) << "\" y1=\"" << formatFixed(top - 5, 1) << "\" y2=\"" << formatFixed(top, 1)
              << "\" stroke=\"black\"/>\n";
            o << "<text x=\"" << formatFixed(xp, 1) << "\" y=\"" << formatFixed(top - 9, 1) << "\" text-anchor=\"middle\">" << formatNumber(t, 4) << "</text>\n";
        }
        o << "<text x=\"" << formatFixed(left + 0.5 * W, 1) << "\" y=\"" << formatFixed(top - 26, 1) << "\" text-anchor=\"middle\">"
          << htmlEscape(s.topLabel) << "</text>\n";
    }

    // Bands, bars, lines.
    for (const PlotSeries& p : s.series) {
        if (p.lo.size() == p.x.size() && p.hi.size() == p.x.size() && !p.x.empty()) {
            std::string up, down;
            for (size_t n = 0; n < p.x.size(); ++n) {
                if (!std::isfinite(p.lo[n]) || !std::isfinite(p.hi[n])) continue;
                up += formatFixed(X(p.x[n]), 1) + "," + formatFixed(Y(p.hi[n]), 1) + " ";
            }
            for (size_t n = p.x.size(); n-- > 0;) {
                if (!std::isfinite(p.lo[n]) || !std::isfinite(p.hi[n])) continue;
                down += formatFixed(X(p.x[n]), 1) + "," + formatFixed(Y(p.lo[n]), 1) + " ";
            }
            o << "<polygon points=\"" << up << down << "\" fill=\"" << p.colour << "\" fill-opacity=\"0.2\" stroke=\"none\" "
              << clip << "/>\n";
        }
        if (p.kind == PlotSeries::BARS) {
            for (size_t n = 0; n < p.x.size(); ++n) {
                if (!std::isfinite(p.y[n])) continue;
                const double a = X(p.x[n] + p.barOffset - 0.5 * p.barWidth), b = X(p.x[n] + p.barOffset + 0.5 * p.barWidth);
                const double ya = Y(std::max(p.y[n], y0)), yb = Y(std::max(0.0, y0));
                o << "<rect x=\"" << formatFixed(a, 1) << "\" y=\"" << formatFixed(std::min(ya, yb), 1) << "\" width=\"" << formatFixed(b - a, 1) << "\" height=\""
                  << formatFixed(std::abs(yb - ya), 1) << "\" fill=\"" << p.colour << "\" fill-opacity=\"0.85\"><title>"
                  << htmlEscape(p.label) << ": " << formatNumber(p.y[n], 4) << "</title></rect>\n";
            }
            continue;
        }
        std::string path;
        bool pen = false;
        for (size_t n = 0; n < p.x.size(); ++n) {
            if (!std::isfinite(p.x[n]) || !std::isfinite(p.y[n])) {
                pen = false;
                continue;
            }
            path += (pen ? "L" : "M") + formatFixed(X(p.x[n]), 1) + "," + formatFixed(Y(p.y[n]), 1) + " ";
            pen = true;
        }
        o << "<path d=\"" << path << "\" fill=\"none\" stroke=\"" << p.colour << "\" stroke-width=\"1.8\""
          << (p.dashed ? " stroke-dasharray=\"6,4\"" : "") << ' ' << clip << "/>\n";
        if (p.markers)
            for (size_t n = 0; n < p.x.size(); ++n)
                if (std::isfinite(p.x[n]) && std::isfinite(p.y[n]))
                    o << "<circle cx=\"" << formatFixed(X(p.x[n]), 1) << "\" cy=\"" << formatFixed(Y(p.y[n]), 1) << "\" r=\"2.2\" fill=\"" << p.colour
                      << "\" " << clip << "/>\n";
    }
    for (const auto& r : s.hLines) {
        if (!std::isfinite(r.value) || r.value < y0 || r.value > y1) continue;
        o << "<line x1=\"" << formatFixed(left, 1) << "\" x2=\"" << formatFixed(left + W, 1) << "\" y1=\"" << formatFixed(Y(r.value), 1) << "\" y2=\""
          << formatFixed(Y(r.value), 1) << "\" stroke=\"" << r.colour << "\" stroke-dasharray=\"5,4\"/>\n";
        o << "<text x=\"" << formatFixed(left + W - 4, 1) << "\" y=\"" << formatFixed(Y(r.value) - 4, 1) << "\" text-anchor=\"end\" fill=\"" << r.colour
          << "\">" << htmlEscape(r.label) << "</text>\n";
    }
    int vIndex = 0; // labels of successive lines are staggered so they do not overlap
    for (const auto& r : s.vLines) {
        if (!std::isfinite(r.value) || r.value < x0 || r.value > x1) continue;
        o << "<line x1=\"" << formatFixed(X(r.value), 1) << "\" x2=\"" << formatFixed(X(r.value), 1) << "\" y1=\"" << formatFixed(top, 1) << "\" y2=\""
          << formatFixed(top + H, 1) << "\" stroke=\"" << r.colour << "\" stroke-dasharray=\"5,4\"/>\n";
        const double ty = s.vLabelsTop ? top + 14 + 15 * vIndex : top + H - 6 - 15 * vIndex;
        o << "<text x=\"" << formatFixed(X(r.value) - 4, 1) << "\" y=\"" << formatFixed(ty, 1) << "\" text-anchor=\"end\" fill=\"" << r.colour
          << "\">" << htmlEscape(r.label) << "</text>\n";
        ++vIndex;
    }

    // Frame, axis labels, legend.
    o << "<rect x=\"" << formatFixed(left, 1) << "\" y=\"" << formatFixed(top, 1) << "\" width=\"" << formatFixed(W, 1) << "\" height=\"" << formatFixed(H, 1)
      << "\" fill=\"none\" stroke=\"black\"/>\n";
    o << "<text x=\"" << formatFixed(left + 0.5 * W, 1) << "\" y=\"" << formatFixed(s.height - 12, 1) << "\" text-anchor=\"middle\">"
      << htmlEscape(s.xLabel) << "</text>\n";
    o << "<text transform=\"translate(16," << formatFixed(top + 0.5 * H, 1) << ") rotate(-90)\" text-anchor=\"middle\">"
      << htmlEscape(s.yLabel) << "</text>\n";
    double ly = top + 14;
    for (const PlotSeries& p : s.series) {
        if (p.label.empty()) continue;
        const double lx = left + W + 12;
        if (p.kind == PlotSeries::BARS)
          o << "<rect x=\"" << formatFixed(lx, 1) << "\" y=\"" << formatFixed(ly - 8, 1) << "\" width=\"18\" height=\"9\" fill=\"" << p.colour << "\"/>\n";
        else
          o << "<line x1=\"" << formatFixed(lx, 1) << "\" x2=\"" << formatFixed(lx + 18, 1) << "\" y1=\"" << formatFixed(ly - 4, 1) << "\" y2=\"" << formatFixed(ly - 4, 1)
            << "\" stroke=\"" << p.colour << "\" stroke-width=\"2\"" << (p.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
        o << "<text x=\"" << formatFixed(lx + 24, 1) << "\" y=\"" << formatFixed(ly, 1) << "\">" << htmlEscape(p.label) << "</text>\n";
        ly += 16;
    }
    o << "</svg>\n";
    return o.str();
}

} // namespace vdbpack::detail
