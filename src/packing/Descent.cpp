/// @file packing/Descent.cpp
/// @brief The descent move: gravity projected onto the motions the contacts allow.
#include "packing/Descent.h"

#include <algorithm>
#include <cmath>

namespace vdbpack::detail {

namespace {

/// A descent slower than this (the sine of about 1 degree of slope) is none: the digitised
/// contact points put that much noise into the normals.
constexpr double HELD = 0.02;
/// Fresh roundings of a descent tried before it counts as blocked.
constexpr int DESCENT_TRIALS = 3;

bool allows(const std::vector<Vec3d>& normals, const Vec3d& v)
{
    for (const Vec3d& n : normals)
        if (n.dot(v) < -1e-9) return false;
    return true;
}

} // namespace

Vec3d descentDirection(const std::vector<Vec3d>& normals)
{
    const Vec3d g(0, 0, -1);
    if (allows(normals, g)) return g;
    // The projection lies on a face of the cone: a plane n . v = 0, an edge where two such
    // planes meet, or its apex (v = 0). Of the candidates the cone holds, the nearest to g.
    Vec3d best = Vec3d::Zero();
    double bestDist = 1.0; // |g - 0|^2
    auto consider = [&](const Vec3d& v) {
        const double dist = (g - v).squaredNorm();
        if (dist < bestDist - 1e-12 && allows(normals, v)) {
            best = v;
            bestDist = dist;
        }
    };
    for (const Vec3d& n : normals) {
        const double gn = g.dot(n);
        if (gn < 0) consider(g - gn * n);
    }
    for (size_t a = 0; a < normals.size(); ++a)
        for (size_t b = a + 1; b < normals.size(); ++b) {
            const Vec3d e = normals[a].cross(normals[b]);
            const double len = e.norm();
            if (len < 1e-6) continue;
            const Vec3d u = e / len;
            consider(g.dot(u) * u);
        }
    return best;
}

void contactNormals(const std::vector<Contact>& contacts, std::vector<Vec3d>& out)
{
    if (contacts.empty()) return;
    // The contact points (voxel offsets from the COM, whole numbers) in a dense grid over
    // their box: each cell holds 1 + the index of its point (0: none), so that a point's
    // 26 neighbours are found at once. One body touching the pellet blocks moves in several
    // directions at the same voxels: a point is kept once.
    thread_local std::vector<Ijk> pts;
    thread_local std::vector<int> grid, parent;
    thread_local std::vector<Vec3d> sums;
    Ijk lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{INT32_MIN, INT32_MIN, INT32_MIN};
    pts.clear();
    for (const Contact& c : contacts) {
        const Ijk p{int32_t(std::lround(c.offset.x())), int32_t(std::lround(c.offset.y())), int32_t(std::lround(c.offset.z()))};
        lo = Ijk{std::min(lo.i, p.i), std::min(lo.j, p.j), std::min(lo.k, p.k)};
        hi = Ijk{std::max(hi.i, p.i), std::max(hi.j, p.j), std::max(hi.k, p.k)};
        pts.push_back(p);
    }
    // One cell of margin on every side, so that every neighbour lies inside.
    const int32_t nx = hi.i - lo.i + 3, ny = hi.j - lo.j + 3, nz = hi.k - lo.k + 3;
    const size_t cells = size_t(nx) * size_t(ny) * size_t(nz);
    if (grid.size() < cells) grid.resize(cells, 0);
    auto cell = [&](const Ijk& p) { return (size_t(p.i - lo.i + 1) * size_t(ny) + size_t(p.j - lo.j + 1)) * size_t(nz) + size_t(p.k - lo.k + 1); };
    size_t kept = 0;
    for (const Ijk& p : pts) {
        int& c = grid[cell(p)];
        if (c == 0) {
            pts[kept] = p;
            c = int(++kept);
        }
    }
    pts.resize(kept);
    // Patches: points that touch (26-neighbours) belong to one contact.
    parent.resize(kept);
    for (size_t n = 0; n < kept; ++n) parent[n] = int(n);
    auto root = [&](int n) {
        while (parent[size_t(n)] != n) n = parent[size_t(n)] = parent[size_t(parent[size_t(n)])];
        return n;
    };
    for (size_t n = 0; n < kept; ++n)
        for (int dx = 0; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    if (dx == 0 && (dy < 0 || (dy == 0 && dz <= 0))) continue; // each pair once
                    const int m = grid[cell(Ijk{pts[n].i + dx, pts[n].j + dy, pts[n].k + dz})];
                    if (m != 0) parent[size_t(root(int(n)))] = root(m - 1);
                }
    for (const Ijk& p : pts) grid[cell(p)] = 0; // the grid is all zeros again for the next call
    // Each patch pushes along the line from its centroid (the contact point) to the COM.
    sums.assign(kept, Vec3d::Zero());
    for (size_t n = 0; n < kept; ++n) sums[size_t(root(int(n)))] += Vec3d(pts[n].i, pts[n].j, pts[n].k);
    for (size_t n = 0; n < kept; ++n) {
        if (root(int(n)) != int(n)) continue;
        const double len = sums[n].norm();
        if (len > 0) out.push_back(-sums[n] / len);
    }
}

bool descend(TurnContext& ctx, const std::vector<Contact>& below, std::vector<Contact>& side)
{
    // The contacts below first: where they hold the pellet, those to the sides can only
    // narrow the motions they allow, so the pellet stays, and it presses against nothing
    // sideways (no contacts to the sides).
    thread_local std::vector<Contact> probe, all;
    thread_local std::vector<Vec3d> normals;
    normals.clear();
    contactNormals(below, normals);
    if (descentDirection(normals).norm() < HELD) return false;
    all = below;
    for (int axis = 0; axis < 2; ++axis)
        for (int sign : {-1, 1}) {
            ctx.contactsOf(axis, sign, probe);
            all.insert(all.end(), probe.begin(), probe.end());
            side.insert(side.end(), probe.begin(), probe.end());
        }
    normals.clear();
    contactNormals(all, normals);
    const Vec3d v = descentDirection(normals);
    if (v.norm() < HELD) return false;
    const Vec3d path = double(ctx.stepVoxels()) * v;
    StepRandom& rng = ctx.random();
    for (int trial = 0; trial < DESCENT_TRIALS; ++trial)
        if (ctx.tryTranslate(Ijk{rng.roundAtRandom(path.x()), rng.roundAtRandom(path.y()), rng.roundAtRandom(path.z())})) return true;
    return false;
}

} // namespace vdbpack::detail
