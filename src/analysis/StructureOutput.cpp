/// @file analysis/StructureOutput.cpp
/// @brief The structure figures and the pose-table voxelisation in summary.json, in the
/// terminal summary and in report.html (keys: docs/analysis.md).
#include "analysis/Output.h"

#include "analysis/Measure.h"
#include "analysis/SvgPlot.h"

#include <cmath>
#include <cstdio>

namespace vdbpack::detail {

namespace {

nlohmann::json orNull(bool available, double v) { return available && std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json bandJson(const BandVoidage& b)
{
    return {{"solid_voxels", b.solid}, {"free_voxels", b.free}, {"voidage", b.free > 0 ? nlohmann::json(b.voidage) : nlohmann::json(nullptr)}};
}

nlohmann::json holeJson(const HoleFillSummary& h)
{
    return {{"pellets", h.pellets}, {"mean", h.mean}, {"above_1pct", h.above1}, {"above_5pct", h.above5}, {"max", h.max}};
}

std::string percent(double v, int decimals = 1)
{
    return std::isfinite(v) ? formatFixed(100 * v, decimals) + " %" : "-";
}

std::string fixed(double v, int decimals)
{
    return std::isfinite(v) ? formatFixed(v, decimals) : "-";
}

std::string tiltBins(const AngleHistogram& h)
{
    std::string s;
    for (size_t b = 0; b < h.counts.size(); ++b) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%.0f-%.0f %.1f", b ? ", " : "", h.edgesDeg[b], h.edgesDeg[b + 1],
                      h.total ? 100.0 * double(h.counts[b]) / double(h.total) : 0.0);
        s += buf;
    }
    return s;
}

} // namespace

nlohmann::json structureJson(const StructureStats& s)
{
    const bool b = s.bandsAvailable;
    nlohmann::json j;
    j["bulk_z0_mm"] = s.z0;
    j["bulk_z1_mm"] = s.z1;
    j["bulk_layers"] = s.layers;
    j["bands_available"] = b;
    j["wall_0_5_dpv_voidage"] = orNull(b && s.wallHalf.free > 0, s.wallHalf.voidage);
    j["wall_1_dpv_voidage"] = orNull(b && s.wallOne.free > 0, s.wallOne.voidage);
    j["core_voidage"] = orNull(b && s.core.free > 0, s.core.voidage);
    j["tube_0_5_dpv_voidage"] = orNull(b && s.tubeHalf.free > 0, s.tubeHalf.voidage);
    j["tube_1_dpv_voidage"] = orNull(b && s.tubeOne.free > 0, s.tubeOne.voidage);
    j["bands"] = b ? nlohmann::json{{"wall_0_5_dpv", bandJson(s.wallHalf)}, {"wall_1_dpv", bandJson(s.wallOne)},
                                    {"core", bandJson(s.core)}, {"tube_0_5_dpv", bandJson(s.tubeHalf)},
                                    {"tube_1_dpv", bandJson(s.tubeOne)}}
                   : nlohmann::json(nullptr);
    j["envelope_solid_share"] = orNull(s.envelopeAvailable, s.envelopeShare);
    j["pellet_solid_of_envelope"] = orNull(s.envelopeAvailable, s.solidOfEnvelope);
    j["envelope_pellets"] = s.envelopePellets;
    j["envelope_note"] = s.envelopeNote;
    j["hole_fill"] = s.holeFillAvailable ? nlohmann::json{{"available", true}, {"note", s.holeFillNote},
                                                          {"bulk", holeJson(s.holeFillBulk)}, {"all", holeJson(s.holeFillAll)}}
                                         : nlohmann::json{{"available", false}, {"note", s.holeFillNote}};
    if (s.tiltAvailable) {
        std::vector<double> fractions;
        for (long c : s.tilt.counts) fractions.push_back(s.tilt.total ? double(c) / double(s.tilt.total) : NAN);
        j["tilt"] = {{"available", true},     {"bin_edges_deg", s.tilt.edgesDeg}, {"counts", s.tilt.counts},
                     {"fractions", fractions}, {"total", s.tilt.total},           {"mean_deg", s.tilt.meanDeg},
                     {"share_50_70", s.tilt50to70}};
    } else {
        j["tilt"] = {{"available", false}};
    }
    return j;
}

nlohmann::json poseBedJson(const PoseBedStats& p, double voxelSize)
{
    if (!p.available) return nullptr;
    const double solid = double(p.claimedVoxels);
    return {{"bed_file", p.bedFile},
            {"pellets", p.pellets},
            {"voxel_size_mm", voxelSize},
            {"claimed_voxels", p.claimedVoxels},
            {"shared_voxels", p.sharedVoxels},
            {"shared_percent", solid > 0 ? 100.0 * double(p.sharedVoxels) / solid : 0.0},
            {"container_voxels", p.containerVoxels},
            {"container_percent", solid > 0 ? 100.0 * double(p.containerVoxels) / solid : 0.0}};
}

