/// @file tests/analysis/ReportViewTest.cpp
/// @brief The data of report.html's 3-D view (src/analysis/ReportView.cpp): the pellets'
/// ids, kinds and poses, the touching pairs and the mesh arrays read back from the
/// deflated block exactly; the kinds' shapes in the meta block; decimated meshes; the
/// inlined three.js. Drawing it is tools/check-report-view.py's test (ctest report_view).
#include "analysis/AnalysisTestUtil.h"
#include "analysis/ReportView.h"

#include <vdbpack/shape/AnalyticShapes.h>
#include <vdbpack/shape/MeshShape.h>
#include <vdbpack/shape/TriangleMesh.h>

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace vdbpack;
using namespace vdbpack::test;

namespace {

std::vector<uint8_t> inflate(const std::vector<uint8_t>& z, size_t expected)
{
    std::vector<uint8_t> out(expected + 1);
    uLongf size = uLongf(out.size());
    EXPECT_EQ(uncompress(out.data(), &size, z.data(), uLong(z.size())), Z_OK);
    out.resize(size);
    return out;
}

template <typename T>
std::vector<T> section(const std::vector<uint8_t>& block, const nlohmann::json& s)
{
    const size_t offset = s.at("offset").get<size_t>(), count = s.at("count").get<size_t>();
    EXPECT_EQ(offset % 4, 0u);
    EXPECT_LE(offset + 4 * count, block.size());
    std::vector<T> v(count);
    if (count) std::memcpy(v.data(), block.data() + offset, 4 * count);
    return v;
}

/// A bed of three pellets of two kinds (a ring, a sphere), two touching pairs.
VoidageResult threePellets()
{
    VoidageResult r;
    r.geometry = column(20, 0.5, 50, 10);
    r.packingHeight = 30;
    r.radial.resize(4);
    for (int n = 0; n < 4; ++n) {
        r.radial[size_t(n)].rOuter = 20 - 5.0 * n;
        r.radial[size_t(n)].rInner = 15 - 5.0 * n;
        r.radial[size_t(n)].voidage = 0.3 + 0.1 * n;
    }
    r.view.kinds = {{"R", makeRing(10, 8, 4)}, {"S", std::make_shared<Sphere>(6)}};
    const double s = std::sqrt(0.5);
    PelletRecord a{4, "R", "ring", {}}, b{7, "S", "sphere", {}}, c{9, "R", "ring", {}};
    a.pose.com = Vec3d(1, 2, 3);
    b.pose.com = Vec3d(-5, 0.25, 12);
    b.pose.rotation = Quatd(s, s, 0, 0);
    c.pose.com = Vec3d(0, -10, 20.5);
    c.pose.rotation = Quatd(2, 0, 0, 2); // not normalised: the view gets the unit quaternion
    r.view.pellets = {a, b, c};
    r.contacts.available = true;
    r.contacts.touching = {{4, 7}, {7, 9}};
    return r;
}

} // namespace

TEST(ReportView, BlockHoldsThePelletsAndTheirKinds)
{
    const VoidageResult r = threePellets();
    const detail::ViewData d = detail::makeViewData(r);
    ASSERT_EQ(d.note, "");
    const nlohmann::json meta = nlohmann::json::parse(d.metaJson);
    const nlohmann::json& sec = meta.at("sections");
    size_t bytes = 0;
    for (const auto& [name, s] : sec.items()) bytes = std::max(bytes, s.at("offset").get<size_t>() + 4 * s.at("count").get<size_t>());
    const std::vector<uint8_t> block = inflate(d.block, bytes);
    ASSERT_EQ(block.size(), bytes);

    EXPECT_EQ(meta.at("pellets"), 3);
    EXPECT_EQ(section<int32_t>(block, sec.at("id")), (std::vector<int32_t>{4, 7, 9}));
    EXPECT_EQ(section<int32_t>(block, sec.at("kind")), (std::vector<int32_t>{0, 1, 0}));
    const std::vector<float> p = section<float>(block, sec.at("position"));
    EXPECT_EQ(p, (std::vector<float>{1, 2, 3, -5, 0.25f, 12, 0, -10, 20.5f}));
    const std::vector<float> q = section<float>(block, sec.at("quaternion"));
    ASSERT_EQ(q.size(), 12u);
    const float s = float(std::sqrt(0.5));
    const std::vector<float> expected{1, 0, 0, 0, s, s, 0, 0, s, 0, 0, s}; // w, x, y, z
    for (size_t n = 0; n < 12; ++n) EXPECT_NEAR(q[n], expected[n], 1e-7) << n;
    EXPECT_EQ(section<int32_t>(block, sec.at("touching")), (std::vector<int32_t>{4, 7, 7, 9}));

    const nlohmann::json& kinds = meta.at("kinds");
    ASSERT_EQ(kinds.size(), 2u);
    EXPECT_EQ(kinds[0].at("shape"), "prism");
    EXPECT_EQ(kinds[0].at("diameter"), 10.0);
    EXPECT_EQ(kinds[0].at("height"), 8.0);
    ASSERT_EQ(kinds[0].at("holes").size(), 1u);
    EXPECT_EQ(kinds[0].at("holes")[0].at("diameter"), 4.0);
    EXPECT_NEAR(kinds[0].at("volume").get<double>(), M_PI / 4 * (100 - 16) * 8, 1e-9);
    EXPECT_EQ(kinds[1].at("shape"), "sphere");
    EXPECT_EQ(kinds[1].at("colour"), detail::VIEW_KIND_COLOURS[1]);
    EXPECT_EQ(meta.at("column").at("radius"), 20.0);
    EXPECT_EQ(meta.at("packing_height"), 30.0);
    EXPECT_EQ(meta.at("rings").at("width"), 5.0);
    EXPECT_EQ(meta.at("rings").at("voidage").size(), 4u);
    EXPECT_NEAR(meta.at("rings").at("voidage")[3].get<double>(), 0.6, 1e-12);
}

