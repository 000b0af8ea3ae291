// Linear blend skinning of a glTF asset to a pose (glTF 2.0 specification, section 3.7.3:
// joint matrix = world from joint * inverse bind matrix, vertex = sum of weight * joint matrix *
// position; the skinned mesh node's own transform is ignored), and the posed skeleton that the
// stia bake and the camera framing read.
//
// The skeleton hierarchy: a joint's parent is its nearest ancestor node that is a joint of the
// same skin. The WebXR generic hands place every joint directly under the armature (each joint's
// pose is set absolutely, as WebXR reports it); for such a flat skin whose joints carry WebXR
// names, the parents follow the WebXR hand chain instead (wrist -> metacarpal -> proximal ->
// intermediate -> distal -> tip per finger), so that bending a knuckle carries the rest of the
// finger with it.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "core/transform.h"
#include "geometry/gltf.h"
#include "geometry/subdivision.h"

namespace blanch {

/// Joint name -> local rotation that replaces the joint's rest rotation. "Local" is relative to
/// the joint's skeleton parent (the glTF node rotation when the parent is the glTF parent).
/// To bend a joint by `delta` from rest, use joint_rest_rotation(asset, name) * delta.
using Pose = std::map<std::string, Quat>;

/// The skinned control mesh of all primitives in world space, merged: positions and UVs per
/// file vertex (split seam copies stay split), the triangles, and per-face material ids.
/// Unskinned primitives are placed by their node's world transform. The rest pose ({}) gives
/// the file's node-transformed positions. Throws InputError (naming the asset file) for a pose
/// that names an unknown joint or holds a zero quaternion.
ControlMesh skin_mesh(const GltfAsset& asset, const Pose& pose = {});

/// One primitive's vertices in the pose, in world space: positions as skin_mesh places them
/// and, where asked and the file gives them, its normals carried by the inverse transpose of
/// the blended joint matrix (or of the node's world transform). `mirrored`: the node's
/// transform mirrors, so its triangles' corners run clockwise until two are swapped.
struct PosedPrimitive {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  // empty unless asked for and in the file
    bool mirrored = false;
};
/// Every primitive of `asset` posed; `with_normals[i]` asks for primitive i's normals (missing
/// entries ask for none).
std::vector<PosedPrimitive> pose_primitives(const GltfAsset& asset, const Pose& pose,
                                            const std::vector<char>& with_normals = {});
/// The control mesh of the listed primitives, merged in that order, as skin_mesh builds it
/// (UVs when any of them has UVs, zeros for the others; counter-clockwise faces).
ControlMesh control_mesh(const GltfAsset& asset, const std::vector<PosedPrimitive>& posed,
                         const std::vector<size_t>& primitives);

/// The joints of every skin (node order of first use by a skin), their names and their
/// skeleton parents (index into the same list, -1 for a root such as the wrist).
std::vector<std::string> joint_names(const GltfAsset& asset);
std::vector<int> joint_parents(const GltfAsset& asset);
/// Index of the named joint in joint_names(), -1 if none.
int joint_index(const GltfAsset& asset, const std::string& name);

/// World from joint, per joint, in the pose. A joint neither posed nor below a posed joint
/// keeps the file's world transform exactly.
std::vector<Mat4> joint_world_transforms(const GltfAsset& asset, const Pose& pose = {});

/// The joint's rest rotation relative to its skeleton parent. Throws InputError for an
/// unknown joint.
Quat joint_rest_rotation(const GltfAsset& asset, const std::string& name);

}  // namespace blanch
