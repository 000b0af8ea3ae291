// The skin's micro-relief: a height in millimetres above the smooth surface at a rest-pose
// point, which `blanch bake` writes on the UV atlas (height.exr, docs/bake.md) and the skin
// material bump-maps with (bsdf/bump_mapping.h). Three features, each a function of the 3D
// point so the map is seamless across UV charts:
// - fingerprint ridges on the pads (the palmar side of the distal phalanges): concentric rings
//   around a pad centre, cos(2π r / period) with r the distance along the surface (a cylinder of
//   the finger's radius around the bone: the arc across it, the straight length along it), so
//   the period holds in millimetres on the skin. An adult's ridge period (ridge plus furrow) is
//   about 0.45-0.5 mm; a slow phase warp bends the rings like a whorl's;
// - flexion creases over the finger joints: two furrows across the palmar side at each
//   interphalangeal joint, a few shallow wrinkles over its back;
// - pores on the back of the hand: Gaussian dimples at jittered points of a 3D cell grid.
// Amplitudes are chosen for a visible but subtle relief under a studio light, not measured.
#pragma once
#include <vector>

#include "core/vec.h"

namespace blanch {

struct ReliefOptions {
    float ridge_period_mm = 0.47f;
    float ridge_amplitude_mm = 0.02f;  // half the peak-to-valley height
    float crease_depth_mm = 0.08f;
    float crease_width_mm = 0.22f;  // Gaussian sigma of a furrow's profile
    float pore_depth_mm = 0.02f;
    float pore_radius_mm = 0.07f;  // Gaussian sigma of a pore
    float pore_spacing_mm = 0.6f;  // cell size of the pores' jittered grid
};

/// A fingertip pad: where its ridges' rings are centred, which way the pad faces, the finger's
/// bone direction and radius, and how far the ridged area reaches from the centre.
struct ReliefPad {
    Vec3 centre;  // on the surface, metres
    Vec3 palmar;  // unit, out of the pad
    Vec3 axis;    // unit, along the bone toward the tip
    float radius_m = 0;
    float reach_m = 0;
};

/// A finger joint the creases cross: its centre, the direction of the bone beyond it, its
/// dorsal direction and the finger's radius there.
struct ReliefJoint {
    Vec3 centre;
    Vec3 axis;
    Vec3 dorsal;
    float radius_m = 0;
};

struct ReliefLayout {
    std::vector<ReliefPad> pads;
    std::vector<ReliefJoint> joints;
    Vec3 hand_dorsal{0, 1, 0};  // unit, out of the back of the hand
};

/// Which features reach a point (for tests and previews): weights in [0, 1].
struct ReliefWeights {
    float ridges = 0, creases = 0, pores = 0;
    int pad = -1;  // the pad whose ridges these are
};

ReliefWeights relief_weights(const ReliefLayout& layout, Vec3 p, Vec3 n, float nail);

/// The height in millimetres at rest-pose point p (metres) with unit normal n; `nail` is the
/// nail mask there (no pores on the plate). Deterministic, no state.
float skin_relief_mm(const ReliefLayout& layout, const ReliefOptions& o, Vec3 p, Vec3 n,
                     float nail);

}  // namespace blanch
