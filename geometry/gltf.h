// A glTF 2.0 asset (.glb or .gltf) read through tinygltf into plain blanch types: mesh
// primitives per node, materials with a linear base-colour texture, the node hierarchy with
// local TRS, skins, the first camera and KHR_lights_punctual lights. Follows the glTF 2.0
// specification (Khronos, 2021) and the KHR_lights_punctual extension; units are the file's:
// metres, radians, Y up. Skinning (geometry/skinning.h) and refinement (geometry/subdivision.h)
// build on it.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/transform.h"
#include "core/vec.h"

namespace blanch {

/// One triangle primitive of a mesh, instanced by one node. Vertex arrays are the file's, in the
/// mesh's own space (not yet transformed by the node or skin).
struct GltfPrimitive {
    int node = -1;          // owning node (index into GltfAsset::nodes)
    int mesh = -1;          // glTF mesh index
    std::string mesh_name;  // the glTF mesh's name, may be empty
    int material = -1;      // index into GltfAsset::materials, -1 for glTF's default material
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;      // empty if the file has none
    std::vector<Vec2> uvs;          // TEXCOORD_0, glTF convention (v down), may be empty
    std::vector<uint32_t> indices;  // 3 per triangle (strips and fans are unrolled)
    std::vector<std::array<uint16_t, 4>> joints;  // JOINTS_0: indices into the node's skin joints
    std::vector<std::array<float, 4>> weights;    // WEIGHTS_0, empty when not skinned
    size_t dropped_triangles = 0;    // triangles that repeated a vertex, left out of `indices`
    size_t zero_area_triangles = 0;  // kept in `indices`: distinct but collinear vertices
};

struct GltfMaterial {
    std::string name;
    Rgb base_color_factor{1.0f};  // linear
    float base_alpha_factor = 1.0f;
    // Linear RGB(A), decoded from the file's sRGB; null when the material has none. Shared
    // between materials that use the same image.
    std::shared_ptr<const Image> base_color_texture;
    float roughness_factor = 1.0f;
    float metallic_factor = 1.0f;
};

struct GltfNode {
    std::string name;
    int parent = -1;  // -1 for a root
    std::vector<int> children;
    // Local transform. A node given by `matrix` is decomposed into these (glTF requires such
    // matrices to be TRS-decomposable when the node is animated or a joint); `local` keeps the
    // file's matrix exactly.
    Vec3 translation;
    Quat rotation;
    Vec3 scale{1};
    Mat4 local;
    int mesh = -1, skin = -1, camera = -1, light = -1;
};

struct GltfSkin {
    std::string name;
    std::vector<int> joints;                  // node indices
    std::vector<Mat4> inverse_bind_matrices;  // one per joint (identity when the file omits them)
};

/// The first node carrying a perspective camera, in world space.
struct GltfCamera {
    std::string name;
    Vec3 from, at, up;       // eye, a point one metre ahead along the view axis, unit up
    float yfov_rad = 0;      // vertical field of view
    float aspect_ratio = 0;  // 0 when the file leaves it to the viewport
    float znear_m = 0;
};

/// A KHR_lights_punctual light placed by a node, in world space.
struct GltfLight {
    enum class Type { Directional, Point, Spot };
    std::string name;
    Type type = Type::Point;
    Rgb color{1.0f};  // linear
    // Point and spot: luminous intensity in candela (lm/sr); directional: illuminance in lux.
    float intensity = 1.0f;
    float range_m = 0;  // 0 means infinite
    Vec3 position;      // node's world origin
    Vec3 direction;     // unit, where the light shines: the node's world -Z
    float inner_cone_rad = 0, outer_cone_rad = 0.7853981634f;  // spot only
};

struct GltfAsset {
    std::string path;  // as given to load_gltf, for error messages
    std::vector<GltfNode> nodes;
    std::vector<Mat4> node_world;  // world from node, rest pose, per node
    std::vector<GltfPrimitive> primitives;
    std::vector<GltfMaterial> materials;
    std::vector<GltfSkin> skins;
    std::optional<GltfCamera> camera;
    std::vector<GltfLight> lights;

    /// Index of the first node with this name, -1 if none.
    int find_node(const std::string& name) const;
};

/// Loads a .glb or .gltf (chosen by content: a .glb starts with the magic "glTF"). Throws
/// InputError naming `path` (and the accessor, node, skin, camera or light index) for a missing
/// or unreadable file, a truncated or corrupt file, an image a material needs that cannot be
/// read, an accessor, bufferView or index out of range (all offset arithmetic is overflow
/// checked), a number that is not finite (vertex attributes, weights, inverse bind matrices,
/// node transforms, camera, lights, material factors), a rotation that is not a unit
/// quaternion, a zero scale, a transform that overflows, and for an asset without any triangle
/// mesh.
GltfAsset load_gltf(const std::string& path);

}  // namespace blanch
