// A ray's hit on the renderable mesh, with the interpolated attributes shading needs.
#pragma once
#include <cstdint>

#include "core/vec.h"

namespace blanch {

struct SurfaceHit {
    float t = 0;
    Vec3 p;               // world position
    Vec3 ng;              // geometric normal, unit, from the triangle winding (outward)
    Vec3 ns;              // shading normal, unit: interpolated, or bumped where `bumped`
    Vec3 ns_smooth;       // the interpolated normal under a bump (set only where `bumped`)
    bool bumped = false;  // ns is the material's bump of ns_smooth (bsdf/bump_mapping.h)
    Vec2 uv;              // texture coordinates (glTF convention)
    uint32_t prim = 0;    // triangle index
    int material = 0;     // index into the scene's materials
};

}  // namespace blanch
