/// @file shape/MeshShape.cpp
/// @brief Mesh pellets (their solid by crossing parity, shape/MeshCrossings.h), and the
/// level set of shape/MeshLevelSet.h that mesh vessels use.
#include <vdbpack/shape/MeshShape.h>

#include "OpenVdbTool.h"
#include "shape/MeshCrossings.h"
#include <vdbpack/shape/MeshLevelSet.h>
#include "shape/PosedMesh.h"

#include <vdbpack/Error.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace vdbpack {

// ---------------------------------------------------------------------------------------
// detail::MeshLevelSet

namespace detail {

void MeshLevelSet::relax(const std::vector<openvdb::FloatTree::LeafNodeType*>& leaves)
{
    // Jacobi sweeps of |v| <- min(|v|, |v_n| + h) over same-sign axis neighbours n, for
    // voxels more than a voxel from the surface only: the sign never changes and values
    // near the surface (exact closest-triangle distances) are kept. Each leaf is read
    // with a one-voxel halo into a 10^3 block.
    using LeafT = openvdb::FloatTree::LeafNodeType;
    static constexpr int D = int(LeafT::DIM), P = D + 2;
    const float h = float(mVoxelSize);
    const openvdb::FloatTree& tree = mGrid->constTree();
    std::vector<float> next(leaves.size() * LeafT::SIZE);
    for (int sweep = 0; sweep < MAX_RELAX_SWEEPS; ++sweep) {
        const size_t changed = tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, leaves.size()), size_t(0),
            [&](const tbb::blocked_range<size_t>& range, size_t count) {
                Accessor a(tree);
                float block[P * P * P];
                auto at = [](int i, int j, int k) { return (i * int(P) + j) * int(P) + k; };
                for (size_t l = range.begin(); l != range.end(); ++l) {
                    const LeafT& leaf = *leaves[l];
                    const openvdb::Coord o = leaf.origin();
                    for (int i = 0; i < P; ++i)
                        for (int j = 0; j < P; ++j)
                            for (int k = 0; k < P; ++k) {
                                const bool inner = i > 0 && j > 0 && k > 0 && i <= D && j <= D && k <= D;
                                block[at(i, j, k)] =
                                    inner ? leaf.getValue(LeafT::coordToOffset(o.offsetBy(i - 1, j - 1, k - 1)))
                                          : a.getValue(o.offsetBy(i - 1, j - 1, k - 1));
                            }
                    float* out = next.data() + l * LeafT::SIZE;
                    for (int i = 1; i <= D; ++i)
                        for (int j = 1; j <= D; ++j)
                            for (int k = 1; k <= D; ++k) {
                                const int c = at(i, j, k);
                                const float v = block[c];
                                float m = std::abs(v);
                                if (m > h) {
                                    for (int step : {P * P, -P * P, P, -P, 1, -1}) {
                                        const float w = block[c + step];
                                        if ((w < 0) == (v < 0)) m = std::min(m, std::abs(w) + h);
                                    }
                                }
                                const float r = v < 0 ? -m : m;
                                out[((i - 1) * D + (j - 1)) * D + (k - 1)] = r;
                                count += r != v;
                            }
                }
                return count;
            },
            [](size_t x, size_t y) { return x + y; });
        if (changed == 0) break;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size()),
                          [&](const tbb::blocked_range<size_t>& range) {
                              for (size_t l = range.begin(); l != range.end(); ++l) {
                                  const float* in = next.data() + l * LeafT::SIZE;
                                  for (openvdb::Index n = 0; n < LeafT::SIZE; ++n)
                                      leaves[l]->setValueOnly(n, in[n]);
                              }
                          });
    }
}

