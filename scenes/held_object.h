// The object a simulated grasp holds (docs/traces.md): its shape and size, which a
// trace's header record gives once, and its pose, which each record may give (glTF world frame
// of the hand, metres). Tessellated into the renderer's triangles with its own material id, so
// `blanch trace` draws the block or rod the hand pinches. Shapes are MuJoCo's: a box of full
// edge lengths x, y, z; a cylinder of radius r and height h along its local z; a sphere.
#pragma once
#include <optional>
#include <string>

#include "core/enum_names.h"
#include "core/transform.h"
#include "geometry/mesh.h"

namespace blanch {

struct ObjectShape {
    enum class Type { Box, Cylinder, Sphere };
    Type type = Type::Box;
    Vec3 size_mm{0, 0, 0};  // box: full edges along local x, y, z
    float radius_mm = 0;    // cylinder, sphere
    float height_mm = 0;    // cylinder: along local z
    bool operator==(const ObjectShape& o) const;
};

struct ObjectPose {
    Vec3 position_m{0, 0, 0};
    Quat rotation;  // local to world, unit
    bool operator==(const ObjectPose& o) const;
};

/// A shape at a pose: what a frame renders.
struct HeldObject {
    ObjectShape shape;
    ObjectPose pose;
};

/// The shapes' names in traces and logs.
inline constexpr EnumName<ObjectShape::Type> kObjectShapes[] = {
    {"box", ObjectShape::Type::Box},
    {"cylinder", ObjectShape::Type::Cylinder},
    {"sphere", ObjectShape::Type::Sphere}};
/// "box", "cylinder", "sphere".
const char* shape_name(ObjectShape::Type t);

/// Half extents of the shape in its local frame (metres).
Vec3 half_extents_m(const ObjectShape& s);

/// Linear interpolation of position and slerp of rotation; t in [0, 1].
ObjectPose interpolate(const ObjectPose& a, const ObjectPose& b, float t);

/// The shape's surface at `pose` as triangles (outward, counter-clockwise), flat-shaded
/// faces for the box and the cylinder's caps, smooth normals on the curved sides; every
/// triangle's material id is `material_id`. No UVs.
TriangleMesh object_mesh(const HeldObject& object, int material_id);

}  // namespace blanch
