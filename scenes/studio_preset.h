// The "studio" light preset (`"lights": "studio"`, docs/job-format.md): the three-point lighting
// of a product or portrait studio, placed about the camera and the subject, and a sweep
// backdrop under and behind the subject.
//
// - key: a large soft box in front of the subject, up and to the camera's left, the main light;
// - fill: a larger, dim box on the camera's right, low, that lifts the key's shadows;
// - rim: a small bright box behind the subject and above, that draws its silhouette;
// - backdrop: a matte light-grey cove (floor, a curved fillet, a wall) revolved about the
//   camera's up axis through its target, so that a camera orbiting that axis (a turntable) sees
//   the same seamless sweep behind the subject from every side; its floor sits just under the
//   subject's lowest point, where the key's shadow lands soft.
//
// Sizes and distances scale with the camera's distance to its target; each light's radiance is
// set for its irradiance at the target, on a surface facing it (key 3, fill 0.8, rim 2 W/m²,
// from the exact on-axis irradiance of a square source), so the look does not depend on the
// scene's scale.
#pragma once
#include <memory>
#include <vector>

#include "core/camera.h"
#include "core/light.h"
#include "geometry/mesh.h"

namespace blanch {

struct StudioRig {
    std::vector<std::shared_ptr<const Light>> lights;  // key, fill, rim
    TriangleMesh backdrop;                             // its triangles carry `material_id`
};

/// The rig for a camera and the subject's vertices (the floor goes just under their lowest
/// point along the camera's up, or under the camera if that is lower).
StudioRig studio_rig(const CameraParams& camera, const std::vector<Vec3>& subject, int material_id);

/// The irradiance each light of the rig gives the target, facing it (W/m²): key, fill, rim.
inline constexpr float kStudioIrradiance[3] = {3.0f, 0.8f, 2.0f};

/// The backdrop's albedo: a light grey that shows the shadow without glaring.
inline constexpr float kStudioBackdropAlbedo = 0.6f;

}  // namespace blanch