void MeshLevelSet::makeDense(size_t maxDense)
{
    const openvdb::FloatTree& tree = mGrid->constTree();
    openvdb::CoordBBox box;
    if (maxDense == 0 || !tree.evalLeafBoundingBox(box)) return;
    box.expand(1);
    const openvdb::Coord dim = box.dim();
    const size_t count = size_t(dim.x()) * size_t(dim.y()) * size_t(dim.z());
    if (count > maxDense) return;

    // The copy is exact only if every tile outside the box holds the background.
    const float background = tree.background();
    auto it = tree.cbeginValueAll();
    it.setMaxDepth(it.getLeafDepth() - 1);  // tiles only, no leaf voxels
    for (; it; ++it) {
        openvdb::CoordBBox tile;
        it.getBoundingBox(tile);
        if (!box.isInside(tile) && *it != background) return;
    }

    mDense.resize(count);
    mDenseMin = box.min();
    mDenseDim = dim;
    mOutside = double(background);
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, dim.x()), [&](const tbb::blocked_range<int32_t>& r) {
        Accessor a(tree);
        for (int32_t i = r.begin(); i != r.end(); ++i)
            for (int32_t j = 0; j < dim.y(); ++j)
                for (int32_t k = 0; k < dim.z(); ++k)
                    mDense[(size_t(i) * size_t(dim.y()) + size_t(j)) * size_t(dim.z()) + size_t(k)] =
                        a.getValue(box.min().offsetBy(i, j, k));
    });
}

MeshLevelSet::MeshLevelSet(const TriangleMesh& mesh, double voxelSize, double exteriorBand,
                           double interiorBand, size_t maxDense)
    : mVoxelSize(voxelSize)
{
    const auto start = std::chrono::steady_clock::now();

    // Signed distance field of the mesh (world space = mm, voxel centres at i * h).
    std::vector<openvdb::Vec3s> points;
    points.reserve(mesh.points.size());
    for (const Vec3d& p : mesh.points) points.emplace_back(float(p.x()), float(p.y()), float(p.z()));
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    const std::vector<openvdb::Vec4I> quads;
    const openvdb::math::Transform::Ptr xform =
        openvdb::math::Transform::createLinearTransform(voxelSize);
    mGrid = detail::openVdbTool([&] {
        return openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
            *xform, points, triangles, quads, float(exteriorBand), float(interiorBand));
    });

    using LeafT = openvdb::FloatTree::LeafNodeType;
    std::vector<LeafT*> leaves;
    leaves.reserve(mGrid->tree().leafCount());
    mGrid->tree().getNodes(leaves);
    relax(leaves);

    // Slope bounds: the largest difference of neighbouring values along each axis. The
    // trilinear reconstruction's partial derivative along an axis is a weighted mean of
    // such differences, so these bound it everywhere. Tiles have constant values, so
    // every non-zero difference involves a leaf voxel; look both ways at leaf faces.
    const openvdb::FloatTree& tree = mGrid->constTree();
    const Vec3d maxDiff = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, leaves.size()), Vec3d(Vec3d::Zero()),
        [&](const tbb::blocked_range<size_t>& range, Vec3d acc) {
            Accessor a(tree);
            for (size_t l = range.begin(); l != range.end(); ++l) {
                const LeafT& leaf = *leaves[l];
                for (openvdb::Index n = 0; n < LeafT::SIZE; ++n) {
                    const openvdb::Coord xyz = leaf.offsetToGlobalCoord(n);
                    const openvdb::Coord local = leaf.offsetToLocalCoord(n);
                    const float v = leaf.getValue(n);
                    for (int axis = 0; axis < 3; ++axis) {
                        openvdb::Coord up = xyz;
                        up[axis] += 1;
                        acc[axis] = std::max(acc[axis], double(std::abs(a.getValue(up) - v)));
                        if (local[axis] == 0) {
                            openvdb::Coord down = xyz;
                            down[axis] -= 1;
                            acc[axis] =
                                std::max(acc[axis], double(std::abs(a.getValue(down) - v)));
                        }
                    }
                }
            }
            return acc;
        },
        [](const Vec3d& x, const Vec3d& y) { return Vec3d(x.cwiseMax(y)); });
    // Exact distances give at most 1; never assume less, and allow for rounding.
    mLipschitz = (maxDiff / voxelSize).cwiseMax(Vec3d::Ones()) * (1.0 + 1e-6);

    makeDense(maxDense);

    mBuildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

} // namespace detail

