// The stia and base texture bake (paper section 5.1, DESIGN "The stia texture, baked rather
// than painted"; method and constants in docs/bake.md). The paper painted stiaTex by hand:
// s, t into the eigen textures (red, green), the finger index (blue), a feathered alpha. Here
// they are computed from the hand's skeleton and UV atlas: the rest-pose mesh is rasterised in
// UV space; every texel on the back (dorsal side) of a distal phalanx is projected onto that
// finger's dorsal plane, which is exactly how a dorsal photo of the fingertip sees it, and so
// lands at the pixel of the model images it corresponds to. The zero-force example is pasted
// into the base texture under the same alpha (paper 5.1).
//
// Conventions relied on:
// - Model images (fitting/synth.cpp, docs/synth.md) are dorsal views with the fingertip at the
//   top (row 0), the nail centred horizontally, the finger running down to the bottom edge.
// - (s, t) = (image x / width, image y / height): s left to right, t top to bottom, the same
//   convention as uv and core/texture.h, so Texture(eigen).sample(st) is the model pixel.
//   Seen from the back of the finger with the tip up, s grows to the viewer's right.
// - Finger indices 0 thumb, 1 index, 2 middle, 3 ring, 4 pinky (WebXR joint names).
// - Dorsal direction of a finger: the +Y axis of its distal joint (WebXR: -Z along the bone
//   toward the tip, +Y out of the back of the hand), made orthogonal to the bone.
#pragma once
#include <array>

#include "core/image.h"
#include "core/vec.h"
#include "fitting/model.h"
#include "geometry/gltf.h"
#include "scenes/nail_plate.h"
#include "scenes/skin_relief.h"

