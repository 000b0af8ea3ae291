// The studio preset's lights and sweep backdrop; see studio_preset.h.
#include "scenes/studio_preset.h"

#include <algorithm>
#include <cmath>

#include "core/rect_light.h"

namespace blanch {

namespace {

struct StudioLight {
    Vec3 offset;       // from the target, in units of the camera distance: (right, up, forward)
    float size;        // the square's side, in camera distances
    float irradiance;  // W/m² at the target from this light (facing it)
};

// A three-point plan: key front-left and high, fill front-right and low, rim behind and high.
constexpr StudioLight kKey{{-0.8f, 0.9f, -0.6f}, 0.6f, kStudioIrradiance[0]};
constexpr StudioLight kFill{{0.9f, 0.1f, -0.8f}, 0.9f, kStudioIrradiance[1]};
constexpr StudioLight kRim{{0.3f, 0.9f, 0.9f}, 0.35f, kStudioIrradiance[2]};

constexpr int kSegments = 96;  // around the axis

// Irradiance per unit radiance on axis at distance d from a Lambertian square of half side
// a = t d facing the point: four times the corner form factor of a parallel rectangle times π,
// 4 (t / √(1 + t²)) atan(t / √(1 + t²)), which tends to (2a)² / d² for a small square.
float square_irradiance_per_radiance(float t) {
    float s = t / std::sqrt(1 + t * t);
    return 4 * s * std::atan(s);
}

// A ring of the backdrop's profile: radius from the axis and height above the floor, with the
// profile's inward normal as (radial, up) components.
struct ProfilePoint {
    float radius, height, n_radial, n_up;
};

std::vector<ProfilePoint> cove_profile(float floor_radius, float fillet_radius, float wall_height) {
    std::vector<ProfilePoint> p;
    for (int k = 0; k <= 4; ++k) p.push_back({floor_radius * float(k) / 4, 0, 0, 1});
    for (int k = 1; k <= 8; ++k) {
        float t = 0.5f * kPi * float(k) / 8;
        p.push_back({floor_radius + fillet_radius * std::sin(t), fillet_radius * (1 - std::cos(t)),
                     -std::sin(t), std::cos(t)});
    }
    for (int k = 1; k <= 2; ++k)
        p.push_back(
            {floor_radius + fillet_radius, fillet_radius + wall_height * float(k) / 2, -1, 0});
    return p;
}

}  // namespace

StudioRig studio_rig(const CameraParams& camera, const std::vector<Vec3>& subject,
                     int material_id) {
    StudioRig rig;
    const Vec3 target = camera.at;
    const Vec3 to_camera = camera.from - target;
    const float distance = std::max(1e-4f, length(to_camera));
    const Vec3 forward = -to_camera / distance;
    const Vec3 right = normalize(cross(forward, camera.up));
    const Vec3 up_view = cross(right, forward);
    for (const StudioLight& l : {kKey, kFill, kRim}) {
        Vec3 pos =
            target + (right * l.offset.x + up_view * l.offset.y + forward * l.offset.z) * distance;
        float d = length(pos - target), side = l.size * distance;
        float radiance = l.irradiance / square_irradiance_per_radiance(0.5f * side / d);
        rig.lights.push_back(std::make_shared<RectLight>(pos, normalize(target - pos),
                                                         Vec2(side, side), Rgb(radiance)));
    }

    // The cove, revolved about the camera's up through the target.
    const Vec3 axis_up = normalize(camera.up);
    const Vec3 axis_x = right;  // ⟂ the camera's up by construction
    const Vec3 axis_y = cross(axis_up, axis_x);
    float lowest = dot(to_camera, axis_up) - 0.1f * distance;
    for (const Vec3& p : subject) lowest = std::min(lowest, dot(p - target, axis_up));
    float extent = 0;
    for (const Vec3& p : subject) extent = std::max(extent, length(p - target));
    const float floor_h = lowest - 0.01f * std::max(extent, 0.1f * distance);
    const Vec3 camera_flat = to_camera - axis_up * dot(to_camera, axis_up);
    const float floor_radius = std::max({1.5f * length(camera_flat), 3.0f * extent, distance});
    const float fillet_radius = 0.5f * floor_radius;
    const float wall_height = 2.0f * (floor_radius + fillet_radius);
    const std::vector<ProfilePoint> profile =
        cove_profile(floor_radius, fillet_radius, wall_height);

    TriangleMesh& m = rig.backdrop;
    const Vec3 base = target + axis_up * floor_h;
    for (int s = 0; s <= kSegments; ++s) {
        float phi = 2 * kPi * float(s) / kSegments;
        Vec3 radial = axis_x * std::cos(phi) + axis_y * std::sin(phi);
        for (const ProfilePoint& q : profile) {
            m.positions.push_back(base + radial * q.radius + axis_up * q.height);
            m.normals.push_back(normalize(radial * q.n_radial + axis_up * q.n_up));
        }
    }
    const uint32_t rings = uint32_t(profile.size());
    for (uint32_t s = 0; s < uint32_t(kSegments); ++s)
        for (uint32_t k = 0; k + 1 < rings; ++k) {
            uint32_t a = s * rings + k, b = a + 1, c = a + rings, d = c + 1;
            // Counter-clockwise seen from inside the cove (from the axis and above); the floor's
            // centre ring is one point, so its first triangle is empty.
            if (k > 0) m.indices.insert(m.indices.end(), {a, b, c});
            m.indices.insert(m.indices.end(), {b, d, c});
        }
    m.material_ids.assign(m.indices.size() / 3, material_id);
    return rig;
}

}  // namespace blanch