// ---------------------------------------------------------------------------------------
// MeshShape

struct MeshShape::Impl {
    std::string path;
    uint64_t id = 0;  // names the mesh in the thread's pose cache (latticeColumns())
    MeshProperties props;  // body frame
    Vec3d fileCentroid = Vec3d::Zero();
    Eigen::Matrix3d bodyAxes = Eigen::Matrix3d::Identity();  // columns: body x, y, z in the file's frame
    MeshAxes axes = MeshAxes::Principal;
    Vec3d extent = Vec3d::Zero();
    double radius = 0, radius2 = 0, minWidth = 0;
    size_t triangles = 0;  // of the file's mesh (after welding)
    size_t weldedNear = 0;  // vertices loadMesh() welded within its tolerance, not exactly equal
    size_t holesClosed = 0;  // holes loadMesh() closed (close_holes), and the patches' area
    double holePatchArea = 0;
    // Surfaces of the file that crossed each other, remeshed as their union (unionMesh()).
    size_t crossingSurfaces = 0;
    double unionSpacing = 0, fileTriangleVolume = 0;
    std::unique_ptr<detail::BodyMesh> mesh;  // body frame: for the poses (file's or resampled)
    std::unique_ptr<detail::BodyCrossings> body;  // the file's mesh: contains(), insideRuns()
    // Resampling (MeshShape::Resampling): the lattice it was decided for, whether the
    // poses use the resampled mesh, its relative volume error and why not, if not.
    double voxelSize = 0;
    bool resampled = false;
    double volumeError = 0;
    std::string resampleNote;
};

