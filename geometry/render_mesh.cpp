// Subdivided groups through OpenSubdiv (geometry/subdivision.h), the rest per primitive as the
// file gives it.
#include "geometry/render_mesh.h"

#include <cmath>
#include <set>

namespace blanch {

namespace {

bool is_skinned(const GltfAsset& asset, const GltfPrimitive& prim) {
    return asset.nodes[size_t(prim.node)].skin >= 0 && !prim.weights.empty();
}

bool usable_normals(const std::vector<Vec3>& normals) {
    for (const Vec3& n : normals)
        if (!(std::abs(length(n) - 1.0f) < 1e-2f)) return false;  // glTF asks for unit normals
    return !normals.empty();
}

// One level-0 primitive: its own vertices with its (posed) normals, or, without usable
// normals, three vertices per triangle carrying the triangle's geometric normal.
TriangleMesh as_given(const GltfPrimitive& prim, const PosedPrimitive& posed) {
    TriangleMesh out;
    auto corner = [&](size_t t, int c) {
        int k = posed.mirrored && c > 0 ? 3 - c : c;  // back to counter-clockwise
        return prim.indices[t + size_t(k)];
    };
    const bool has_uv = !prim.uvs.empty();
    if (usable_normals(posed.normals)) {
        out.positions = posed.positions;
        out.normals = posed.normals;
        if (has_uv) out.uvs = prim.uvs;
        for (size_t t = 0; t < prim.indices.size(); t += 3) {
            for (int c = 0; c < 3; ++c) out.indices.push_back(corner(t, c));
            out.material_ids.push_back(prim.material);
        }
        return out;
    }
    for (size_t t = 0; t < prim.indices.size(); t += 3) {
        const Vec3 a = posed.positions[corner(t, 0)], b = posed.positions[corner(t, 1)],
                   c = posed.positions[corner(t, 2)];
        Vec3 n = cross(b - a, c - a);
        const float len = length(n);
        n = len > 0 && std::isfinite(len) ? n / len : Vec3(0, 0, 1);  // zero area: never hit
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = corner(t, k);
            out.indices.push_back(uint32_t(out.positions.size()));
            out.positions.push_back(posed.positions[v]);
            out.normals.push_back(n);
            if (has_uv) out.uvs.push_back(prim.uvs[v]);
        }
        out.material_ids.push_back(prim.material);
    }
    return out;
}

}  // namespace

std::vector<int> primitive_levels(const GltfAsset& asset, const SubdivisionPlan& plan) {
    std::vector<int> levels;
    for (const GltfPrimitive& prim : asset.primitives) {
        int level = is_skinned(asset, prim) ? plan.skinned_level : 0;
        if (auto it = plan.mesh_levels.find(prim.mesh_name);
            !prim.mesh_name.empty() && it != plan.mesh_levels.end())
            level = it->second;
        else if (auto jt = plan.mesh_levels.find(asset.nodes[size_t(prim.node)].name);
                 jt != plan.mesh_levels.end() && !jt->first.empty())
            level = jt->second;
        levels.push_back(level);
    }
    return levels;
}

std::vector<std::string> mesh_names(const GltfAsset& asset) {
    std::set<std::string> names;
    for (const GltfPrimitive& prim : asset.primitives) {
        if (!prim.mesh_name.empty()) names.insert(prim.mesh_name);
        const std::string& node = asset.nodes[size_t(prim.node)].name;
        if (!node.empty()) names.insert(node);
    }
    return {names.begin(), names.end()};
}

TriangleMesh render_mesh(const GltfAsset& asset, const Pose& pose, const SubdivisionPlan& plan) {
    const std::vector<int> levels = primitive_levels(asset, plan);
    std::vector<char> with_normals(levels.size());
    for (size_t i = 0; i < levels.size(); ++i) with_normals[i] = levels[i] == 0;
    const std::vector<PosedPrimitive> posed = pose_primitives(asset, pose, with_normals);
    TriangleMesh out;
    for (int level : std::set<int>(levels.begin(), levels.end())) {
        if (level == 0) continue;
        std::vector<size_t> group;
        for (size_t i = 0; i < levels.size(); ++i)
            if (levels[i] == level) group.push_back(i);
        append_mesh(out, refine_mesh(control_mesh(asset, posed, group), plan.scheme, level));
    }
    for (size_t i = 0; i < levels.size(); ++i)
        if (levels[i] == 0) append_mesh(out, as_given(asset.primitives[i], posed[i]));
    return out;
}

}  // namespace blanch
