/// @file container/MeshVessel.cpp
#include <vdbpack/container/Container.h>

#include <vdbpack/shape/MeshLevelSet.h>

#include <vdbpack/Error.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vdbpack {

namespace {

/// Default level-set resolution: samples across the smallest extent of the vessel ...
constexpr double DEFAULT_SAMPLES_ACROSS = 256.0;
/// ... but no finer than this many samples along the largest extent.
constexpr double DEFAULT_MAX_SAMPLES_ALONG = 2048.0;
/// Narrow-band half widths of the vessel level set, in voxels (only the sign is used
/// far from the wall).
constexpr double BAND = 3.0;
/// Slices are sampled at level-set voxel / SLICE_REFINE ...
constexpr double SLICE_REFINE = 2.0;
/// ... with at most this many cells across the footprint.
constexpr double SLICE_MAX_CELLS = 1024.0;
/// Directions probed for innerRadius().
constexpr int RADIUS_RAYS = 1440;

/// Area and perimeter of the region {f < 0} of a 2-D sampled field.
struct SliceMeasure {
    double area = 0, perimeter = 0;
};

} // namespace

struct MeshVessel::Impl {
    std::string path;
    size_t triangleCount = 0;
    double wall = 0, height = 0, sampleSize = 0, volume = 0, innerRadius = 0;
    Bounds meshBox;  // of the placed mesh: min z = 0, xy centre on the axis
    std::unique_ptr<detail::MeshLevelSet> levelSet;

    bool inMeshBox(const Vec3d& p) const
    {
        return p.x() >= meshBox.min.x() && p.x() <= meshBox.max.x() &&
               p.y() >= meshBox.min.y() && p.y() <= meshBox.max.y() && p.z() >= 0.0 &&
               p.z() <= height;
    }
    bool interior(const Vec3d& p) const { return inMeshBox(p) && levelSet->sdf(p) < 0.0; }

    SliceMeasure slice(double z) const;
    double radiusAtMidHeight() const;
};

