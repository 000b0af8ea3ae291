// The held object's shape, pose and triangles; see held_object.h.
#include "scenes/held_object.h"

#include <cmath>
#include <utility>
#include <vector>

namespace blanch {

bool ObjectShape::operator==(const ObjectShape& o) const {
    return type == o.type && size_mm.x == o.size_mm.x && size_mm.y == o.size_mm.y &&
           size_mm.z == o.size_mm.z && radius_mm == o.radius_mm && height_mm == o.height_mm;
}

bool ObjectPose::operator==(const ObjectPose& o) const {
    return position_m.x == o.position_m.x && position_m.y == o.position_m.y &&
           position_m.z == o.position_m.z && rotation.x == o.rotation.x &&
           rotation.y == o.rotation.y && rotation.z == o.rotation.z && rotation.w == o.rotation.w;
}

const char* shape_name(ObjectShape::Type t) {
    return enum_name(kObjectShapes, t);
}

Vec3 half_extents_m(const ObjectShape& s) {
    switch (s.type) {
        case ObjectShape::Type::Box:
            return s.size_mm * 0.0005f;
        case ObjectShape::Type::Cylinder:
            return Vec3(s.radius_mm, s.radius_mm, 0.5f * s.height_mm) * 0.001f;
        case ObjectShape::Type::Sphere:
            return Vec3(s.radius_mm * 0.001f);
    }
    return Vec3(0);
}

ObjectPose interpolate(const ObjectPose& a, const ObjectPose& b, float t) {
    return {a.position_m + (b.position_m - a.position_m) * t, slerp(a.rotation, b.rotation, t)};
}

namespace {

// Builds in the local frame, then moves every vertex to the pose.
struct Builder {
    TriangleMesh m;
    int material;
    uint32_t vertex(Vec3 p, Vec3 n) {
        m.positions.push_back(p);
        m.normals.push_back(normalize(n));
        return uint32_t(m.positions.size() - 1);
    }
    void triangle(uint32_t a, uint32_t b, uint32_t c) {
        m.indices.insert(m.indices.end(), {a, b, c});
        m.material_ids.push_back(material);
    }
    // A flat quad a b c d, counter-clockwise seen from along `n`.
    void quad(Vec3 a, Vec3 b, Vec3 c, Vec3 d, Vec3 n) {
        uint32_t i = vertex(a, n), j = vertex(b, n), k = vertex(c, n), l = vertex(d, n);
        triangle(i, j, k);
        triangle(i, k, l);
    }
};

constexpr int kSegments = 48;  // around a cylinder or a sphere's equator
constexpr int kRings = 24;     // sphere, pole to pole

}  // namespace

TriangleMesh object_mesh(const HeldObject& object, int material_id) {
    Builder b{{}, material_id};
    const Vec3 h = half_extents_m(object.shape);
    switch (object.shape.type) {
        case ObjectShape::Type::Box: {
            for (int axis = 0; axis < 3; ++axis)
                for (float sign : {-1.0f, 1.0f}) {
                    // Edges du, dv of the face with e_a1 x e_a2 = e_axis (cyclic), swapped on
                    // the negative side so that du x dv points out.
                    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
                    Vec3 n(0), du(0), dv(0);
                    n[axis] = sign;
                    du[a1] = h[a1];
                    dv[a2] = h[a2];
                    if (sign < 0) std::swap(du, dv);
                    Vec3 c = n * h[axis];
                    b.quad(c - du - dv, c + du - dv, c + du + dv, c - du + dv, n);
                }
            break;
        }
        case ObjectShape::Type::Cylinder: {
            const float r = h.x, z = h.z;
            std::vector<uint32_t> ring_lo, ring_hi;
            for (int s = 0; s <= kSegments; ++s) {
                float phi = 2 * kPi * float(s) / kSegments;
                Vec3 d(std::cos(phi), std::sin(phi), 0);
                ring_lo.push_back(b.vertex(d * r + Vec3(0, 0, -z), d));
                ring_hi.push_back(b.vertex(d * r + Vec3(0, 0, z), d));
            }
            for (int s = 0; s < kSegments; ++s) {
                b.triangle(ring_lo[s], ring_lo[s + 1], ring_hi[s + 1]);
                b.triangle(ring_lo[s], ring_hi[s + 1], ring_hi[s]);
            }
            for (float sign : {-1.0f, 1.0f}) {
                Vec3 n(0, 0, sign);
                uint32_t c = b.vertex(Vec3(0, 0, sign * z), n);
                std::vector<uint32_t> rim;
                for (int s = 0; s <= kSegments; ++s) {
                    float phi = 2 * kPi * float(s) / kSegments;
                    rim.push_back(
                        b.vertex(Vec3(std::cos(phi) * r, std::sin(phi) * r, sign * z), n));
                }
                for (int s = 0; s < kSegments; ++s)
                    if (sign > 0)
                        b.triangle(c, rim[s], rim[s + 1]);
                    else
                        b.triangle(c, rim[s + 1], rim[s]);
            }
            break;
        }
        case ObjectShape::Type::Sphere: {
            const float r = h.x;
            std::vector<uint32_t> grid;
            for (int i = 0; i <= kRings; ++i) {
                float theta = kPi * float(i) / kRings;
                for (int s = 0; s <= kSegments; ++s) {
                    float phi = 2 * kPi * float(s) / kSegments;
                    Vec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                           std::cos(theta));
                    grid.push_back(b.vertex(d * r, d));
                }
            }
            auto at = [&](int i, int s) { return grid[size_t(i * (kSegments + 1) + s)]; };
            for (int i = 0; i < kRings; ++i)
                for (int s = 0; s < kSegments; ++s) {
                    // theta grows toward -z, phi counter-clockwise about +z: (i+1, s) then
                    // (i, s+1) winds outward.
                    if (i > 0) b.triangle(at(i, s), at(i + 1, s), at(i, s + 1));
                    if (i < kRings - 1) b.triangle(at(i, s + 1), at(i + 1, s), at(i + 1, s + 1));
                }
            break;
        }
    }
    const ObjectPose& p = object.pose;
    for (Vec3& v : b.m.positions) v = p.rotation.rotate(v) + p.position_m;
    for (Vec3& n : b.m.normals) n = normalize(p.rotation.rotate(n));
    return std::move(b.m);
}

}  // namespace blanch