namespace blanch {

constexpr int kFingerCount = 5;
/// WebXR finger prefixes by blanch finger index ("thumb", "index-finger", ...).
extern const std::array<const char*, kFingerCount> kFingerJointPrefix;

struct BakeOptions {
    int resolution = 1024;  // stia and base are resolution x resolution
    // Width, in st units, of alpha's smooth fall to 0 at the frame's sides and proximal edge
    // (the tip edge needs none: the surface turns away from the dorsal plane there).
    float feather = 0.2f;
    // Alpha's fall toward the sides and the palm: smoothstep over the cosine between the
    // surface normal and the finger's dorsal direction, 0 below normal_lo, 1 above normal_hi.
    float normal_lo = 0.2f, normal_hi = 0.6f;
    // Side of the square eigen-texture frame, in distal bone lengths (distal joint to tip
    // joint), and where the surface tip sits in it (t of the most distal point of the finger).
    float frame_per_bone = 1.6f;
    float tip_t = 0.025f;
    // Texels outside every UV chart but within this many texels of one get the chart's
    // nearest point, so bilinear lookups at chart borders never read unbaked texels.
    int dilate_texels = 4;
    // The paper edits the automatic mask (sum of |U_k|) before use: threshold, erosion, blur.
    // Automated here: a Gaussian blur of sigma mask_blur (fraction of the image width), the
    // result divided by its mask_percentile quantile, a closing (dilation then erosion) over
    // a square of half-width mask_close (fraction of the width), the blur again, then
    // smoothstep(mask_lo, mask_hi).
    float mask_blur = 0.02f, mask_percentile = 0.95f, mask_close = 0.06f, mask_lo = 0.25f,
          mask_hi = 0.6f;
    // Match the skin around the pasted example to it (the paper's HSV correction, as a
    // per-channel gain on the base skin; see docs/bake.md).
    bool color_match = true;
    // The nail plate of the nail mask, in each fingertip frame.
    NailShape nail;
    // The micro-relief height map (scenes/skin_relief.h): its size, 0 for twice `resolution`
    // (ridges 0.47 mm apart need about three texels per period, and the atlas gives the pads
    // about 0.3 mm per texel at 1024), and its features.
    int height_resolution = 0;
    ReliefOptions relief;
};

/// One finger's dorsal frame in the rest pose (world space, metres).
struct FingerFrame {
    Vec3 distal_joint;         // D, the *-phalanx-distal joint
    Vec3 axis;                 // a, unit, from D toward the *-tip joint
    Vec3 dorsal;               // d, unit, perpendicular to a, out of the back of the finger
    Vec3 right;                // r = a x d: image +x (s) seen from the back with the tip up
    float bone_length = 0;     // |tip joint - D|
    float tip_length = 0;      // how far past D the finger's surface ends, along a (measured)
    float radius = 0;          // median distance of the distal phalanx's surface from the bone
    float lateral_offset = 0;  // where the surface's centre lies along r (nail centred)
    float frame_size = 0;      // metres per unit of s or t: frame_per_bone * bone_length
};

struct BakedTextures {
    // 4 channels (EXR R, G, B, A as the paper packs stiaTex): s, t, finger, alpha.
    // finger is an exact integer 0..4 on every texel of a finger's distal region (wider than
    // where alpha > 0, so bilinear lookups where alpha > 0 see one finger), -1 elsewhere, where
    // s = t = alpha = 0. Consumers: skip alpha == 0, else use lround(finger).
    Image stia;
    Image base;           // 3 channels, linear albedo
    Image coverage;       // 1 channel: 1 on texels inside a UV triangle, 0.5 dilated, 0 unbaked
    Image nail;           // 1 channel, [0, 1]: the nail plates (scenes/nail_plate.h), 0 elsewhere
    Image height;         // 1 channel, millimetres above the smooth surface (scenes/skin_relief.h)
    ReliefLayout relief;  // where the height map's pads and joints are (rest pose, metres)
    std::array<FingerFrame, kFingerCount> fingers;
    Rgb skin_gain{1.0f};  // the colour match applied to the skin base (1 when off)
};

/// The five fingers' dorsal frames from the asset's rest pose skeleton and mesh. Throws
/// InputError naming the asset when a finger's distal or tip joint is missing.
std::array<FingerFrame, kFingerCount> finger_frames(const GltfAsset& asset, const BakeOptions& o);

/// Where the relief's fingertip pads and creased joints lie on the asset's rest pose: a pad
/// centre on the palmar surface of each distal phalanx, the interphalangeal joints (the
/// thumb's MCP and IP), the back of the hand from the wrist joint's +Y.
ReliefLayout relief_layout(const GltfAsset& asset, const std::array<FingerFrame, kFingerCount>& f);

/// The height map alone (BakedTextures::height) at N x N, with the nail mask `nail` (any size,
/// may be empty) keeping pores off the plates. Deterministic.
Image bake_height(const GltfAsset& asset, const ReliefLayout& layout, const ReliefOptions& o, int N,
                  int dilate_texels, const Image& nail);

/// Procedural skin albedo (linear) at a rest-pose point in metres: a smooth, deterministic
/// variation around a light skin tone, continuous across UV seams because it lives in 3D.
Rgb procedural_skin_albedo(Vec3 p);

/// The model's automatic mask as the bake uses it (see BakeOptions::mask_blur): 1 channel,
/// [0, 1], the model's size. All ones when the model has no mask.
Image refine_mask(const fitting::FingertipModel& model, const BakeOptions& options);

/// Bakes the stia and base textures. Deterministic: no randomness, same bits on every run
/// and thread count. Throws InputError for an asset without UVs or finger joints,
/// std::invalid_argument for bad options or an empty model.
BakedTextures bake_fingertips(const GltfAsset& asset, const fitting::FingertipModel& model,
                              const BakeOptions& options);

/// The false-colour preview of a stia texture (sRGB display values, 3 channels): s red,
/// t green mixed with the finger's hue, brightness by alpha; finger regions with alpha 0 dim,
/// baked texels outside the fingers dark grey. `coverage` may be empty.
Image stia_preview(const Image& stia, const Image& coverage);

/// A check picture: each finger seen orthographically from its dorsal side (tip up, the view
/// 1.3 frames wide, centred on the frame), the rest-pose mesh z-buffered and coloured by the
/// baked base texture through its UVs, side by side thumb to pinky; linear RGB. Shows whether
/// the pasted example lands on the back of every fingertip the right way up, independent of
/// the atlas's distortion.
Image dorsal_views(const GltfAsset& asset, const BakedTextures& baked, int size = 256);

}  // namespace blanch
