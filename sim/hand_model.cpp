// MJCF of the vendored hand from its WebXR skeleton; see hand_model.h.
#include "sim/hand_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.h"
#include "scenes/fingers.h"

namespace blanch::sim {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr float kMinRadiusM = 0.004f, kMaxRadiusM = 0.014f;

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", std::abs(v) < 1e-9 ? 0.0 : v);
    return b;
}
std::string fmt(Vec3 v) {
    return fmt(v.x) + " " + fmt(v.y) + " " + fmt(v.z);
}

// `v` with its component along unit `d` removed, normalised.
Vec3 orthogonal_to(Vec3 v, Vec3 d) {
    return normalize(v - d * dot(v, d));
}

float distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
    Vec3 ab = b - a;
    float t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0f, 1.0f);
    return length(p - (a + ab * t));
}

std::string webxr_finger(int f) {
    return f == 0 ? "thumb" : std::string(kFingerNames[f]) + "-finger";
}

// Skin vertices grouped by the joint that dominates their weights, in world space (rest).
std::map<std::string, std::vector<Vec3>> vertices_by_joint(const GltfAsset& asset) {
    ControlMesh mesh = skin_mesh(asset);
    std::map<std::string, std::vector<Vec3>> out;
    size_t base = 0;
    for (const GltfPrimitive& prim : asset.primitives) {
        const GltfNode& node = asset.nodes[prim.node];
        if (!prim.weights.empty() && node.skin >= 0 &&
            base + prim.positions.size() <= mesh.positions.size()) {
            const GltfSkin& skin = asset.skins[node.skin];
            for (size_t v = 0; v < prim.positions.size(); ++v) {
                const auto& w = prim.weights[v];
                int k = int(std::max_element(w.begin(), w.end()) - w.begin());
                size_t joint = prim.joints[v][k];
                if (joint < skin.joints.size())
                    out[asset.nodes[skin.joints[joint]].name].push_back(mesh.positions[base + v]);
            }
        }
        base += prim.positions.size();
    }
    return out;
}

}  // namespace