SliceMeasure MeshVessel::Impl::slice(double z) const
{
    SliceMeasure out;
    if (!(z > 0.0 && z < height)) return out;

    // Nodes of a square lattice one cell beyond the footprint: the outer ring is outside.
    const Vec3d size = meshBox.max - meshBox.min;
    const double d = std::max(sampleSize / SLICE_REFINE,
                              std::max(size.x(), size.y()) / SLICE_MAX_CELLS);
    const int nx = int(std::ceil(size.x() / d)) + 3, ny = int(std::ceil(size.y() / d)) + 3;
    const double x0 = meshBox.min.x() - d, y0 = meshBox.min.y() - d;
    detail::MeshLevelSet::Sampler sdf(*levelSet);
    std::vector<double> f(size_t(nx) * size_t(ny));
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            f[size_t(i) * ny + j] = sdf(Vec3d(x0 + i * d, y0 + j * d, z));
    auto at = [&](int i, int j) { return f[size_t(i) * ny + j]; };

    // Marching squares with linear interpolation along cell edges (units: cells).
    double area = 0, perimeter = 0;
    static const int CI[4] = {0, 1, 1, 0}, CJ[4] = {0, 0, 1, 1};  // corners, CCW
    for (int i = 0; i + 1 < nx; ++i) {
        for (int j = 0; j + 1 < ny; ++j) {
            double v[4];
            int mask = 0;
            for (int c = 0; c < 4; ++c) {
                v[c] = at(i + CI[c], j + CJ[c]);
                if (v[c] < 0) mask |= 1 << c;
            }
            if (mask == 0) continue;
            if (mask == 15) {
                area += 1.0;
                continue;
            }
            // Walk the cell boundary: inside corners and edge crossings, in order.
            double px[8], py[8];
            int np = 0;
            double cx[4], cy[4];  // crossing on edge c (from corner c to corner c + 1)
            bool crossed[4] = {false, false, false, false};
            for (int c = 0; c < 4; ++c) {
                const int e = (c + 1) % 4;
                if (mask & (1 << c)) {
                    px[np] = CI[c];
                    py[np++] = CJ[c];
                }
                if (bool(mask & (1 << c)) != bool(mask & (1 << e))) {
                    const double t = v[c] / (v[c] - v[e]);
                    cx[c] = CI[c] + t * (CI[e] - CI[c]);
                    cy[c] = CJ[c] + t * (CJ[e] - CJ[c]);
                    crossed[c] = true;
                    px[np] = cx[c];
                    py[np++] = cy[c];
                }
            }
            auto seg = [&](int a, int b) { return std::hypot(cx[a] - cx[b], cy[a] - cy[b]); };
            if (mask == 5 || mask == 10) {
                // Saddle: the centre value decides whether the inside corners connect.
                const bool centreInside = (v[0] + v[1] + v[2] + v[3]) < 0;
                auto corner = [&](int c) {  // triangle cut off at corner c
                    const int prev = (c + 3) % 4;
                    const double a = std::hypot(cx[c] - CI[c], cy[c] - CJ[c]);
                    const double b = std::hypot(cx[prev] - CI[c], cy[prev] - CJ[c]);
                    return 0.5 * a * b;
                };
                const int in0 = mask == 5 ? 0 : 1, out0 = mask == 5 ? 1 : 0;
                if (centreInside) {
                    area += 1.0 - corner(out0) - corner(out0 + 2);
                    perimeter += seg(out0, (out0 + 3) % 4) + seg(out0 + 2, (out0 + 5) % 4);
                } else {
                    area += corner(in0) + corner(in0 + 2);
                    perimeter += seg(in0, (in0 + 3) % 4) + seg(in0 + 2, (in0 + 5) % 4);
                }
                continue;
            }
            double a2 = 0;
            for (int p = 0; p < np; ++p) {
                const int q = (p + 1) % np;
                a2 += px[p] * py[q] - px[q] * py[p];
            }
            area += 0.5 * std::abs(a2);
            int ends[2], ne = 0;
            for (int c = 0; c < 4 && ne < 2; ++c)
                if (crossed[c]) ends[ne++] = c;
            if (ne == 2) perimeter += seg(ends[0], ends[1]);
        }
    }
    out.area = area * d * d;
    out.perimeter = perimeter * d;
    return out;
}

double MeshVessel::Impl::radiusAtMidHeight() const
{
    // Sphere tracing outwards from the axis in many directions, then bisection.
    detail::MeshLevelSet::Sampler sdf(*levelSet);
    const double z = 0.5 * height;
    if (!inMeshBox(Vec3d(0, 0, z)) || sdf(Vec3d(0, 0, z)) >= 0) return 0.0;
    const double slope = levelSet->lipschitz().head<2>().maxCoeff() * std::sqrt(2.0);
    const double minStep = 0.05 * sampleSize, rMax = (meshBox.max - meshBox.min).norm();
    double best = rMax;
    for (int a = 0; a < RADIUS_RAYS; ++a) {
        const double ang = 2.0 * M_PI * a / RADIUS_RAYS;
        const Vec3d u(std::cos(ang), std::sin(ang), 0.0);
        auto inside = [&](double r, double& v) {
            const Vec3d p = Vec3d(0, 0, z) + r * u;
            v = sdf(p);
            return inMeshBox(p) && v < 0;
        };
        // [lo, lo + |v| / slope) is certainly inside; beyond, probe at least minStep on.
        double lo = 0, hi = 0, v = 0;
        inside(0.0, v);
        bool beyondBest = false;  // this ray cannot give a smaller radius
        while (true) {
            const double certain = std::abs(v) / slope;
            if (lo + certain >= best) {
                beyondBest = true;
                break;
            }
            hi = std::min(lo + std::max(certain, minStep), best);
            if (!inside(hi, v)) break;  // the wall lies in (lo, hi]
            if (hi >= best) {
                beyondBest = true;
                break;
            }
            lo = hi;
        }
        if (beyondBest) continue;
        for (int it = 0; it < 60 && hi - lo > 1e-6 * sampleSize; ++it) {
            const double mid = 0.5 * (lo + hi);
            double vm;
            (inside(mid, vm) ? lo : hi) = mid;
        }
        best = std::min(best, lo);
    }
    return best;
}

