/// @file analysis/GridMeasure.cpp
/// @brief measureSolidGrid(): a grid as a SolidSource through the engine and the
/// structure figures, then the pictures (two sections and the 3-D view).
#include <vdbpack/analysis/GridMeasure.h>

#include "analysis/GridSource.h"
#include "analysis/Images.h"

#include <vdbpack/Error.h>

#include <chrono>

namespace vdbpack {

namespace {

using namespace detail;


template <typename GridT, typename ClassifierT>
VoidageResult measureGrid(const openvdb::GridBase::Ptr& base, const GridMeasureInput& in)
{
    const BedGeometry& g = in.geometry;
    auto grid = openvdb::gridPtrCast<GridT>(base);
    if (!grid) throw AnalysisError(in.what + ": grid \"" + base->getName() + "\" has an unexpected type " + base->valueType());
    GridSource<GridT, ClassifierT> source(*grid);
    VoidageResult res;
    try {
        res = measure(source, g, in.params, in.poses, in.orientationBins);
        structureFigures(res, in.poses, in.kinds, [&source](int32_t i, int32_t j, int32_t k) {
            return source.labelAt(openvdb::Coord(i, j, k));
        });
    } catch (const AnalysisError& e) {
        throw AnalysisError(in.what + ": " + e.what());
    }
    if (!in.images) return res;

    // Pictures: two sections and the 3-D view.
    const auto start = std::chrono::steady_clock::now();
    BedPicture pic;
    pic.geometry = g;
    pic.packingHeight = res.packingHeight;
    int32_t kMin, kMax;
    source.kRange(kMin, kMax);
    pic.solidTop = kMax >= kMin ? (kMax + g.centreOffset.z() + 0.5) * g.voxelSize : 0.0;
    pic.hasIds = ClassifierT::IDS;
    pic.label = [&source](const openvdb::Coord& c) { return source.labelAt(c); };
    if (in.container) {
        const openvdb::BoolTree& tree = in.container->tree();
        pic.obstacle = [&tree](const openvdb::Coord& c) { return tree.isValueOn(c); };
    }
    const double zMid = 0.5 * res.packingHeight;
    res.images.push_back({"section-horizontal.png",
                          "Horizontal section at z = " + formatNumber(zMid, 4) + " mm (H/2), seen from above",
                          encodePng(horizontalSection(pic, zMid))});
    res.images.push_back({"section-vertical.png",
                          "Vertical section through the axis (plane y = 0); dashed red line: H = " +
                              formatNumber(res.packingHeight, 4) + " mm",
                          encodePng(verticalSection(pic))});
    int f = 1;
    while (f < 8 && 2 * g.innerRadius / (2 * f * g.voxelSize) >= 120) f *= 2; // about 128 voxels across
    openvdb::MaskGrid::Ptr mask = source.coarseMask(f);
    auto xf = openvdb::math::Transform::createLinearTransform(f * g.voxelSize);
    xf->postTranslate(openvdb::Vec3d((0.5 * (f - 1) + g.centreOffset.x()) * g.voxelSize,
                                     (0.5 * (f - 1) + g.centreOffset.y()) * g.voxelSize,
                                     (0.5 * (f - 1) + g.centreOffset.z()) * g.voxelSize));
    mask->setTransform(xf);
    res.images.push_back({"bed-3d.png",
                          "3-D view (OpenVDB level-set ray tracing at " + formatNumber(f * g.voxelSize, 3) +
                              " mm voxels; front half of the wall removed)",
                          encodePng(renderBed(pic, *mask, 720, 540))});

    // The interactive view of the report draws the pellets from their shapes at their poses.
    if (!in.poses || in.poses->empty())
        res.view.note = "no pellet poses (pellets.csv or a pose table): the 3-D view needs them";
    else if (!in.kinds || in.kinds->empty())
        res.view.note = "no pellet shapes (the bed file): the 3-D view needs them";
    else {
        res.view.pellets = *in.poses;
        res.view.kinds = *in.kinds;
    }
    res.imageSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
}

} // namespace

VoidageResult measureSolidGrid(const openvdb::GridBase::Ptr& grid, const std::string& type, const GridMeasureInput& in)
{
    if (type == "int32") return measureGrid<openvdb::Int32Grid, IdClassifier>(grid, in);
    if (type == "float") return measureGrid<openvdb::FloatGrid, DensityClassifier<float>>(grid, in);
    if (type == "double") return measureGrid<openvdb::DoubleGrid, DensityClassifier<double>>(grid, in);
    if (type == "bool") return measureGrid<openvdb::BoolGrid, BoolClassifier>(grid, in);
    if (type == "mask") return measureGrid<openvdb::MaskGrid, BoolClassifier>(grid, in);
    throw AnalysisError(in.what + ": grid \"" + grid->getName() + "\" has type " + type +
                        "; the solid must be an int32, float, double, bool or mask grid");
}

} // namespace vdbpack