namespace {

/// The resampled mesh of a body-frame mesh, or why there is none (MeshShape::Resampling).
struct Resampled {
    TriangleMesh mesh;
    double volumeError = 0;  // (V_resampled - V_file) / V_file
    std::string note;        // empty when the mesh is used
};

/// The closed mesh of the polygons volumeToMesh made (quads split along a diagonal),
/// welded, checked and turned outwards; throws MeshError when it is not closed.
TriangleMesh polygonMesh(const std::vector<openvdb::Vec3s>& points, const std::vector<openvdb::Vec3I>& triangles,
                         const std::vector<openvdb::Vec4I>& quads, const std::string& name = "the resampled mesh")
{
    TriangleMesh m;
    m.points.reserve(points.size());
    for (const auto& p : points) m.points.emplace_back(double(p.x()), double(p.y()), double(p.z()));
    m.triangles.reserve(triangles.size() + 2 * quads.size());
    for (const auto& t : triangles) m.triangles.push_back({t[0], t[1], t[2]});
    for (const auto& q : quads) {
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
    }
    weldVertices(m);
    validateMesh(m, name);
    return m;
}

/// @a mesh as a narrow-band level set (3 voxels each side) at @a spacing (mm).
openvdb::FloatGrid::Ptr levelSetOf(const TriangleMesh& mesh, double spacing)
{
    using namespace openvdb;
    std::vector<Vec3s> points;
    points.reserve(mesh.points.size());
    for (const Vec3d& p : mesh.points) points.emplace_back(float(p.x()), float(p.y()), float(p.z()));
    std::vector<Vec3I> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    const math::Transform::Ptr xform = math::Transform::createLinearTransform(spacing);
    return detail::openVdbTool(
        [&] { return tools::meshToLevelSet<FloatGrid>(*xform, points, triangles, std::vector<Vec4I>(), 3.0f); });
}

/// The level-set spacing of unionMesh(): 1/400 of the mesh's bounding-box diagonal, and at
/// most a sixth of the lattice voxel @a h (when h > 0).
double unionSpacing(const TriangleMesh& mesh, double h)
{
    const Bounds box = mesh.bounds();
    const double spacing = (box.max - box.min).norm() / 400.0;
    return h > 0 ? std::min(spacing, h / 6.0) : spacing;
}

/// The union of closed surfaces that cross each other: the mesh as a level set at
/// @a spacing (openvdb::tools::meshToLevelSet signs a voxel inside when it is enclosed,
/// so the region inside any of the surfaces is inside), meshed again without adaptivity.
/// @throws MeshError naming @a name when the level set gives no closed surface
TriangleMesh unionMesh(const TriangleMesh& mesh, double spacing, const std::string& name)
{
    using namespace openvdb;
    const FloatGrid::Ptr grid = levelSetOf(mesh, spacing);
    std::vector<Vec3s> op;
    std::vector<Vec3I> ot;
    std::vector<Vec4I> oq;
    detail::openVdbTool([&] { tools::volumeToMesh(*grid, op, ot, oq, 0.0, 0.0); });
    return polygonMesh(op, ot, oq, name + " (the union of its crossing surfaces)");
}

Resampled resample(const TriangleMesh& mesh, const MeshProperties& props, double h)
{
    using namespace openvdb;
    Resampled r;
    const double fine = h / MeshShape::RESAMPLE_FINENESS;
    // The fewest triangles the resampling can give: every leaf node (8^3 fine voxels)
    // of the surface one quad. When the file's mesh has no more than twice as many, it
    // is kept; so is a mesh whose fine grid would be too large.
    const double leaf = 8.0 * fine;
    const double fewest = 2.0 * props.area / (leaf * leaf);
    if (double(mesh.triangles.size()) <= 2.0 * fewest) {
        r.note = "the file's mesh has no more triangles than the lattice resolves";
        return r;
    }
    if (props.area / (fine * fine) > 5e7) {
        r.note = "the fine grid of the resampling would be too large";
        return r;
    }
    try {
        const FloatGrid::Ptr grid = levelSetOf(mesh, fine);

        // The adaptive mesh's polygons are chords of the surface: it is a little smaller
        // than the solid. Move the iso-surface out by the volume it lacks over its area
        // (once), and mesh again.
        std::vector<Vec3s> op;
        std::vector<Vec3I> ot;
        std::vector<Vec4I> oq;
        detail::openVdbTool([&] { tools::volumeToMesh(*grid, op, ot, oq, 0.0, MeshShape::RESAMPLE_ADAPTIVITY); });
        const MeshProperties first = meshProperties(polygonMesh(op, ot, oq));
        const double shift = (props.volume - first.volume) / first.area;
        op.clear(), ot.clear(), oq.clear();
        const double iso = std::abs(shift) < 2.0 * fine ? shift : 0.0;
        detail::openVdbTool([&] { tools::volumeToMesh(*grid, op, ot, oq, iso, MeshShape::RESAMPLE_ADAPTIVITY); });
        r.mesh = polygonMesh(op, ot, oq);
    } catch (const std::exception& e) {  // MeshError, or openvdb's
        r.mesh = {};
        r.note = std::string("the resampling failed: ") + e.what();
        return r;
    }
    r.volumeError = (meshProperties(r.mesh).volume - props.volume) / props.volume;
    if (!(std::abs(r.volumeError) <= MeshShape::RESAMPLE_MAX_VOLUME_ERROR)) {
        std::ostringstream os;
        os << "the resampled mesh's volume is " << std::showpos << std::setprecision(3) << 100.0 * r.volumeError
           << " % off";
        r.note = os.str();
    } else if (2 * r.mesh.triangles.size() > mesh.triangles.size()) {
        r.note = "the resampled mesh has more than half the file's triangles";
    }
    if (!r.note.empty()) r.mesh = {};
    return r;
}

} // namespace

