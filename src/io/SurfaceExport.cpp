/// @file io/SurfaceExport.cpp
/// @brief exportSurface(): the steps from a bed's poses to a closed mesh, in order (each in
/// its own file, io/SurfaceExportSteps.h): the pellets' level sets, their contacts, the
/// union, the contacts' treatment, and the mesh of the solid or of the fluid region
/// (docs/cli.md, *export*).
#include <vdbpack/io/SurfaceExport.h>

#include "io/SurfaceExportSteps.h"

#include <vdbpack/Error.h>
#include <vdbpack/Format.h>
#include <vdbpack/io/BedFile.h>
#include <vdbpack/io/PelletsCsv.h>
#include <vdbpack/io/VdbFile.h>

#include <openvdb/tools/LevelSetMeasure.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

namespace vdbpack {

const char* toString(ContactTreatment t)
{
    switch (t) {
    case ContactTreatment::None: return "none";
    case ContactTreatment::Bridges: return "bridges";
    case ContactTreatment::Gaps: return "gaps";
    case ContactTreatment::Shrink: return "shrink";
    }
    return "?";
}

size_t PartMesh::triangleCount() const
{
    size_t n = 0;
    for (const Part& p : parts) n += p.triangles.size();
    return n;
}

namespace {

/// Narrow band of every level set, in voxels each side (widened for shrink and gaps).
constexpr float BASE_BAND = 3.0f;

} // namespace

PartMesh exportSurface(const Bed& bed, const std::vector<PelletRecord>& pellets, const ExportOptions& opt,
                       ExportReport& report)
{
    initOpenVdb();
    report = ExportReport();
    auto clock = std::chrono::steady_clock::now();
    auto stage = [&](const char* name) {
        const auto now = std::chrono::steady_clock::now();
        report.stageSeconds.push_back({name, std::chrono::duration<double>(now - clock).count()});
        clock = now;
    };
    if (pellets.empty()) throw ExportError("the bed has no pellets: nothing to export");

    // Kinds by name, the export voxel and the checks that need it.
    std::map<std::string, const PelletKind*> kinds;
    double minWidth = INFINITY, minDpv = INFINITY;
    for (const PelletKind& k : bed.population.kinds) {
        kinds[k.name] = &k;
        minWidth = std::min(minWidth, k.shape->minWidth());
        minDpv = std::min(minDpv, k.shape->dpv());
    }
    const double h = opt.voxelSize > 0 ? opt.voxelSize : minWidth / 40.0;
    report.voxelSize = h;
    if (minWidth / h < 8.0)
        throw ExportError("--voxel-size " + formatNumber(h, 4) + " mm is too coarse for the smallest pellet (" + formatNumber(minWidth, 4) +
                          " mm across: " + formatNumber(minWidth / h, 4) + " voxels; at least 8 are needed, 40 give a surface within "
                          "about 0.5 % of its volume): use at most " + formatNumber(minWidth / 8.0, 4) + " mm");
    if (!(opt.adaptivity >= 0 && opt.adaptivity <= 1))
        throw ExportError("--adaptivity must lie in [0, 1], got " + formatNumber(opt.adaptivity, 4));
    const double tol = opt.tolerance > 0 ? opt.tolerance : bed.voxelSize;
    const double gap = opt.gap > 0 ? opt.gap : 2 * h;
    const double shrink = opt.shrink > 0 ? opt.shrink : h;
    if (opt.contacts == ContactTreatment::Bridges) {
        if (!(opt.bridgeRatio > 0 && opt.bridgeRatio < 1))
            throw ExportError("--bridge-ratio must lie in (0, 1), got " + formatNumber(opt.bridgeRatio, 4));
        if (opt.bridgeRatio * minDpv < 2 * h)
            throw ExportError("--bridge-ratio " + formatNumber(opt.bridgeRatio, 4) + " gives bridges of " + formatNumber(opt.bridgeRatio * minDpv, 4) +
                              " mm, under 2 export voxels (" + formatNumber(2 * h, 4) + " mm): raise --bridge-ratio or lower --voxel-size");
    }
    const detail::ContainerSdf box = detail::containerSdf(bed);
    if (opt.what == ExportWhat::Fluid && box.kind == detail::ContainerSdf::Other)
        throw ExportError("--what fluid needs a column or a box container, the bed's is a \"" + bed.containerSpec.type +
                          "\": export --what pellets and subtract them from the vessel in the mesher");

    // The band must hold the distances the treatment reads: the gap around a neighbour,
    // the shrink, the contact tolerance.
    float band = BASE_BAND;
    if (opt.contacts == ContactTreatment::Shrink) band += float(shrink / h);
    if (opt.contacts == ContactTreatment::Gaps) band += float(gap / h);
    band = std::max(band, float(tol / h) + 2.0f);

    // 1. Every pellet's level set: its kind's surface made a level set once in the body
    //    frame, then sampled at the world voxels around the pose.
    std::vector<const PelletKind*> kindOf;
    const auto bodies = detail::bodyLevelSets(pellets, kinds, h, band, kindOf);
    stage("body surfaces");
    const std::vector<detail::Posed> posed = detail::posedLevelSets(pellets, kindOf, bodies, h, band);
    for (const detail::Posed& p : posed) report.pelletVolume += p.kind->shape->volume();
    stage("level sets");

    // 2. Contacts: pellet pairs whose surfaces come within the tolerance, and each pellet
    //    against each part of the container.
    const detail::ContactGraph graph = detail::findContacts(posed, box, h, tol, opt, report);
    stage("contacts");

    // 3. The untreated solid: the pellets united.
    std::vector<openvdb::FloatGrid::Ptr> grids;
    for (const detail::Posed& p : posed) grids.push_back(p.ls);
    openvdb::FloatGrid::Ptr solid = detail::unite(grids, h, band);
    report.solidVolumeUntreated = openvdb::tools::levelSetVolume(*solid);
    stage("union");

    // 4. The treatment.
    solid = detail::treatContacts(solid, posed, graph, box, h, band, tol, gap, shrink, opt, report);
    report.solidVolumeTreated = openvdb::tools::levelSetVolume(*solid);
    stage("treatment");

    // 5. What is meshed: the solid, or the fluid region around it.
    PartMesh mesh;
    detail::Soup soup;
    if (opt.what == ExportWhat::Pellets) detail::meshSolid(*solid, h, opt, soup, mesh);
    else detail::meshFluidRegion(*solid, posed, box, h, band, opt, report, soup, mesh);
    stage("mesh");
    detail::finishMesh(soup, mesh, report);
    return mesh;
}

} // namespace vdbpack
