/// @file analysis/ReportView.h
/// @brief The interactive 3-D view of report.html: the pellets drawn from their shapes at
/// their poses with three.js (one instanced mesh per pellet kind), the column and tubes
/// as a transparent shell, orbit, zoom and pan, colours by kind, tilt, height or ring
/// voidage, a clipping plane with the cut faces filled, and a click for one pellet's data.
/// three.js (Debian's libjs-three, r111) and the view's own script (src/analysis/view/
/// BedView.js) are compiled into the library; the page needs no network. Private.
#pragma once

#include <vdbpack/analysis/Voidage.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vdbpack::detail {

/// The pellet colours of the view by kind (kind n has colour n modulo their number),
/// 0xRRGGBB; tools/check-report-view.py looks for the first on the screenshot.
extern const uint32_t VIEW_KIND_COLOURS[8];

/// The data of the view: the meta block (JSON) and the binary block (little-endian
/// arrays, deflated) it describes.
struct ViewData {
    std::string metaJson;        ///< kinds, column, ring voidages, the sections of the block
    std::vector<uint8_t> block;  ///< ids, kinds, positions, quaternions, touching pairs, mesh arrays
    std::string note;            ///< why there is no view ("" when there is one)
};

/// The view's data for @a result (result.view: poses and kinds; the column, H and the
/// radial profile for the colours; the touching pairs for the click). Mesh kinds of more
/// than @a maxMeshTriangles triangles are decimated by vertex clustering.
ViewData makeViewData(const VoidageResult& result, size_t maxMeshTriangles = 20000);

/// @return the "3-D view" section of report.html: the controls, the canvas, the fallback
///         text for browsers without WebGL, and the inline scripts (three.js deflated and
///         base64-encoded, the data, the view's script); a short paragraph with the
///         reason when @a result has no view
std::string viewSectionHtml(const VoidageResult& result);

/// @return @a bytes compressed by zlib (RFC 1950, what the browser's
///         DecompressionStream("deflate") reads)
std::vector<uint8_t> deflateBytes(const std::string& bytes);

/// @return three.js r111 and its OrbitControls, as compiled in (generated source)
const std::string& threeJsSource();
/// @return the view's script src/analysis/view/BedView.js, as compiled in
const std::string& bedViewJsSource();

} // namespace vdbpack::detail