HandModel build_hand_model(const GltfAsset& asset, const JointGains& gains) {
    std::vector<std::string> names = joint_names(asset);
    std::vector<Mat4> world = joint_world_transforms(asset);
    auto pos = [&](const std::string& n) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == n) return world[i].translation_part();
        throw InputError(asset.path,
                         "the hand model needs WebXR joint '" + n + "', which the asset lacks");
    };
    // WebXR joint frames: +Y out of the back of the finger, -Z along the bone. The pad side of
    // a segment is the joint's -Y made orthogonal to the bone.
    auto pad_side = [&](const std::string& n, Vec3 bone) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == n) return orthogonal_to(-world[i].column(1), bone);
        return Vec3(0);
    };
    auto by_joint = vertices_by_joint(asset);
    // Capsule radius of the segment a -> b owned by joint `owner`: the median distance of its
    // skin vertices to the bone, clamped to a plausible finger range.
    auto radius = [&](const std::string& owner, Vec3 a, Vec3 b) {
        auto it = by_joint.find(owner);
        if (it == by_joint.end() || it->second.size() < 8) return 0.008f;
        std::vector<float> d;
        for (Vec3 p : it->second) d.push_back(distance_to_segment(p, a, b));
        std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
        return std::clamp(d[d.size() / 2], kMinRadiusM, kMaxRadiusM);
    };

    HandModel hm;
    hm.armature_kg_m2 = gains.armature_kg_m2;
    hm.wrist_m = pos("wrist");
    // Palm frame from the skeleton: across the palm toward the thumb side, along the fingers,
    // and the palm normal (the side the fingers flex to) = across x along (right hand).
    Vec3 across =
        normalize(pos("index-finger-phalanx-proximal") - pos("pinky-finger-phalanx-proximal"));
    Vec3 along = normalize(pos("middle-finger-phalanx-proximal") - hm.wrist_m);
    hm.palm_normal = normalize(cross(across, along));
    hm.radial = across;

    auto kd = [&](double kp) {
        return gains.damping_ratio * 2.0 * std::sqrt(kp * gains.armature_kg_m2);
    };
    auto hinge_xml = [&](const Hinge& h) {
        return "<joint name=\"" + h.name + "\" type=\"hinge\" axis=\"" + fmt(h.axis) +
               "\" range=\"" + fmt(h.lo_rad) + " " + fmt(h.hi_rad) + "\" damping=\"" +
               fmt(h.kd_nms_per_rad) + "\"/>";
    };
    auto add_hinge = [&](std::string& xml, const std::string& name, const std::string& body,
                         int finger, Vec3 axis, double lo_deg, double hi_deg, double kp) {
        Hinge h{name, body, finger, normalize(axis), lo_deg * kDeg, hi_deg * kDeg, kp, kd(kp)};
        xml += hinge_xml(h);
        hm.hinges.push_back(h);
    };
    auto capsule = [&](const std::string& name, Vec3 from_local, Vec3 to_local, float r) {
        return "<geom name=\"" + name + "\" class=\"hand\" type=\"capsule\" fromto=\"" +
               fmt(from_local) + " " + fmt(to_local) + "\" size=\"" + fmt(r) + "\"/>";
    };

    std::string xml = "<body name=\"wrist\" pos=\"" + fmt(hm.wrist_m) + "\">";
    // Static palm: one capsule per finger metacarpal.
    for (int f = 1; f < 5; ++f) {
        std::string m = webxr_finger(f) + "-metacarpal", p = webxr_finger(f) + "-phalanx-proximal";
        Vec3 a = pos(m), b = pos(p);
        xml += capsule(m, a - hm.wrist_m, b - hm.wrist_m, radius(m, a, b));
    }
    const char* kParts[] = {"phalanx-proximal", "phalanx-intermediate", "phalanx-distal", "tip"};
    for (int f = 1; f < 5; ++f) {
        std::string fn = webxr_finger(f);
        Vec3 parent = hm.wrist_m;
        std::string body_xml;
        const double kp[3] = {gains.mcp_kp_nm_per_rad, gains.pip_kp_nm_per_rad,
                              gains.dip_kp_nm_per_rad};
        for (int s = 0; s < 3; ++s) {
            std::string body = fn + "-" + kParts[s];
            Vec3 a = pos(body), b = pos(fn + "-" + kParts[s + 1]);
            Vec3 d = normalize(b - a);
            Vec3 pad = pad_side(body, d);
            Vec3 flex_axis = cross(d, pad);  // positive angle turns the bone toward the palm
            float r = radius(body, a, b);
            body_xml += "<body name=\"" + body + "\" pos=\"" + fmt(a - parent) + "\">";
            std::string k = kFingerNames[f];
            if (s == 0) {
                add_hinge(body_xml, k + "-mcp-abd", body, f, pad, -15, 15, gains.mcp_kp_nm_per_rad);
                add_hinge(body_xml, k + "-mcp-flex", body, f, flex_axis, -15, 90, kp[0]);
            } else {
                add_hinge(body_xml, k + (s == 1 ? "-pip" : "-dip"), body, f, flex_axis, -5,
                          s == 1 ? 105 : 80, kp[s]);
            }
            Vec3 end = b - a;
            if (s == 2) {  // the distal capsule's end cap ends at the tip joint
                end = end - d * std::min(r, 0.5f * length(end));
                Fingertip& tip = hm.tips[f];
                tip.body = body;
                tip.geom = body;
                tip.radius_m = r;
                tip.normal_local = pad;
                tip.pad_local = end * 0.6f + pad * r;
            }
            body_xml += capsule(body, Vec3(0), end, r);
            hm.moving_bodies.push_back(body);
            parent = a;
        }
        body_xml += "</body></body></body>";
        xml += body_xml;
    }
    // Thumb: CMC with flexion across the palm, palmar abduction and axial rotation (together:
    // opposition),
    // then MCP and IP flexion toward the thumb pad.
    {
        const std::string parts[4] = {"thumb-metacarpal", "thumb-phalanx-proximal",
                                      "thumb-phalanx-distal", "thumb-tip"};
        Vec3 parent = hm.wrist_m;
        std::string body_xml;
        for (int s = 0; s < 3; ++s) {
            Vec3 a = pos(parts[s]), b = pos(parts[s + 1]);
            Vec3 d = normalize(b - a);
            Vec3 pad = pad_side(parts[s], d);
            float r = radius(parts[s], a, b);
            body_xml += "<body name=\"" + parts[s] + "\" pos=\"" + fmt(a - parent) + "\">";
            if (s == 0) {
                add_hinge(body_xml, "thumb-cmc-abd", parts[s], 0,
                          cross(d, orthogonal_to(hm.palm_normal, d)), -10, 70,
                          gains.thumb_kp_nm_per_rad);
                add_hinge(body_xml, "thumb-cmc-flex", parts[s], 0,
                          cross(d, orthogonal_to(-across, d)), -20, 60, gains.thumb_kp_nm_per_rad);
                // Axial rotation (pronation) of the metacarpal, which opposition couples in.
                add_hinge(body_xml, "thumb-cmc-rot", parts[s], 0, d, -110, 30,
                          gains.thumb_kp_nm_per_rad);
            } else {
                add_hinge(body_xml, s == 1 ? "thumb-mcp" : "thumb-ip", parts[s], 0, cross(d, pad),
                          -15, s == 1 ? 60 : 80, gains.thumb_kp_nm_per_rad * (s == 1 ? 0.8 : 0.5));
            }
            Vec3 end = b - a;
            if (s == 2) {
                end = end - d * std::min(r, 0.5f * length(end));
                Fingertip& tip = hm.tips[0];
                tip.body = parts[s];
                tip.geom = parts[s];
                tip.radius_m = r;
                tip.normal_local = pad;
                tip.pad_local = end * 0.6f + pad * r;
            }
            body_xml += capsule(parts[s], Vec3(0), end, r);
            hm.moving_bodies.push_back(parts[s]);
            parent = a;
        }
        body_xml += "</body></body></body>";
        xml += body_xml;
    }
    xml += "</body>";
    hm.bodies_xml = xml;
    return hm;
}

PoseMapper::PoseMapper(const GltfAsset& asset, const std::vector<std::string>& body_names) {
    std::vector<std::string> joints = joint_names(asset);
    std::vector<Mat4> world = joint_world_transforms(asset);
    for (const std::string& j : joints) rest_[j] = joint_rest_rotation(asset, j);
    for (const std::string& b : body_names) {
        size_t j = std::find(joints.begin(), joints.end(), b) - joints.begin();
        joint_.push_back(j < joints.size() ? b : "");
        world_rest_.push_back(j < joints.size() ? decompose_trs(world[j]).rotation : Quat());
    }
}

Pose PoseMapper::pose(const std::vector<Quat>& rel) const {
    Pose pose = rest_;
    for (size_t i = 0; i < joint_.size() && i < rel.size(); ++i) {
        if (joint_[i].empty()) continue;
        // The bone frame rides on the body: local = rest_local * W^-1 q_rel W (W: the joint's
        // rest world rotation), so the joint turns by q_rel in world terms.
        Quat w = world_rest_[i];
        Quat& q = pose[joint_[i]];
        q = (q * (w.conjugate() * rel[i] * w)).normalized();
    }
    return pose;
}

}  // namespace blanch::sim
