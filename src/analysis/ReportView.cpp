/// @file analysis/ReportView.cpp
/// @brief The 3-D view of report.html (ReportView.h): the data block of the pellets and
/// their kinds, and the HTML that carries it with three.js and the view's script.
#include "analysis/ReportView.h"

#include "analysis/Png.h"
#include "analysis/SvgPlot.h"

#include <vdbpack/Error.h>
#include <vdbpack/shape/AnalyticShapes.h>
#include <vdbpack/shape/MeshShape.h>

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <unordered_map>

namespace vdbpack::detail {

const uint32_t VIEW_KIND_COLOURS[8] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728,
                                       0x9467bd, 0x8c564b, 0xe377c2, 0x17becf};

namespace {

/// Little-endian arrays appended to one block, each at a 4-byte boundary.
class Block {
public:
    template <typename T>
    nlohmann::json add(const std::vector<T>& values)
    {
        static_assert(sizeof(T) == 4, "32-bit values only");
        const size_t offset = mBytes.size();
        mBytes.resize(offset + values.size() * 4);
        if (!values.empty()) std::memcpy(mBytes.data() + offset, values.data(), values.size() * 4);
        return {{"offset", offset}, {"count", values.size()}};
    }
    std::string& bytes() { return mBytes; }

private:
    std::string mBytes;
};

/// Vertex clustering: vertices in one cell of edge @a cell (mm) become their mean, and
/// triangles that lose a corner are dropped. Enough for a picture, not for a measurement.
TriangleMesh clusterVertices(const TriangleMesh& m, double cell)
{
    std::map<std::array<int64_t, 3>, uint32_t> cellOf;
    std::vector<uint32_t> newIndex(m.points.size());
    std::vector<Vec3d> sum;
    std::vector<int> count;
    for (size_t v = 0; v < m.points.size(); ++v) {
        const Vec3d& p = m.points[v];
        const std::array<int64_t, 3> key{int64_t(std::floor(p.x() / cell)), int64_t(std::floor(p.y() / cell)),
                                         int64_t(std::floor(p.z() / cell))};
        auto [it, fresh] = cellOf.emplace(key, uint32_t(sum.size()));
        if (fresh) {
            sum.push_back(Vec3d::Zero());
            count.push_back(0);
        }
        newIndex[v] = it->second;
        sum[it->second] += p;
        ++count[it->second];
    }
    TriangleMesh out;
    for (size_t c = 0; c < sum.size(); ++c) out.points.push_back(sum[c] / double(count[c]));
    for (const auto& t : m.triangles) {
        const std::array<uint32_t, 3> n{newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]};
        if (n[0] != n[1] && n[1] != n[2] && n[0] != n[2]) out.triangles.push_back(n);
    }
    return out;
}

/// A mesh of at most @a maxTriangles triangles: the mesh itself, or clustered at growing cells.
TriangleMesh viewMesh(const TriangleMesh& m, size_t maxTriangles, bool& decimated)
{
    decimated = false;
    if (m.triangles.size() <= maxTriangles) return m;
    const Bounds b = m.bounds();
    const double diagonal = (b.max - b.min).norm();
    for (double cell = diagonal / 400; cell < diagonal; cell *= 1.25) {
        TriangleMesh c = clusterVertices(m, cell);
        if (c.triangles.size() <= maxTriangles) {
            decimated = true;
            return c;
        }
    }
    decimated = true;
    return clusterVertices(m, diagonal / 4);
}

/// The shape of one kind for the view's script, which tessellates analytic shapes itself.
nlohmann::json kindJson(const PelletKindShape& k, Block& block, size_t maxTriangles)
{
    nlohmann::json j = {{"name", k.name}, {"volume", k.shape->volume()}, {"describe", k.shape->describe()}};
    const Shape* s = k.shape.get();
    if (const auto* sphere = dynamic_cast<const Sphere*>(s)) {
        j["shape"] = "sphere";
        j["diameter"] = sphere->diameter();
    } else if (const auto* cyl = dynamic_cast<const Cylinder*>(s)) {
        j["shape"] = "prism";
        j["diameter"] = cyl->diameter();
        j["height"] = cyl->height();
        nlohmann::json holes = nlohmann::json::array();
        for (const Cylinder::Hole& h : cyl->holes()) holes.push_back({{"x", h.x}, {"y", h.y}, {"diameter", h.diameter}});
        j["holes"] = holes;
    } else if (const auto* lobed = dynamic_cast<const LobedExtrudate*>(s)) {
        j["shape"] = "lobed";
        j["lobes"] = lobed->lobes();
        j["lobe_diameter"] = lobed->lobeDiameter();
        j["length"] = lobed->length();
        j["centre_radius"] = lobed->centreRadius();
    } else if (const auto* mesh = dynamic_cast<const MeshShape*>(s)) {
        bool decimated = false;
        const TriangleMesh full = mesh->poseMesh();
        const TriangleMesh m = viewMesh(full, maxTriangles, decimated);
        std::vector<float> points;
        points.reserve(m.points.size() * 3);
        for (const Vec3d& p : m.points)
            for (int a = 0; a < 3; ++a) points.push_back(float(p[a]));
        std::vector<uint32_t> indices;
        indices.reserve(m.triangles.size() * 3);
        for (const auto& t : m.triangles) indices.insert(indices.end(), t.begin(), t.end());
        j["shape"] = "mesh";
        j["points"] = block.add(points);
        j["indices"] = block.add(indices);
        j["triangles_full"] = full.triangles.size();
        j["decimated"] = decimated;
    } else {
        throw AnalysisError("the 3-D view cannot draw pellets of shape \"" + s->kind() + "\"");
    }
    return j;
}

