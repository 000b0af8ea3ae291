// The renderable triangle mesh: what OpenSubdiv refinement (geometry/subdivision.h) produces and
// what the Embree scene (geometry/embree_scene.h) consumes. World space, metres.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec.h"

namespace blanch {

struct TriangleMesh {
    std::vector<Vec3> positions;    // per vertex
    std::vector<Vec3> normals;      // per vertex, unit, smooth (limit normals where known)
    std::vector<Vec2> uvs;          // per vertex (glTF convention: v down), may be empty
    std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise seen from outside
    std::vector<int> material_ids;  // per triangle, index into the asset's material list

    size_t triangle_count() const { return indices.size() / 3; }
};

/// Appends b's vertices and triangles to a (b's indices shifted past a's vertices); when only
/// one of them has UVs, the other's vertices get (0, 0).
void append_mesh(TriangleMesh& a, const TriangleMesh& b);

}  // namespace blanch