MeshShape::MeshShape(const std::string& path, double unitScale) : MeshShape(path, unitScale, 0.0) {}

MeshShape::MeshShape(const std::string& path, double unitScale, double voxelSize, double closeHoles,
                     MeshAxes axes)
    : mImpl(std::make_unique<Impl>())
{
    static std::atomic<uint64_t> meshes{0};
    Impl& m = *mImpl;
    m.path = path;
    m.id = ++meshes;
    m.axes = axes;

    // Read, check and move the mesh to its body frame (COM at the origin, axes along the
    // principal axes of inertia unless the file's are asked for).
    TriangleMesh mesh = loadMesh(path, unitScale, closeHoles);
    // Shells that cross (merged without a boolean union): the body is their union.
    if (const size_t crossing = checkOneBody(mesh, path); crossing > 0) {
        m.crossingSurfaces = crossing;
        m.fileTriangleVolume = meshProperties(mesh).volume;
        m.unionSpacing = unionSpacing(mesh, voxelSize);
        const size_t welded = mesh.weldedNear, holes = mesh.holesClosed;
        const double patches = mesh.holePatchArea;
        mesh = unionMesh(mesh, m.unionSpacing, path);
        mesh.weldedNear = welded, mesh.holesClosed = holes, mesh.holePatchArea = patches;
    }
    const MeshProperties fileProps = meshProperties(mesh);
    m.fileCentroid = fileProps.centroid;
    if (axes == MeshAxes::Principal) m.bodyAxes = principalAxes(fileProps.covariance);
    const bool turned = !m.bodyAxes.isIdentity(0.0);
    const Eigen::Matrix3d toBody = m.bodyAxes.transpose();
    for (Vec3d& p : mesh.points) {
        p -= m.fileCentroid;
        if (turned) p = toBody * p;
    }
    m.props = meshProperties(mesh);
    m.props.centroid = Vec3d::Zero();  // exact by construction; drop the rounding residue

    // Figures: bounding radius about the COM, widths along the body axes and along the
    // principal axes of inertia.
    double r2 = 0;
    for (const Vec3d& p : mesh.points) r2 = std::max(r2, p.squaredNorm());
    m.radius = std::sqrt(r2);
    m.radius2 = r2;
    const Bounds box = mesh.bounds();
    m.extent = box.max - box.min;
    double width = m.extent.minCoeff();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.props.covariance);
    for (int a = 0; a < 3; ++a) {
        const Vec3d axis = eig.eigenvectors().col(a).normalized();
        double lo = axis.dot(mesh.points.front()), hi = lo;
        for (const Vec3d& p : mesh.points) {
            const double s = axis.dot(p);
            lo = std::min(lo, s);
            hi = std::max(hi, s);
        }
        width = std::min(width, hi - lo);
    }
    m.minWidth = width;

    m.triangles = mesh.triangles.size();
    m.weldedNear = mesh.weldedNear;
    m.holesClosed = mesh.holesClosed;
    m.holePatchArea = mesh.holePatchArea;
    m.body = std::make_unique<detail::BodyCrossings>(mesh.points, mesh.triangles, m.radius);

    // The poses: from the resampled mesh when the lattice is known and it is worth it.
    m.voxelSize = voxelSize > 0 && std::isfinite(voxelSize) ? voxelSize : 0;
    if (m.voxelSize > 0) {
        Resampled r = resample(mesh, m.props, m.voxelSize);
        m.volumeError = r.volumeError;
        m.resampleNote = r.note;
        if (r.note.empty()) {
            m.resampled = true;
            double rr2 = 0;
            for (const Vec3d& p : r.mesh.points) rr2 = std::max(rr2, p.squaredNorm());
            // The resampled surface may lie a little outside the file's: the bounding
            // sphere holds both.
            m.radius2 = std::max(m.radius2, rr2);
            m.radius = std::sqrt(m.radius2);
            m.mesh = std::make_unique<detail::BodyMesh>(std::move(r.mesh.points), std::move(r.mesh.triangles), m.radius);
            return;
        }
    }
    m.mesh = std::make_unique<detail::BodyMesh>(std::move(mesh.points), std::move(mesh.triangles), m.radius);
}

