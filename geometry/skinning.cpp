// Linear blend skinning and the posed skeleton; see skinning.h for the hierarchy rules.
#include "geometry/skinning.h"

#include <algorithm>
#include <iterator>
#include <unordered_map>

#include "core/error.h"

namespace blanch {

namespace {

// The joints of all skins with their skeleton hierarchy and rest local transforms.
struct Skeleton {
    std::vector<int> nodes;
    std::vector<std::string> names;
    std::vector<int> parents;     // skeleton parent joint, -1 for a root
    std::vector<Trs> rest_local;  // relative to the parent's frame (see frame_of)
    std::unordered_map<int, int> joint_of_node;
};

// WebXR hand joint names: "wrist", and "<finger>-<part>" with parts in chain order.
constexpr const char* kWebXrParts[] = {"metacarpal", "phalanx-proximal", "phalanx-intermediate",
                                       "phalanx-distal", "tip"};

// The WebXR chain parent of `name` among `names`, -1 for the wrist or an unknown name.
int webxr_parent(const std::string& name, const std::vector<std::string>& names) {
    auto find = [&](const std::string& n) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == n) return int(i);
        return -1;
    };
    for (int part = 0; part < 5; ++part) {
        std::string suffix = std::string("-") + kWebXrParts[part];
        if (name.size() <= suffix.size() ||
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
            continue;
        std::string finger = name.substr(0, name.size() - suffix.size());
        for (int earlier = part - 1; earlier >= 0; --earlier)  // skip parts a hand leaves out
            if (int p = find(finger + "-" + kWebXrParts[earlier]); p >= 0) return p;
        return find("wrist");
    }
    return -1;
}

Skeleton build_skeleton(const GltfAsset& asset) {
    Skeleton s;
    for (const GltfSkin& skin : asset.skins)
        for (int node : skin.joints)
            if (s.joint_of_node.emplace(node, int(s.nodes.size())).second) {
                s.nodes.push_back(node);
                s.names.push_back(asset.nodes[node].name);
            }
    const size_t n = s.nodes.size();
    s.parents.assign(n, -1);
    bool flat = n > 1;
    for (size_t j = 0; j < n; ++j)
        for (int a = asset.nodes[s.nodes[j]].parent; a >= 0; a = asset.nodes[a].parent)
            if (auto it = s.joint_of_node.find(a); it != s.joint_of_node.end()) {
                s.parents[j] = it->second;
                flat = false;
                break;
            }
    if (flat) {
        // Accept the WebXR chain only if it accounts for every joint but one root (the wrist).
        std::vector<int> inferred(n);
        int roots = 0;
        for (size_t j = 0; j < n; ++j)
            roots += (inferred[j] = webxr_parent(s.names[j], s.names)) < 0;
        if (roots == 1) s.parents = inferred;
    }
    s.rest_local.resize(n);
    for (size_t j = 0; j < n; ++j) {
        const GltfNode& node = asset.nodes[s.nodes[j]];
        int p = s.parents[j];
        if (p < 0 || s.nodes[p] == node.parent) {
            // The frame is the glTF parent's: the file's own TRS is exact.
            s.rest_local[j] = {node.translation, node.rotation, node.scale};
        } else {
            const Mat4& parent_world = asset.node_world[s.nodes[p]];
            s.rest_local[j] = decompose_trs(parent_world.inverse() * asset.node_world[s.nodes[j]]);
        }
    }
    return s;
}

int find_joint(const Skeleton& s, const std::string& name) {
    for (size_t j = 0; j < s.names.size(); ++j)
        if (s.names[j] == name) return int(j);
    return -1;
}

[[noreturn]] void unknown_joint(const GltfAsset& asset, const Skeleton& s,
                                const std::string& name) {
    std::string list;
    for (const std::string& n : s.names) list += (list.empty() ? "" : ", ") + n;
    throw InputError(asset.path, "pose names unknown joint '" + name + "' (joints: " +
                                     (list.empty() ? "none, the asset has no skin" : list) + ")");
}

std::vector<Mat4> posed_world(const GltfAsset& asset, const Skeleton& s, const Pose& pose) {
    const size_t n = s.nodes.size();
    std::vector<const Quat*> rotation(n, nullptr);
    for (const auto& [name, q] : pose) {
        int j = find_joint(s, name);
        if (j < 0) unknown_joint(asset, s, name);
        if (!(q.norm() > 0) || !std::isfinite(q.norm()))
            throw InputError(asset.path, "pose of joint '" + name +
                                             "' is not a rotation (zero or "
                                             "non-finite quaternion)");
        rotation[j] = &q;
    }
    std::vector<Mat4> world(n);
    std::vector<char> state(n, 0);  // 0 unvisited, 1 rest, 2 moved
    // Parents before children; chains are short (a finger is five joints), so recursion is fine.
    auto visit = [&](auto&& self, int j) -> void {
        if (state[j]) return;
        int p = s.parents[j];
        if (p >= 0) self(self, p);
        bool moved = rotation[j] || (p >= 0 && state[p] == 2);
        if (!moved) {
            world[j] = asset.node_world[s.nodes[j]];  // exactly the file's: nothing above moved
            state[j] = 1;
            return;
        }
        Trs local = s.rest_local[j];
        if (rotation[j]) local.rotation = rotation[j]->normalized();
        int gltf_parent = asset.nodes[s.nodes[j]].parent;
        Mat4 frame = p >= 0 ? world[p] : gltf_parent >= 0 ? asset.node_world[gltf_parent] : Mat4();
        world[j] = frame * Mat4::from_trs(local.translation, local.rotation, local.scale);
        state[j] = 2;
    };
    for (size_t j = 0; j < n; ++j) visit(visit, int(j));
    return world;
}

}  // namespace

