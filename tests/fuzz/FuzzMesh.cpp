/// @file tests/fuzz/FuzzMesh.cpp
/// @brief libFuzzer harness: mesh files through assimp and our repair and closedness
/// checks (loadMesh(): merge, weld, close holes, validate, orient; then the integral
/// properties of an accepted mesh).
///
/// The input's first byte chooses the file: bits 0-1 the extension (0 .stl, 1 .obj,
/// 2 .ply, 3 .stl), bit 2 whether holes are closed (mesh_close_holes, 1000 mm); the rest
/// is the file. tests/fuzz/corpus/mesh/ holds seeds in that form.
#include "FuzzInput.h"

#include <vdbpack/shape/TriangleMesh.h>

#include <cmath>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    using namespace vdbpack;
    if (size < 1) return 0;
    static const char* const EXTENSIONS[4] = {"stl", "obj", "ply", "stl"};
    const std::string path = fuzz::writeInput(data + 1, size - 1, std::string("mesh.") + EXTENSIONS[data[0] & 3]);
    const double closeHoles = (data[0] & 4) ? 1000.0 : 0.0;
    fuzz::expectOnlyVdbpackErrors("loadMesh", [&] {
        const TriangleMesh mesh = loadMesh(path, 1.0, closeHoles);
        const MeshProperties p = meshProperties(mesh);
        if (!(p.volume > 0) || !std::isfinite(p.volume)) {
            std::fprintf(stderr, "fuzz: loadMesh accepted a mesh of volume %g\n", p.volume);
            std::abort();
        }
    });
    return 0;
}