std::string scriptJson(const nlohmann::json& j)
{
    std::string s = j.dump();
    // "</" would end the script element early.
    for (size_t p = s.find("</"); p != std::string::npos; p = s.find("</", p + 3)) s.replace(p, 2, "<\\/");
    return s;
}

const char* const VIEW_STYLE = R"(
.bv-bar { font-size: 14px; margin: 6px 0; display: flex; flex-wrap: wrap; gap: 6px 14px; align-items: center; }
.bv-stage { position: relative; width: 100%; height: 640px; border: 1px solid #ccc; background: #f7f7f7; }
.bv-stage canvas { display: block; width: 100%; height: 100%; }
#bv-legend { position: absolute; left: 10px; top: 10px; font-size: 13px; background: rgba(255,255,255,0.85); padding: 6px 8px; border: 1px solid #ddd; }
#bv-legend .sw { display: inline-block; width: 14px; height: 14px; vertical-align: middle; margin-right: 6px; border: 1px solid #999; }
#bv-legend .bar { width: 180px; height: 12px; border: 1px solid #999; }
#bv-info { position: absolute; right: 10px; top: 10px; font-size: 13px; background: rgba(255,255,255,0.92); padding: 6px 8px; border: 1px solid #ddd; max-width: 330px; display: none; }
#bv-info table { font-size: 13px; } #bv-info td, #bv-info th { padding: 1px 5px; }
.bv-msg { color: #8a4b00; background: #fff6e5; border: 1px solid #f0d7a8; padding: 6px 10px; font-size: 14px; }
p.bv-help { font-size: 13px; color: #555; margin: 4px 0; }
)";

} // namespace

std::vector<uint8_t> deflateBytes(const std::string& bytes)
{
    uLongf size = compressBound(uLong(bytes.size()));
    std::vector<uint8_t> out(size);
    if (compress2(out.data(), &size, reinterpret_cast<const Bytef*>(bytes.data()), uLong(bytes.size()), 9) != Z_OK)
        throw IoError("zlib could not compress the data of the 3-D view");
    out.resize(size);
    return out;
}

ViewData makeViewData(const VoidageResult& r, size_t maxMeshTriangles)
{
    ViewData d;
    const auto& v = r.view;
    if (v.pellets.empty() || v.kinds.empty()) {
        d.note = v.note.empty() ? "no pellets to draw" : v.note;
        return d;
    }
    const BedGeometry& g = r.geometry;
    Block block;
    nlohmann::json meta;
    meta["format"] = 1;
    meta["pellets"] = v.pellets.size();

    // The kinds: shapes for the script, mesh arrays in the block.
    nlohmann::json kinds = nlohmann::json::array();
    std::unordered_map<std::string, int32_t> kindIndex;
    for (const PelletKindShape& k : v.kinds) {
        kindIndex.emplace(k.name, int32_t(kinds.size()));
        kinds.push_back(kindJson(k, block, maxMeshTriangles));
        kinds.back()["colour"] = VIEW_KIND_COLOURS[(kinds.size() - 1) % 8];
    }
    meta["kinds"] = kinds;

    // The pellets: id, kind, COM (mm), quaternion body to world (w, x, y, z).
    std::vector<int32_t> ids, kindOf;
    std::vector<float> position, quaternion;
    for (const PelletRecord& p : v.pellets) {
        int32_t k = -1;
        if (auto it = kindIndex.find(p.kind); it != kindIndex.end()) k = it->second;
        else if (p.kind.empty() && v.kinds.size() == 1) k = 0;
        if (k < 0) {
            d.note = "pellet " + std::to_string(p.id) + " is of kind \"" + p.kind + "\", which the bed file does not have";
            return d;
        }
        ids.push_back(p.id);
        kindOf.push_back(k);
        for (int a = 0; a < 3; ++a) position.push_back(float(p.pose.com[a]));
        const Quatd q = p.pose.rotation.normalized();
        for (double c : {q.w(), q.x(), q.y(), q.z()}) quaternion.push_back(float(c));
    }
    nlohmann::json sections;
    sections["id"] = block.add(ids);
    sections["kind"] = block.add(kindOf);
    sections["position"] = block.add(position);
    sections["quaternion"] = block.add(quaternion);
    std::vector<int32_t> touching;
    for (const auto& [a, b] : r.contacts.touching) {
        touching.push_back(a);
        touching.push_back(b);
    }
    sections["touching"] = block.add(touching);
    meta["sections"] = sections;
    meta["contacts"] = r.contacts.available;

    // The column, H and the radial profile (colour by ring voidage).
    nlohmann::json tubes = nlohmann::json::array();
    for (const Tube& t : g.tubes) tubes.push_back({{"x", t.x}, {"y", t.y}, {"diameter", t.diameter}});
    meta["column"] = {{"radius", g.innerRadius}, {"height", g.height}, {"tubes", tubes}};
    meta["packing_height"] = r.packingHeight;
    meta["voxel_size"] = g.voxelSize;
    meta["dpv"] = g.dpv;
    std::vector<double> ringVoidage;
    for (const RadialRing& ring : r.radial) ringVoidage.push_back(ring.voidage);
    meta["rings"] = {{"width", r.radial.empty() ? 0.0 : r.radial[0].rOuter - r.radial[0].rInner},
                     {"voidage", ringVoidage}};
    d.metaJson = scriptJson(meta);
    d.block = deflateBytes(block.bytes());
    return d;
}

const std::string& threeJsDeflatedBase64()
{
    static std::once_flag once;
    static std::string text;
    std::call_once(once, [] { text = base64(deflateBytes(threeJsSource())); });
    return text;
}

std::string viewSectionHtml(const VoidageResult& r)
{
    const ViewData d = makeViewData(r);
    std::string o = "<!-- 3-D view -->\n<h2>3-D view</h2>\n";
    if (!d.note.empty())
        return o + "<p class=\"bv-help\">No interactive view: " + htmlEscape(d.note) +
               ". The pictures below show the bed.</p>\n<!-- end of the 3-D view -->\n";
    o += "<style>";
    o += VIEW_STYLE;
    o += "</style>\n";
    // The controls and the canvas show once the script draws; without it the message does.
    o += R"(<div id="bv-view" style="display: none">
<div class="bv-bar">
<label>colour <select id="bv-colour"><option value="kind">pellet kind</option><option value="tilt">tilt of the axis</option><option value="height">height</option><option value="ring">voidage of its ring</option></select></label>
<label>cut <select id="bv-cut"><option value="none">none</option><option value="horizontal">horizontal (keep below)</option><option value="vertical">vertical (keep y &ge; cut)</option></select></label>
<label><input type="range" id="bv-cut-pos" min="0" max="1000" value="500" disabled> <span id="bv-cut-label"></span></label>
<button id="bv-reset" type="button">reset view</button>
</div>
<div class="bv-stage" id="bv-stage"><div id="bv-legend"></div><div id="bv-info"></div></div>
<p class="bv-help">Drag to turn, wheel to zoom, right-drag or shift-drag to pan; click a pellet for its data. The cut fills the pellets' cut faces with their colours, as the sections do.
Drawn with three.js r111 (MIT licence, <a href="https://threejs.org/">threejs.org</a>), inlined.</p>
</div>
<p class="bv-msg" id="bv-message">The interactive view needs JavaScript and WebGL; the pictures below show the bed.</p>
)";
    o += "<script type=\"application/json\" id=\"bv-meta\">" + d.metaJson + "</script>\n";
    o += "<script type=\"application/octet-stream\" id=\"bv-data\">" + base64(d.block) + "</script>\n";
    o += "<!-- three.js r111 (Debian libjs-three 111) and its OrbitControls, deflated. Copyright 2010-2019 three.js "
         "authors; MIT licence: Permission is hereby granted, free of charge, to any person obtaining a copy of this "
         "software and associated documentation files (the \"Software\"), to deal in the Software without "
         "restriction, including without limitation the rights to use, copy, modify, merge, publish, distribute, "
         "sublicense, and/or sell copies of the Software, and to permit persons to whom the Software is furnished to "
         "do so, subject to the following conditions: The above copyright notice and this permission notice shall be "
         "included in all copies or substantial portions of the Software. THE SOFTWARE IS PROVIDED \"AS IS\", "
         "WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF "
         "MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR "
         "COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, "
         "TORT OR OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN "
         "THE SOFTWARE. -->\n";
    o += "<script type=\"application/octet-stream\" id=\"bv-three\">" + threeJsDeflatedBase64() + "</script>\n";
    o += "<script>\n" + bedViewJsSource() + "\n</script>\n<!-- end of the 3-D view -->\n";
    return o;
}

} // namespace vdbpack::detail