MeshVessel::MeshVessel(const std::string& path, double unitScale, double wallThickness,
                       double sampleSize)
    : mImpl(std::make_unique<Impl>())
{
    Impl& m = *mImpl;
    m.path = path;
    if (!(wallThickness > 0) || !std::isfinite(wallThickness)) {
        std::ostringstream msg;
        msg << "mesh vessel '" << path << "': wall thickness must be > 0 mm, got "
            << wallThickness;
        throw GeometryError(msg.str());
    }
    m.wall = wallThickness;

    // Read and place: lowest point at z = 0, bounding-box centre on the axis.
    TriangleMesh mesh = loadMesh(path, unitScale);
    m.triangleCount = mesh.triangles.size();
    const Bounds fileBox = mesh.bounds();
    const Vec3d shift(-0.5 * (fileBox.min.x() + fileBox.max.x()),
                      -0.5 * (fileBox.min.y() + fileBox.max.y()), -fileBox.min.z());
    for (Vec3d& p : mesh.points) p += shift;
    m.meshBox = mesh.bounds();
    m.meshBox.min.z() = 0.0;
    m.height = m.meshBox.max.z();
    const MeshProperties props = meshProperties(mesh);
    m.volume = props.volume;

    // Level-set resolution.
    const Vec3d size = m.meshBox.max - m.meshBox.min;
    m.sampleSize = sampleSize > 0 ? sampleSize
                                  : std::max(size.minCoeff() / DEFAULT_SAMPLES_ACROSS,
                                             size.maxCoeff() / DEFAULT_MAX_SAMPLES_ALONG);
    const double area = props.area;
    const double estimate =
        detail::MeshLevelSet::estimateBandVoxels(area, m.sampleSize, 2 * BAND);
    if (!std::isfinite(m.sampleSize) || estimate > detail::MeshLevelSet::MAX_VOXELS) {
        std::ostringstream msg;
        msg << "mesh vessel '" << path << "': sample size " << m.sampleSize
            << " mm is too fine for a surface of " << area
            << " mm^2: the level set would need about " << std::llround(estimate / 1e6)
            << " million voxels (at most "
            << std::llround(detail::MeshLevelSet::MAX_VOXELS / 1e6) << " million)";
        throw GeometryError(msg.str());
    }
    m.levelSet = std::make_unique<detail::MeshLevelSet>(mesh, m.sampleSize, BAND, BAND);
    m.innerRadius = m.radiusAtMidHeight();
}

MeshVessel::~MeshVessel() = default;

std::string MeshVessel::describe() const
{
    const Impl& m = *mImpl;
    const Vec3d size = m.meshBox.max - m.meshBox.min;
    std::ostringstream os;
    os << "mesh vessel '" << m.path << "': " << m.triangleCount << " triangles, inside "
       << size.x() << " x " << size.y() << " x " << size.z() << " mm, volume " << m.volume
       << " mm^3, wall " << m.wall << " mm, level set voxel " << m.sampleSize << " mm";
    return os.str();
}

bool MeshVessel::isInterior(const Vec3d& p) const { return mImpl->interior(p); }

bool MeshVessel::isObstacle(const Vec3d& p) const
{
    const Impl& m = *mImpl;
    const bool inBlock = p.z() >= -m.wall && p.z() <= m.height &&
                         p.x() >= m.meshBox.min.x() - m.wall &&
                         p.x() <= m.meshBox.max.x() + m.wall &&
                         p.y() >= m.meshBox.min.y() - m.wall && p.y() <= m.meshBox.max.y() + m.wall;
    return inBlock && !m.interior(p);
}

