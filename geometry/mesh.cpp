// Joining triangle meshes (the hand, the file's other meshes, a held object, a backdrop).
#include "geometry/mesh.h"

namespace blanch {

void append_mesh(TriangleMesh& a, const TriangleMesh& b) {
    const uint32_t base = uint32_t(a.positions.size());
    const bool uvs = !a.uvs.empty() || !b.uvs.empty();
    if (uvs) a.uvs.resize(a.positions.size(), Vec2(0, 0));
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
    if (uvs) {
        if (b.uvs.empty())
            a.uvs.resize(a.positions.size(), Vec2(0, 0));
        else
            a.uvs.insert(a.uvs.end(), b.uvs.begin(), b.uvs.end());
    }
    for (uint32_t i : b.indices) a.indices.push_back(base + i);
    a.material_ids.insert(a.material_ids.end(), b.material_ids.begin(), b.material_ids.end());
}

}  // namespace blanch