TEST(ReportView, NoViewWithoutPosesOrWithAnUnknownKind)
{
    VoidageResult r = threePellets();
    r.view.pellets[1].kind = "X";
    EXPECT_NE(detail::makeViewData(r).note.find("kind \"X\""), std::string::npos);
    EXPECT_NE(detail::viewSectionHtml(r).find("No interactive view"), std::string::npos);
    r.view.pellets.clear();
    r.view.note = "no pellet poses";
    EXPECT_EQ(detail::makeViewData(r).note, "no pellet poses");
    EXPECT_EQ(detail::viewSectionHtml(r).find("<script"), std::string::npos);
}

TEST(ReportView, LargeMeshesAreDecimated)
{
    AnalysisTempDir dir;
    writeStl(dir.file("c.stl"), makeCylinderMesh(10, 10, 2000), true); // 8000 triangles
    auto mesh = std::make_shared<MeshShape>(dir.file("c.stl"));
    VoidageResult r = threePellets();
    r.view.kinds = {{"M", mesh}};
    for (PelletRecord& p : r.view.pellets) p.kind = "M";
    for (size_t maxTriangles : {size_t(100000), size_t(1000)}) {
        const detail::ViewData d = detail::makeViewData(r, maxTriangles);
        const nlohmann::json meta = nlohmann::json::parse(d.metaJson);
        const nlohmann::json& k = meta.at("kinds")[0];
        const size_t bytes = k.at("indices").at("offset").get<size_t>() + 4 * k.at("indices").at("count").get<size_t>();
        const std::vector<uint8_t> block = inflate(d.block, std::max<size_t>(bytes, 200000));
        TriangleMesh m;
        const std::vector<float> pts = section<float>(block, k.at("points"));
        const std::vector<uint32_t> idx = section<uint32_t>(block, k.at("indices"));
        for (size_t n = 0; n < pts.size(); n += 3) m.points.emplace_back(pts[n], pts[n + 1], pts[n + 2]);
        for (size_t n = 0; n < idx.size(); n += 3) {
            for (int c = 0; c < 3; ++c) ASSERT_LT(idx[n + size_t(c)], m.points.size());
            m.triangles.push_back({idx[n], idx[n + 1], idx[n + 2]});
        }
        EXPECT_EQ(k.at("triangles_full"), 8000);
        EXPECT_EQ(k.at("decimated"), maxTriangles < 8000);
        EXPECT_LE(m.triangles.size(), std::min<size_t>(maxTriangles, 8000));
        // the body frame: the mesh's COM at the origin, the volume nearly kept
        const MeshProperties props = meshProperties(m);
        EXPECT_NEAR(props.volume, mesh->volume(), (maxTriangles < 8000 ? 0.05 : 1e-4) * mesh->volume());
        EXPECT_LT(props.centroid.norm(), 0.05);
    }
}

TEST(ReportView, InlinesThreeJsR111AndItsOrbitControls)
{
    const std::string& three = detail::threeJsSource();
    EXPECT_NE(three.find("REVISION=\"111\""), std::string::npos);
    EXPECT_NE(three.find("OrbitControls"), std::string::npos);
    const std::vector<uint8_t> z = detail::deflateBytes(three);
    const std::vector<uint8_t> back = inflate(z, three.size());
    EXPECT_EQ(std::string(back.begin(), back.end()), three);
    const std::string html = detail::viewSectionHtml(threePellets());
    EXPECT_NE(html.find("id=\"bv-three\""), std::string::npos);
    EXPECT_NE(html.find(detail::bedViewJsSource().substr(0, 200)), std::string::npos);
    EXPECT_NE(html.find("MIT licence"), std::string::npos);
    // nothing inlined ends its script element early
    EXPECT_EQ(detail::bedViewJsSource().find("</script"), std::string::npos);
    // the view's script is the only script that runs; the blocks are not JavaScript
    EXPECT_EQ(std::count(html.begin(), html.end(), '\0'), 0);
}