MeshShape::~MeshShape() = default;

std::string MeshShape::describe() const
{
    const Impl& m = *mImpl;
    std::ostringstream os;
    os << "mesh '" << m.path << "': " << m.triangles << " triangles, volume "
       << m.props.volume << " mm^3, surface " << m.props.area << " mm^2, extent "
       << m.extent.x() << " x " << m.extent.y() << " x " << m.extent.z() << " mm";
    if (m.weldedNear > 0)
        os << "; " << m.weldedNear << (m.weldedNear == 1 ? " vertex" : " vertices")
           << " welded to a neighbour within " << WELD_TOLERANCE << " of its size";
    if (const std::string hint = unitHint(); !hint.empty()) os << "; " << hint;
    if (m.crossingSurfaces > 0)
        os << "; " << m.crossingSurfaces << " surfaces crossed each other: the solid is their union, remeshed from "
           << "a level set at " << m.unionSpacing << " mm (" << m.triangles << " triangles; the file's triangles "
           << "enclose " << m.fileTriangleVolume << " mm^3, counting the overlap twice)";
    if (m.holesClosed > 0)
        os << "; " << m.holesClosed << (m.holesClosed == 1 ? " hole" : " holes") << " closed with patches of "
           << m.holePatchArea << " mm^2 (" << 100.0 * m.holePatchArea / m.props.area << " % of the surface)";
    if (m.resampled) {
        os << "; poses from a resampled mesh of " << m.mesh->triangles.size() << " triangles (level set at h/"
           << RESAMPLE_FINENESS << " = " << m.voxelSize / RESAMPLE_FINENESS << " mm, volume error " << std::showpos
           << std::setprecision(2) << 100.0 * m.volumeError << std::noshowpos << " %)";
    } else if (m.voxelSize > 0) {
        os << "; poses from the file's mesh (" << m.resampleNote << ")";
    }
    return os.str();
}

double MeshShape::volume() const { return mImpl->props.volume; }
double MeshShape::surfaceArea() const { return mImpl->props.area; }
double MeshShape::boundingRadius() const { return mImpl->radius; }
double MeshShape::minWidth() const { return mImpl->minWidth; }
const std::string& MeshShape::path() const { return mImpl->path; }
Vec3d MeshShape::fileCentroid() const { return mImpl->fileCentroid; }
Eigen::Matrix3d MeshShape::bodyAxes() const { return mImpl->bodyAxes; }
MeshAxes MeshShape::axes() const { return mImpl->axes; }

Vec3d MeshShape::inertiaPerMass() const
{
    const Eigen::Matrix3d& c = mImpl->props.covariance;
    return Vec3d(c(1, 1) + c(2, 2), c(0, 0) + c(2, 2), c(0, 0) + c(1, 1));
}
size_t MeshShape::triangleCount() const { return mImpl->triangles; }
size_t MeshShape::weldedNearCount() const { return mImpl->weldedNear; }
size_t MeshShape::crossingSurfaces() const { return mImpl->crossingSurfaces; }

std::string MeshShape::unitHint() const
{
    const double size = mImpl->extent.maxCoeff();
    std::ostringstream os;
    if (size < 1.0) {
        os << "the mesh is only " << size << " mm across: if its file is in metres, set unit = \"m\" "
           << "(centimetres \"cm\", inches \"in\")";
    } else if (size > 1000.0) {
        os << "the mesh is " << size << " mm across: if its file is in micrometres, set unit = \"um\"";
    }
    return os.str();
}
size_t MeshShape::holesClosed() const { return mImpl->holesClosed; }
double MeshShape::holePatchArea() const { return mImpl->holePatchArea; }
size_t MeshShape::poseTriangleCount() const { return mImpl->mesh->triangles.size(); }
bool MeshShape::resampled() const { return mImpl->resampled; }
TriangleMesh MeshShape::poseMesh() const
{
    TriangleMesh m;
    m.points = mImpl->mesh->points;
    m.triangles = mImpl->mesh->triangles;
    return m;
}
double MeshShape::resampleVolumeError() const { return mImpl->volumeError; }
const std::string& MeshShape::resampleNote() const { return mImpl->resampleNote; }

