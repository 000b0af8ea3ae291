// The renderable triangles of a glTF asset in a pose: which primitives are subdivision surfaces
// and which are drawn as the file gives them. The skinned hand is a coarse control cage made to
// be refined; any other mesh is final geometry, so it keeps its vertices, hard edges and normals:
// the file's NORMAL attribute where given, else flat (faceted) normals, as the glTF 2.0
// specification asks (section 3.7.2.1: "When normals are not specified, client implementations
// MUST calculate flat normals").
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geometry/gltf.h"
#include "geometry/mesh.h"
#include "geometry/skinning.h"
#include "geometry/subdivision.h"

namespace blanch {

/// How each primitive is refined. Level 0 draws a primitive as the file gives it.
struct SubdivisionPlan {
    std::optional<SubdivisionScheme> scheme;  // none: default_scheme of each refined group
    int skinned_level = 2;                    // primitives bound to a skin (the hand)
    // Per mesh, by its glTF mesh name or its node's name: a level that replaces the default
    // (skinned_level for skinned meshes, 0 for the others).
    std::map<std::string, int> mesh_levels;
};

/// The level `plan` gives each primitive of `asset`.
std::vector<int> primitive_levels(const GltfAsset& asset, const SubdivisionPlan& plan);

/// The names `plan.mesh_levels` may use: the mesh and node names of the asset's primitives,
/// sorted, without repeats or empty names.
std::vector<std::string> mesh_names(const GltfAsset& asset);

/// The asset's triangles in `pose`: primitives of the same level >= 1 merged and refined by
/// refine_mesh (welded, limit normals), then the level-0 primitives as given (no welding; the
/// file's normals, skinned with their vertices, or flat normals when the file has none or has a
/// degenerate one). Material ids are the primitives' (-1 for glTF's default material).
TriangleMesh render_mesh(const GltfAsset& asset, const Pose& pose, const SubdivisionPlan& plan);

}  // namespace blanch
