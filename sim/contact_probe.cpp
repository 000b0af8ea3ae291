// Per-phalanx contact state from MuJoCo contacts; see contact_probe.h.
#include "sim/contact_probe.h"

#include <algorithm>
#include <cmath>

#include "scenes/fingers.h"

namespace blanch::sim {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

}  // namespace

ContactProbe::ContactProbe(const HandModel& hand, const World& world) : hand_(hand) {
    object_geom_ = world.id(mjOBJ_GEOM, "object");
    for (int f = 0; f < 5; ++f) {
        const Fingertip& tip = hand.tips[size_t(f)];
        body_[size_t(f)] = world.id(mjOBJ_BODY, tip.body);
        geom_[size_t(f)] = world.id(mjOBJ_GEOM, tip.geom);
        const std::string dip = f == 0 ? "thumb-ip" : std::string(kFingerNames[f]) + "-dip";
        Vec3 axis(1, 0, 0);
        for (size_t h = 0; h < hand.hinges.size(); ++h)
            if (hand.hinges[h].name == dip) {
                axis = hand.hinges[h].axis;
                dip_hinge_[size_t(f)] = h;
            }
        // Body frames are world-aligned at rest, so the hinge's rest world axis is its body
        // axis. x: the flexion axis made tangent to the pad; y = z x x (toward the tip).
        const Vec3 n = normalize(tip.normal_local);
        Vec3 x = axis - n * dot(axis, n);
        x = length(x) > 1e-6f ? normalize(x) : normalize(cross(n, Vec3(0, 1, 0)));
        if (dot(x, hand.radial) < 0) x = -x;  // toward the radial (thumb) side
        axis_x_[size_t(f)] = x;
        axis_y_[size_t(f)] = cross(n, x);
    }
}

FingerContacts ContactProbe::measure(const World& world,
                                     const std::vector<double>& hinge_rad) const {
    const mjModel* m = world.m();
    const mjData* d = world.d();
    FingerContacts out{};
    for (size_t f = 0; f < 5; ++f) {
        const int b = body_[f];
        const mjtNum* R = d->xmat + 9 * b;
        // Pad frame in world: origin, tangents.
        auto to_world = [&](Vec3 v) {
            return Vec3(float(R[0] * v.x + R[1] * v.y + R[2] * v.z),
                        float(R[3] * v.x + R[4] * v.y + R[5] * v.z),
                        float(R[6] * v.x + R[7] * v.y + R[8] * v.z));
        };
        const Vec3 origin =
            to_world(hand_.tips[f].pad_local) +
            Vec3(float(d->xpos[3 * b]), float(d->xpos[3 * b + 1]), float(d->xpos[3 * b + 2]));
        const Vec3 ex = to_world(axis_x_[f]), ey = to_world(axis_y_[f]);
        double w = 0, sx = 0, sy = 0, sxx = 0, syy = 0, hertz = 0;
        for (int c = 0; c < d->ncon; ++c) {
            const mjContact& con = d->contact[c];
            bool mine = (con.geom1 == geom_[f] && con.geom2 == object_geom_) ||
                        (con.geom2 == geom_[f] && con.geom1 == object_geom_);
            if (!mine) continue;
            mjtNum fr[6];
            mj_contactForce(m, d, c, fr);
            const double fn = std::max(0.0, double(fr[0]));
            const Vec3 p = Vec3(float(con.pos[0]), float(con.pos[1]), float(con.pos[2])) - origin;
            const double x = 1000.0 * dot(p, ex), y = 1000.0 * dot(p, ey);
            // Penetration depth (dist < 0 overlaps) and the Hertz disc of the capsule.
            const double depth_mm = std::max(0.0, -1000.0 * double(con.dist));
            const double a_mm = std::sqrt(2.0 * 1000.0 * hand_.tips[f].radius_m * depth_mm);
            w += fn;
            sx += fn * x;
            sy += fn * y;
            sxx += fn * x * x;
            syy += fn * y * y;
            hertz += fn * 0.4 * a_mm * a_mm;  // (a sqrt(2/5))^2
        }
        out[f].force_n = w;
        out[f].fields = kContactForce | kContactDip;
        if (w > 0) {
            const double cx = sx / w, cy = sy / w;
            out[f].cop_mm = {std::clamp(cx, -kMaxContactCopMm, kMaxContactCopMm),
                             std::clamp(cy, -kMaxContactCopMm, kMaxContactCopMm)};
            const double var = std::max(0.0, sxx / w - cx * cx) + std::max(0.0, syy / w - cy * cy);
            out[f].spread_mm = std::min(std::sqrt(var + hertz / w), kMaxContactSpreadMm);
            out[f].fields |= kContactCop | kContactSpread;
        }
        out[f].dip_deg = std::clamp(hinge_rad.at(dip_hinge_[f]) * kRadToDeg, kMinContactDipDeg,
                                    kMaxContactDipDeg);
    }
    return out;
}

ObjectContacts ContactProbe::object_forces(const World& world) const {
    const mjModel* m = world.m();
    const mjData* d = world.d();
    ObjectContacts out;
    std::array<double, 5> weight{};
    for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        if (con.geom1 != object_geom_ && con.geom2 != object_geom_) continue;
        mjtNum fr[6];
        mj_contactForce(m, d, c, fr);
        // The force in the contact frame acts on geom2 (the frame's normal points from geom1
        // to geom2); its rows are the frame's axes in world coordinates.
        Vec3 f(0);
        for (int k = 0; k < 3; ++k)
            f += Vec3(float(con.frame[3 * k]), float(con.frame[3 * k + 1]),
                      float(con.frame[3 * k + 2])) *
                 float(fr[k]);
        const int hand_geom = con.geom1 == object_geom_ ? con.geom2 : con.geom1;
        if (con.geom1 == object_geom_) f = -f;
        const Vec3 p(float(con.pos[0]), float(con.pos[1]), float(con.pos[2]));
        size_t digit = 5;
        for (size_t k = 0; k < 5; ++k)
            if (geom_[k] == hand_geom) digit = k;
        if (digit == 5) {
            out.other_force_n += f;
            continue;
        }
        out.distal_force_n[digit] += f;
        const double w = std::max(0.0, double(fr[0]));
        out.distal_point_m[digit] += p * float(w);
        weight[digit] += w;
    }
    for (size_t k = 0; k < 5; ++k)
        out.distal_point_m[k] =
            weight[k] > 0 ? out.distal_point_m[k] / float(weight[k]) : Vec3(0, 0, 0);
    return out;
}

}  // namespace blanch::sim
