/// @file tests/shape/MeshTestUtil.h
/// @brief Closed meshes built in code for the mesh tests (box, box with fan faces,
/// octahedron, UV sphere, torus), a scratch folder and random rotations.
#pragma once

#include <vdbpack/Types.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>

namespace vdbpack::test {

/// The faces of a box whose corner k is (bit 0: x, bit 1: y, bit 2: z of hi, else lo), as
/// quads counter-clockwise seen from outside.
constexpr uint32_t BOX_QUADS[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

/// @return a mesh holding the eight corners of the box [lo, hi] (numbered as BOX_QUADS
///         numbers them) and no triangles yet
inline TriangleMesh boxCorners(const Vec3d& lo, const Vec3d& hi)
{
    TriangleMesh m;
    for (int k = 0; k < 8; ++k)
        m.points.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    return m;
}

/// Box [lo, hi], outward oriented, two triangles per face (diagonal from corner 0 of
/// the face's quad).
inline TriangleMesh boxMesh(const Vec3d& lo, const Vec3d& hi)
{
    TriangleMesh m = boxCorners(lo, hi);
    for (const auto& q : BOX_QUADS) {
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
    }
    return m;
}

/// The same box with a vertex at the centre of every face and four triangles around it
/// (so that six triangles meet at each corner and four at each face centre).
inline TriangleMesh fanBoxMesh(const Vec3d& lo, const Vec3d& hi)
{
    TriangleMesh m = boxCorners(lo, hi);
    for (const auto& q : BOX_QUADS) {
        const uint32_t c = uint32_t(m.points.size());
        m.points.push_back(0.25 * (m.points[q[0]] + m.points[q[1]] + m.points[q[2]] + m.points[q[3]]));
        for (int e = 0; e < 4; ++e) m.triangles.push_back({q[e], q[(e + 1) % 4], c});
    }
    return m;
}

/// The octahedron |x| + |y| + |z| <= r, outward oriented.
inline TriangleMesh octahedronMesh(double r)
{
    TriangleMesh m;
    m.points = {Vec3d(r, 0, 0), Vec3d(-r, 0, 0), Vec3d(0, r, 0), Vec3d(0, -r, 0), Vec3d(0, 0, r), Vec3d(0, 0, -r)};
    for (uint32_t sx = 0; sx < 2; ++sx)
        for (uint32_t sy = 0; sy < 2; ++sy)
            for (uint32_t sz = 0; sz < 2; ++sz) {
                const uint32_t a = sx, b = 2 + sy, c = 4 + sz;
                // Counter-clockwise seen from outside when the octant's sign parity is even.
                if ((sx + sy + sz) % 2 == 0) m.triangles.push_back({a, b, c});
                else m.triangles.push_back({a, c, b});
            }
    return m;
}

/// A UV sphere of radius r about the origin, vertices on the sphere: nu segments around
/// z, nv bands from pole to pole (fans at the poles), 2 nu (nv - 1) triangles, outward
/// oriented. With @a seamTwice the seam column is written twice, as a generator that
/// computes every column from its angle does: the column at 2 pi has its own vertices,
/// @a seamShift mm (along y) plus sin(2 pi) r sin(th), a rounding error, from the one at 0.
inline TriangleMesh uvSphereMesh(double r, int nu, int nv, bool seamTwice = false, double seamShift = 0.0)
{
    TriangleMesh m;
    const int columns = seamTwice ? nu + 1 : nu;
    m.points.emplace_back(0, 0, -r);
    for (int j = 1; j < nv; ++j) {
        const double th = M_PI * j / nv;
        for (int i = 0; i < columns; ++i) {
            const double ph = 2 * M_PI * i / nu;
            m.points.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph) + (i == nu ? seamShift : 0.0),
                                  -r * std::cos(th));
        }
    }
    m.points.emplace_back(0, 0, r);
    auto id = [&](int j, int i) { return uint32_t(1 + (j - 1) * columns + (seamTwice ? i : i % nu)); };
    const uint32_t top = uint32_t(m.points.size() - 1);
    for (int i = 0; i < nu; ++i) m.triangles.push_back({0, id(1, i + 1), id(1, i)});
    for (int j = 1; j < nv - 1; ++j)
        for (int i = 0; i < nu; ++i) {
            m.triangles.push_back({id(j, i), id(j, i + 1), id(j + 1, i + 1)});
            m.triangles.push_back({id(j, i), id(j + 1, i + 1), id(j + 1, i)});
        }
    for (int i = 0; i < nu; ++i) m.triangles.push_back({top, id(nv - 1, i), id(nv - 1, i + 1)});
    return m;
}

/// A torus about the z axis: major radius R, minor radius r, nu segments around the
/// axis and nv around the tube, 2 nu nv triangles, outward oriented.
inline TriangleMesh torusMesh(double R, double r, int nu, int nv)
{
    TriangleMesh m;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
            m.points.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                  r * std::sin(v));
        }
    auto at = [&](int i, int j) { return uint32_t((i % nu) * nv + (j % nv)); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

/// A uniformly random rotation (a normalised 4-vector of Gaussians).
inline Quatd randomRotation(std::mt19937& rng)
{
    std::normal_distribution<double> g(0.0, 1.0);
    Quatd q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    return q;
}

/// A scratch folder for the files a test writes, removed with the object.
class ScratchDir {
public:
    explicit ScratchDir(const std::string& tag)
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        mPath = std::filesystem::temp_directory_path() /
                ("vdbpack-" + tag + "-" + std::string(info ? info->name() : "x") + "-" +
                 std::to_string(std::random_device{}()));
        std::filesystem::create_directories(mPath);
    }
    ~ScratchDir()
    {
        std::error_code ec;
        std::filesystem::remove_all(mPath, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    std::string file(const std::string& name) const { return (mPath / name).string(); }

private:
    std::filesystem::path mPath;
};

} // namespace vdbpack::test