std::string structureText(const VoidageResult& r)
{
    const StructureStats& s = r.structure;
    std::string out;
    char buf[512];
    if (s.bandsAvailable) {
        std::snprintf(buf, sizeof buf, "wall band voidage %s within 0.5 d_pv, %s within 1 d_pv; core %s (bulk, %.4g <= z <= %.4g mm)\n",
                      fixed(s.wallHalf.voidage, 4).c_str(), fixed(s.wallOne.voidage, 4).c_str(), fixed(s.core.voidage, 4).c_str(),
                      s.z0, s.z1);
        out += buf;
        if (s.tubeOne.free > 0) {
            std::snprintf(buf, sizeof buf, "tube band voidage %s within 0.5 d_pv, %s within 1 d_pv of a tube\n",
                          fixed(s.tubeHalf.voidage, 4).c_str(), fixed(s.tubeOne.voidage, 4).c_str());
            out += buf;
        }
    }
    if (s.envelopeAvailable)
        std::snprintf(buf, sizeof buf, "envelope solid share %.4f (pellet solid / envelope %.4f)\n", s.envelopeShare,
                      s.solidOfEnvelope);
    else
        std::snprintf(buf, sizeof buf, "envelope solid share: not available (%s)\n", s.envelopeNote.c_str());
    out += buf;
    if (s.holeFillAvailable) {
        const HoleFillSummary& b = s.holeFillBulk;
        std::snprintf(buf, sizeof buf, "hole fill of the %ld bulk pellets: mean %s, %s above 1 %%, %s above 5 %%, max %s (all %ld: mean %s, %s above 1 %%)\n",
                      b.pellets, percent(b.mean, 2).c_str(), percent(b.above1).c_str(), percent(b.above5).c_str(),
                      percent(b.max).c_str(), s.holeFillAll.pellets, percent(s.holeFillAll.mean, 2).c_str(),
                      percent(s.holeFillAll.above1).c_str());
    } else {
        std::snprintf(buf, sizeof buf, "hole fill: not available (%s)\n", s.holeFillNote.c_str());
    }
    out += buf;
    if (s.tiltAvailable) {
        std::snprintf(buf, sizeof buf, "bulk tilt (%ld pellets; deg: %%) %s; 50-70 deg %s\n", s.tilt.total,
                      tiltBins(s.tilt).c_str(), percent(s.tilt50to70).c_str());
        out += buf;
    }
    if (r.poseBed.available) {
        const PoseBedStats& p = r.poseBed;
        const double solid = p.claimedVoxels > 0 ? double(p.claimedVoxels) : 1.0;
        std::snprintf(buf, sizeof buf, "pose table: %ld pellets voxelised at %.4g mm; %lld voxels (%.3f %% of the solid) claimed by two pellets, %lld (%.3f %%) in the container walls, base or tubes\n",
                      p.pellets, r.geometry.voxelSize, p.sharedVoxels, 100.0 * double(p.sharedVoxels) / solid,
                      p.containerVoxels, 100.0 * double(p.containerVoxels) / solid);
        out += buf;
    }
    return out;
}

std::string structureReportRows(const VoidageResult& r)
{
    const StructureStats& s = r.structure;
    std::string o;
    auto row = [&](const std::string& label, const std::string& value, const std::string& comment) {
        o += "<tr><th class=\"l\">" + label + "</th><td class=\"n\">" + value + "</td><td class=\"c\">" + comment + "</td></tr>\n";
    };
    const std::string range = "bulk, " + formatNumber(s.z0, 4) + " &le; z &le; " + formatNumber(s.z1, 4) + " mm";
    if (s.bandsAvailable) {
        row("voidage within 0.5 d_pv of the wall", fixed(s.wallHalf.voidage, 4), range);
        row("voidage within 1 d_pv of the wall", fixed(s.wallOne.voidage, 4), range);
        row("voidage of the core", fixed(s.core.voidage, 4), "more than 1 d_pv from the wall and the tubes; " + range);
        if (s.tubeOne.free > 0) {
            row("voidage within 0.5 d_pv of a tube", fixed(s.tubeHalf.voidage, 4), "distance to the nearest tube surface");
            row("voidage within 1 d_pv of a tube", fixed(s.tubeOne.voidage, 4), "");
        }
    }
    row("envelope solid share", s.envelopeAvailable ? fixed(s.envelopeShare, 4) : "n/a",
        s.envelopeAvailable ? "(1 &minus; bulk voidage) / (V / V_envelope), V / V_envelope = " + fixed(s.solidOfEnvelope, 4)
                            : htmlEscape(s.envelopeNote));
    if (s.holeFillAvailable) {
        const HoleFillSummary& b = s.holeFillBulk;
        row("hole fill, mean", percent(b.mean, 2),
            "share of a pellet's hole held by other pellets, " + std::to_string(b.pellets) + " bulk pellets (all " +
                std::to_string(s.holeFillAll.pellets) + ": " + percent(s.holeFillAll.mean, 2) + ")");
        row("hole fill above 1 % / 5 %", percent(b.above1) + " / " + percent(b.above5), "of the bulk pellets; max " + percent(b.max));
    } else {
        row("hole fill", "n/a", htmlEscape(s.holeFillNote));
    }
    if (s.tiltAvailable) {
        row("bulk tilt, 50-70&deg;", percent(s.tilt50to70), std::to_string(s.tilt.total) + " bulk pellets");
        row("bulk tilt histogram", "", "degrees: % of pellets &mdash; " + tiltBins(s.tilt));
    }
    if (r.poseBed.available) {
        const PoseBedStats& p = r.poseBed;
        const double solid = p.claimedVoxels > 0 ? double(p.claimedVoxels) : 1.0;
        row("voxels claimed by two pellets", std::to_string(p.sharedVoxels),
            fixed(100.0 * double(p.sharedVoxels) / solid, 3) + " % of the solid; counted once");
        row("pellet voxels in walls, base or tubes", std::to_string(p.containerVoxels),
            fixed(100.0 * double(p.containerVoxels) / solid, 3) + " % of the solid; never solid");
    }
    return o;
}

} // namespace vdbpack::detail