void MeshVessel::obstacleRuns(double x, double y, double z0, double dz, int n,
                              std::vector<Span>& runs) const
{
    if (n <= 0) return;
    if (!std::isfinite(z0) || !(dz > 0.0) || !std::isfinite(dz)) {
        Container::obstacleRuns(x, y, z0, dz, n, runs);  // degenerate line: just sample
        return;
    }
    const Impl& m = *mImpl;
    const Bounds b = bounds();
    if (!(x >= b.min.x() && x <= b.max.x() && y >= b.min.y() && y <= b.max.y())) return;

    // Sample heights exactly as isObstacle() sees them through the default.
    auto zAt = [&](int k) { return z0 + double(k) * dz; };
    // Samples k in [0, n) with lo <= z_k <= hi (z grows with k): [first, last].
    auto range = [&](double lo, double hi, int& first, int& last) {
        const double a = std::ceil((lo - z0) / dz), c = std::floor((hi - z0) / dz);
        first = int(std::clamp(a, 0.0, double(n)));
        last = int(std::clamp(c, -1.0, double(n - 1)));
        while (first > 0 && zAt(first - 1) >= lo) --first;
        while (first < n && zAt(first) < lo) ++first;
        while (last < n - 1 && zAt(last + 1) <= hi) ++last;
        while (last >= 0 && zAt(last) > hi) --last;
    };
    int kb0, kb1;  // the block, -wall <= z <= height
    range(-m.wall, m.height, kb0, kb1);
    if (kb0 > kb1) return;
    const bool overMesh = x >= m.meshBox.min.x() && x <= m.meshBox.max.x() &&
                          y >= m.meshBox.min.y() && y <= m.meshBox.max.y();
    int ki0 = 0, ki1 = -1;  // where the line can be interior, 0 <= z <= height
    if (overMesh) {
        range(0.0, m.height, ki0, ki1);
        ki0 = std::max(ki0, kb0);
        ki1 = std::min(ki1, kb1);
    }
    if (ki0 > ki1) {
        runs.push_back({kb0, kb1});
        return;
    }

    // Obstacle below the interior range, the level set's outside within it, obstacle above.
    const size_t first = runs.size();
    auto append = [&](int a, int c) {
        if (a > c) return;
        if (runs.size() > first && runs.back().z1 == a - 1) runs.back().z1 = c;
        else runs.push_back({a, c});
    };
    append(kb0, ki0 - 1);
    detail::MeshLevelSet::Sampler sdf(*m.levelSet);
    const double slopeDt = m.levelSet->lipschitz().z() * dz;
    for (int k = ki0; k <= ki1;) {
        const double v = sdf(Vec3d(x, y, zAt(k)));
        const int kEnd = k + m.levelSet->sameSignRun(v, slopeDt, ki1 - k);
        if (!(v < 0.0)) append(k, kEnd);
        k = kEnd + 1;
    }
    append(ki1 + 1, kb1);
}

Bounds MeshVessel::bounds() const
{
    const Impl& m = *mImpl;
    Bounds b;
    b.min = Vec3d(m.meshBox.min.x() - m.wall, m.meshBox.min.y() - m.wall, -m.wall);
    b.max = Vec3d(m.meshBox.max.x() + m.wall, m.meshBox.max.y() + m.wall, m.height);
    return b;
}

double MeshVessel::height() const { return mImpl->height; }
double MeshVessel::freeArea(double z) const { return mImpl->slice(z).area; }
double MeshVessel::wettedPerimeter(double z) const { return mImpl->slice(z).perimeter; }
double MeshVessel::innerRadius() const { return mImpl->innerRadius; }

} // namespace vdbpack