bool MeshShape::contains(const Vec3d& p) const
{
    return p.squaredNorm() <= mImpl->radius2 && mImpl->body->inside(p);
}

void MeshShape::insideRuns(const Vec3d& origin, const Vec3d& dir, double t0, double dt, int n,
                           std::vector<Span>& runs) const
{
    const Impl& m = *mImpl;
    if (n <= 0) return;
    auto sample = [&](int k) -> Vec3d { return origin + (t0 + k * dt) * dir; };
    auto append = [&, first = runs.size()](int k) {
        if (runs.size() > first && runs.back().z1 == k - 1) runs.back().z1 = k;
        else runs.push_back({k, k});
    };

    // The samples in a slightly larger sphere than the bounding one: the rest are outside.
    int ka = 0, kb = n - 1;
    const double a = dir.squaredNorm(), b = origin.dot(dir);
    const double c = origin.squaredNorm() - m.radius2 * (1.0 + 1e-9);
    if (dt > 0.0 && std::isfinite(dt) && a > 0.0 && std::isfinite(a)) {
        const double disc = b * b - a * c;
        if (!(disc >= 0)) return;
        const double root = std::sqrt(disc);
        const double ta = (-b - root) / a, tb = (-b + root) / a;
        ka = int(std::clamp(std::floor((ta - t0) / dt) - 1.0, 0.0, double(n)));
        kb = int(std::clamp(std::ceil((tb - t0) / dt) + 1.0, -1.0, double(n - 1)));
    }
    if (!(dir.x() == 0.0 && dir.y() == 0.0 && dir.z() != 0.0) || !(dt > 0.0) || !std::isfinite(dt)) {
        // Any other line: classify every sample.
        for (int k = ka; k <= kb; ++k)
            if (contains(sample(k))) append(k);
        return;
    }

    // A line along body z: its crossings once; a sample is inside when an odd number of
    // them lie at or below it, as contains() decides. The samples move one way along the
    // line, and so does the count.
    thread_local std::vector<double> heights;
    m.body->crossings(origin.x(), origin.y(), heights);
    if (heights.empty()) return;
    const bool up = dir.z() > 0.0;
    size_t atOrBelow = up ? 0 : heights.size();
    for (int k = ka; k <= kb; ++k) {
        const Vec3d p = sample(k);
        if (up) {
            while (atOrBelow < heights.size() && heights[atOrBelow] <= p.z()) ++atOrBelow;
        } else {
            while (atOrBelow > 0 && heights[atOrBelow - 1] > p.z()) --atOrBelow;
        }
        if (atOrBelow % 2 == 1 && p.squaredNorm() <= m.radius2) append(k);
    }
}

std::unique_ptr<LatticeColumns> MeshShape::latticeColumns(const PosedLattice& lattice) const
{
    // The engine asks for a pose twice in a row (remembered blockers, then the trial):
    // keep this thread's last pose, and start it afresh in place when no columns use it.
    const Impl& m = *mImpl;
    thread_local std::shared_ptr<detail::PosedMesh> last;
    if (!last || !last->matches(m.id, lattice)) {
        if (!last || last.use_count() > 1) last = std::make_shared<detail::PosedMesh>();
        last->build(*m.mesh, lattice, m.id);
    }
    return std::make_unique<detail::PosedMeshColumns>(last);
}

} // namespace vdbpack
