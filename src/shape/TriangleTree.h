/// @file shape/TriangleTree.h
/// @brief Private: the boxes of a mesh's triangles in a binary tree, to find the
/// triangles near a line without looking at every one (PosedMesh).
///
/// Built once in the mesh's own frame: each leaf holds a few triangles, each node the
/// box of its triangles' boxes, split at the median along the longest axis; a leaf's
/// triangles are tested by their own boxes too. The queries
/// are conservative: every triangle whose box comes within the margin of the line is
/// reported (and some more); the caller decides exactly.
/// Immutable once built; the queries may run on many threads at once.
#pragma once

#include <vdbpack/Types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vdbpack::detail {

class TriangleTree {
public:
    /// @param points     vertices (mm)
    /// @param triangles  vertex indices into @a points
    TriangleTree(const std::vector<Vec3d>& points, const std::vector<std::array<uint32_t, 3>>& triangles);

    /// Call f(t) for every triangle t whose box comes within @a margin (mm) of the segment
    /// of the line o + s u (u a unit vector) with s0 - reach <= s <= s0 + reach.
    template <typename F>
    void nearLine(const Vec3d& o, const Vec3d& u, double s0, double reach, double margin, F&& f) const
    {
        visit([&](const Vec3d& centre, const Vec3d& half) {
            double lo = s0 - reach, hi = s0 + reach;
            for (int i = 0; i < 3; ++i) {
                const double a = centre[i] - half[i] - margin - o[i];
                const double b = centre[i] + half[i] + margin - o[i];
                if (std::abs(u[i]) < 1e-200) {  // parallel to the slab
                    if (a > 0 || b < 0) return false;
                    continue;
                }
                const double t1 = a / u[i], t2 = b / u[i];
                lo = std::max(lo, std::min(t1, t2));
                hi = std::min(hi, std::max(t1, t2));
            }
            return lo <= hi;
        }, f);
    }

private:
    struct Node {
        Vec3d centre, half;    // box (mm)
        uint32_t first = 0;    // inner: first child (the second follows); leaf: first index into mOrder
        uint32_t count = 0;    // leaf: number of triangles; inner: 0
    };
    /// Triangles per leaf at most.
    static constexpr uint32_t LEAF = 4;

    /// Call f(t) for the triangles whose own boxes, and their nodes' boxes, pass @a near.
    template <typename Test, typename F>
    void visit(Test&& near, F&& f) const
    {
        if (mNodes.empty()) return;
        uint32_t stack[64];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& node = mNodes[stack[--top]];
            if (!near(node.centre, node.half)) continue;
            if (node.count > 0) {
                for (uint32_t k = node.first; k < node.first + node.count; ++k)
                    if (near(mCentre[k], mHalf[k])) f(mOrder[k]);
            } else {
                stack[top++] = node.first;
                stack[top++] = node.first + 1;
            }
        }
    }

    std::vector<Node> mNodes;
    std::vector<uint32_t> mOrder;       // triangle indices, leaf by leaf
    std::vector<Vec3d> mCentre, mHalf;  // their boxes, in the same order
};

inline TriangleTree::TriangleTree(const std::vector<Vec3d>& points,
                                  const std::vector<std::array<uint32_t, 3>>& triangles)
{
    const size_t count = triangles.size();
    if (count == 0) return;
    std::vector<Vec3d> lo(count), hi(count), mid(count);
    for (size_t t = 0; t < count; ++t) {
        const Vec3d& a = points[triangles[t][0]];
        const Vec3d& b = points[triangles[t][1]];
        const Vec3d& c = points[triangles[t][2]];
        lo[t] = a.cwiseMin(b).cwiseMin(c);
        hi[t] = a.cwiseMax(b).cwiseMax(c);
        mid[t] = 0.5 * (lo[t] + hi[t]);
    }
    mOrder.resize(count);
    for (size_t t = 0; t < count; ++t) mOrder[t] = uint32_t(t);

    // Split [first, first + n) of mOrder into node `index`, children stored in pairs.
    mNodes.reserve(2 * (count / LEAF + 1));
    mNodes.emplace_back();
    struct Job {
        uint32_t node, first, n;
    };
    std::vector<Job> jobs{{0, 0, uint32_t(count)}};
    while (!jobs.empty()) {
        const Job job = jobs.back();
        jobs.pop_back();
        Vec3d boxLo = lo[mOrder[job.first]], boxHi = hi[mOrder[job.first]];
        Vec3d midLo = mid[mOrder[job.first]], midHi = midLo;
        for (uint32_t k = job.first; k < job.first + job.n; ++k) {
            boxLo = boxLo.cwiseMin(lo[mOrder[k]]);
            boxHi = boxHi.cwiseMax(hi[mOrder[k]]);
            midLo = midLo.cwiseMin(mid[mOrder[k]]);
            midHi = midHi.cwiseMax(mid[mOrder[k]]);
        }
        mNodes[job.node].centre = 0.5 * (boxLo + boxHi);
        mNodes[job.node].half = 0.5 * (boxHi - boxLo);
        if (job.n <= LEAF) {
            mNodes[job.node].first = job.first;
            mNodes[job.node].count = job.n;
            continue;
        }
        int axis = 0;
        (midHi - midLo).maxCoeff(&axis);
        const uint32_t half = job.n / 2;
        std::nth_element(mOrder.begin() + job.first, mOrder.begin() + job.first + half,
                         mOrder.begin() + job.first + job.n,
                         [&](uint32_t x, uint32_t y) { return mid[x][axis] < mid[y][axis]; });
        const uint32_t child = uint32_t(mNodes.size());
        mNodes[job.node].first = child;
        mNodes[job.node].count = 0;
        mNodes.emplace_back();
        mNodes.emplace_back();
        jobs.push_back({child, job.first, half});
        jobs.push_back({child + 1, job.first + half, job.n - half});
    }
    mCentre.resize(count);
    mHalf.resize(count);
    for (size_t k = 0; k < count; ++k) {
        mCentre[k] = mid[mOrder[k]];
        mHalf[k] = 0.5 * (hi[mOrder[k]] - lo[mOrder[k]]);
    }
}

} // namespace vdbpack::detail