std::vector<std::string> joint_names(const GltfAsset& asset) {
    return build_skeleton(asset).names;
}

std::vector<int> joint_parents(const GltfAsset& asset) {
    return build_skeleton(asset).parents;
}

int joint_index(const GltfAsset& asset, const std::string& name) {
    return find_joint(build_skeleton(asset), name);
}

std::vector<Mat4> joint_world_transforms(const GltfAsset& asset, const Pose& pose) {
    return posed_world(asset, build_skeleton(asset), pose);
}

Quat joint_rest_rotation(const GltfAsset& asset, const std::string& name) {
    Skeleton s = build_skeleton(asset);
    int j = find_joint(s, name);
    if (j < 0) unknown_joint(asset, s, name);
    return s.rest_local[j].rotation;
}

std::vector<PosedPrimitive> pose_primitives(const GltfAsset& asset, const Pose& pose,
                                            const std::vector<char>& with_normals) {
    Skeleton s = build_skeleton(asset);
    std::vector<Mat4> joint_world = posed_world(asset, s, pose);
    std::vector<PosedPrimitive> out(asset.primitives.size());
    for (size_t pi = 0; pi < asset.primitives.size(); ++pi) {
        const GltfPrimitive& prim = asset.primitives[pi];
        PosedPrimitive& posed = out[pi];
        const GltfNode& node = asset.nodes[prim.node];
        const Mat4& node_world = asset.node_world[prim.node];
        // Joint matrices of this primitive's skin: world from joint times inverse bind.
        std::vector<Mat4> joint_matrix;
        if (node.skin >= 0 && !prim.weights.empty()) {
            const GltfSkin& skin = asset.skins[node.skin];
            for (size_t k = 0; k < skin.joints.size(); ++k)
                joint_matrix.push_back(joint_world[s.joint_of_node.at(skin.joints[k])] *
                                       skin.inverse_bind_matrices[k]);
        }
        const bool normals = pi < with_normals.size() && with_normals[pi] && !prim.normals.empty();
        posed.positions.reserve(prim.positions.size());
        if (normals) posed.normals.reserve(prim.positions.size());
        for (size_t v = 0; v < prim.positions.size(); ++v) {
            Vec3 p = prim.positions[v];
            float total = 0;
            if (!joint_matrix.empty())
                for (float w : prim.weights[v]) total += w;
            if (total > 0) {
                Vec3 q(0.0f);
                Mat4 blend;  // the blended joint matrix, whose inverse transpose carries normals
                if (normals) std::fill(std::begin(blend.m), std::end(blend.m), 0.0f);
                for (int c = 0; c < 4; ++c) {
                    float w = prim.weights[v][c];
                    if (w == 0) continue;  // an unused slot may name any joint
                    const Mat4& m = joint_matrix[prim.joints[v][c]];
                    q += m.transform_point(p) * (w / total);
                    if (normals)
                        for (int e = 0; e < 16; ++e) blend.m[e] += m.m[e] * (w / total);
                }
                posed.positions.push_back(q);
                if (normals) posed.normals.push_back(blend.transform_normal(prim.normals[v]));
            } else {
                posed.positions.push_back(node_world.transform_point(p));
                if (normals) posed.normals.push_back(node_world.transform_normal(prim.normals[v]));
            }
        }
        // A mirroring node transform turns counter-clockwise into clockwise (skinned vertices
        // are placed by their joints, which the file binds unmirrored).
        posed.mirrored =
            joint_matrix.empty() &&
            dot(node_world.column(0), cross(node_world.column(1), node_world.column(2))) < 0;
    }
    return out;
}

ControlMesh control_mesh(const GltfAsset& asset, const std::vector<PosedPrimitive>& posed,
                         const std::vector<size_t>& primitives) {
    ControlMesh out;
    bool any_uvs = false;
    for (size_t pi : primitives) any_uvs |= !asset.primitives[pi].uvs.empty();
    for (size_t pi : primitives) {
        const GltfPrimitive& prim = asset.primitives[pi];
        const uint32_t base = uint32_t(out.positions.size());
        out.positions.insert(out.positions.end(), posed[pi].positions.begin(),
                             posed[pi].positions.end());
        if (any_uvs) {
            if (prim.uvs.empty())
                out.uvs.resize(out.positions.size(), Vec2());
            else
                out.uvs.insert(out.uvs.end(), prim.uvs.begin(), prim.uvs.end());
        }
        // Swap two corners of a mirrored primitive's triangles back to counter-clockwise.
        const bool mirrored = posed[pi].mirrored;
        for (size_t t = 0; t < prim.indices.size(); t += 3) {
            out.face_sizes.push_back(3);
            for (int c = 0; c < 3; ++c) {
                int corner = mirrored && c > 0 ? 3 - c : c;
                out.face_vertices.push_back(base + prim.indices[t + corner]);
            }
            out.face_material_ids.push_back(prim.material);
        }
    }
    return out;
}

ControlMesh skin_mesh(const GltfAsset& asset, const Pose& pose) {
    std::vector<size_t> all(asset.primitives.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = i;
    return control_mesh(asset, pose_primitives(asset, pose), all);
}

}  // namespace blanch
