// PD + Jacobian-transpose grip controller; see grip_controller.h.
#include "sim/grip_controller.h"

#include <algorithm>

namespace blanch::sim {

namespace {

Vec3 to_world(const mjData* d, int body, Vec3 local, bool point) {
    const mjtNum* R = d->xmat + 9 * body;
    Vec3 r(float(R[0] * local.x + R[1] * local.y + R[2] * local.z),
           float(R[3] * local.x + R[4] * local.y + R[5] * local.z),
           float(R[6] * local.x + R[7] * local.y + R[8] * local.z));
    if (point)
        r += Vec3(float(d->xpos[3 * body]), float(d->xpos[3 * body + 1]),
                  float(d->xpos[3 * body + 2]));
    return r;
}

}  // namespace

GripController::GripController(const HandModel& hand, const World& world,
                               std::vector<double> reference, const std::array<double, 5>& shares,
                               double force_gain_per_s, ThumbTarget thumb_target)
    : hand_(hand),
      reference_(std::move(reference)),
      shares_(shares),
      gain_per_s_(force_gain_per_s),
      thumb_target_(thumb_target) {
    for (const Hinge& h : hand.hinges) {
        int j = world.id(mjOBJ_JOINT, h.name);
        qpos_adr_.push_back(world.m()->jnt_qposadr[j]);
        dof_adr_.push_back(world.m()->jnt_dofadr[j]);
    }
    for (int f = 0; f < 5; ++f) {
        tip_body_[f] = world.id(mjOBJ_BODY, hand.tips[f].body);
        tip_geom_[f] = world.id(mjOBJ_GEOM, hand.tips[f].geom);
    }
    object_geom_ = world.id(mjOBJ_GEOM, "object");
}

Vec3 GripController::force_point(const World& world, int f) const {
    const mjData* d = world.d();
    Vec3 sum(0);
    int n = 0;
    for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        if ((con.geom1 == tip_geom_[f] && con.geom2 == object_geom_) ||
            (con.geom2 == tip_geom_[f] && con.geom1 == object_geom_)) {
            sum += Vec3(float(con.pos[0]), float(con.pos[1]), float(con.pos[2]));
            ++n;
        }
    }
    if (n > 0) return sum / float(n);
    return to_world(d, tip_body_[f], hand_.tips[f].pad_local, true);
}

Vec3 GripController::force_direction(const World& world, int f) const {
    // The object's surface normal at the digit's contacts (MuJoCo's contact frame row 0 points
    // from geom1 to geom2), so opposing digits push along one line; the pad normal otherwise.
    const mjData* d = world.d();
    Vec3 sum(0);
    for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        float sign = con.geom1 == tip_geom_[f] && con.geom2 == object_geom_   ? 1.0f
                     : con.geom2 == tip_geom_[f] && con.geom1 == object_geom_ ? -1.0f
                                                                              : 0.0f;
        sum += Vec3(float(con.frame[0]), float(con.frame[1]), float(con.frame[2])) * sign;
    }
    if (length(sum) > 0.5f) return normalize(sum);
    return normalize(to_world(d, tip_body_[f], hand_.tips[f].normal_local, false));
}

std::vector<double> GripController::grip_torques(const World& world,
                                                 const FingerForces& target) const {
    const mjModel* m = world.m();
    const mjData* d = world.d();
    std::vector<double> tau(hand_.hinges.size(), 0.0);
    if (std::all_of(target.begin(), target.end(), [](double t) { return t <= 0; })) return tau;
    std::vector<mjtNum> jacp(3 * size_t(m->nv));
    for (int f = 0; f < 5; ++f) {
        Vec3 p = force_point(world, f), n = force_direction(world, f) * float(command_n(f, target));
        mjtNum point[3] = {p.x, p.y, p.z};
        mj_jac(m, d, jacp.data(), nullptr, point, tip_body_[f]);
        for (size_t h = 0; h < hand_.hinges.size(); ++h) {
            int v = dof_adr_[h];
            tau[h] += jacp[v] * n.x + jacp[m->nv + v] * n.y + jacp[2 * m->nv + v] * n.z;
        }
    }
    return tau;
}

FingerForces GripController::measured_forces(const World& world) const {
    FingerForces out{};
    const mjData* d = world.d();
    for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        for (int f = 0; f < 5; ++f)
            if ((con.geom1 == tip_geom_[f] && con.geom2 == object_geom_) ||
                (con.geom2 == tip_geom_[f] && con.geom1 == object_geom_)) {
                mjtNum fr[6];
                mj_contactForce(world.m(), d, c, fr);
                out[size_t(f)] += std::max(0.0, double(fr[0]));
            }
    }
    return out;
}

FingerForces GripController::targets(const World& world, double grip_n) const {
    FingerForces t{};
    for (size_t f = 0; f < 5; ++f) t[f] = grip_n * shares_[f];
    if (thumb_target_ == ThumbTarget::Balance && grip_n > 0) {
        const Vec3 thumb = force_direction(world, 0);
        t[0] = 0;
        for (int f = 1; f < 5; ++f)
            t[0] += t[size_t(f)] * std::max(0.0, -double(dot(force_direction(world, f), thumb)));
    }
    return t;
}

void GripController::track(const FingerForces& measured, const FingerForces& target, double dt_s) {
    // The thumb is tracked only when its target balances the fingers' (header).
    for (size_t f = thumb_target_ == ThumbTarget::Balance ? 0 : 1; f < 5; ++f) {
        if (measured[f] <= 0 || target[f] <= 0) continue;  // not touching: no wind-up
        double& c = correction_n_[f];
        c += gain_per_s_ * dt_s * (target[f] - measured[f]);
        c = std::clamp(c, -target[f], 2 * target[f] + 1.0);
    }
}

double GripController::command_n(int f, const FingerForces& target) const {
    if (target[size_t(f)] <= 0) return 0;
    return std::max(0.0, target[size_t(f)] + correction_n_[size_t(f)]);
}

std::vector<double> GripController::shifted_reference(const World& world,
                                                      const FingerForces& target) const {
    std::vector<double> tau = grip_torques(world, target), q = reference_;
    for (size_t h = 0; h < q.size(); ++h) q[h] += tau[h] / hand_.hinges[h].kp_nm_per_rad;
    return q;
}

void GripController::apply(World& world, const FingerForces& target) const {
    std::vector<double> q_ref = shifted_reference(world, target);
    for (size_t h = 0; h < q_ref.size(); ++h)
        world.d()->qfrc_applied[dof_adr_[h]] =
            hand_.hinges[h].kp_nm_per_rad * (q_ref[h] - world.d()->qpos[qpos_adr_[h]]);
}

}  // namespace blanch::sim
