// The simulation loop; see simulate.h.
#include "sim/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "core/error.h"
#include "sim/grip_controller.h"
#include "sim/mujoco_world.h"
#include "sim/reference_grasp.h"

namespace blanch::sim {

namespace {

Quat from_mj(const mjtNum* q) {
    return Quat(float(q[1]), float(q[2]), float(q[3]), float(q[0]));
}

// The scripted spring of Figure 14: anchor moving from the attach point's start position.
void apply_spring(const SpringSpec& s, const World& w, int body, Vec3 start_m, double t) {
    if (t < s.start_s) return;
    const mjModel* m = w.m();
    mjData* d = w.d();
    double u =
        s.end_s > s.start_s ? std::clamp((t - s.start_s) / (s.end_s - s.start_s), 0.0, 1.0) : 1.0;
    Vec3 anchor = start_m + s.pull_m * float(u);
    const mjtNum* R = d->xmat + 9 * body;
    const Vec3 a = s.attach_local_m;
    mjtNum p[3];
    for (int i = 0; i < 3; ++i)
        p[i] = d->xpos[3 * body + i] + R[3 * i] * a.x + R[3 * i + 1] * a.y + R[3 * i + 2] * a.z;
    std::vector<mjtNum> jacp(3 * size_t(m->nv));
    mj_jac(m, d, jacp.data(), nullptr, p, body);
    mjtNum force[3], torque[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
        mjtNum v = 0;
        for (int k = 0; k < m->nv; ++k) v += jacp[i * m->nv + k] * d->qvel[k];
        force[i] = s.stiffness_n_per_m * (anchor[i] - p[i]) - s.damping_ns_per_m * v;
    }
    mj_applyFT(m, d, force, torque, p, body, d->qfrc_applied);
}

}  // namespace

ObjectShape object_shape(const ObjectSpec& o) {
    ObjectShape s;
    if (o.type == ObjectSpec::Type::Box) {
        s.type = ObjectShape::Type::Box;
        s.size_mm = Vec3(float(o.size_m[0]), float(o.size_m[1]), float(o.size_m[2])) * 1000.0f;
    } else {
        s.type = ObjectShape::Type::Cylinder;
        s.radius_mm = float(500 * o.size_m[0]);
        s.height_mm = float(1000 * o.size_m[1]);
    }
    return s;
}

SimSchedule simulation_schedule(const Scenario& sc, long max_steps) {
    if (!(sc.duration_s > 0) || !(sc.rate_hz > 0) || !(sc.timestep_s > 0) ||
        !std::isfinite(sc.duration_s) || !std::isfinite(sc.rate_hz) ||
        !std::isfinite(sc.timestep_s))
        throw InputError(sc.path, "duration, rate and time step must be finite and positive");
    SimSchedule k;
    const double interval = 1.0 / sc.rate_hz;
    const double per = std::ceil(interval / sc.timestep_s - 1e-9);
    const double steps = std::round(sc.duration_s / interval * per);
    auto fmt = [](double x) {
        char b[32];
        std::snprintf(b, sizeof b, "%g", x);
        return std::string(b);
    };
    if (!(per <= double(max_steps)) || !(steps <= double(max_steps)))
        throw InputError(sc.path, "the simulation needs " + fmt(std::max(per, steps)) +
                                      " steps (duration " + fmt(sc.duration_s) + " s, log rate " +
                                      fmt(sc.rate_hz) + " Hz, time step <= " + fmt(sc.timestep_s) +
                                      " s); the limit is " + fmt(double(max_steps)) +
                                      " (--max-steps)");
    k.steps_per_record = long(std::max(per, 1.0));
    k.timestep_s = interval / double(k.steps_per_record);
    k.steps = std::max(1L, long(steps));
    return k;
}

SimResult simulate(const Scenario& sc, const GltfAsset& asset, const JointGains& gains,
                   long max_steps) {
    const SimSchedule schedule = simulation_schedule(sc, max_steps);
    HandModel hand = build_hand_model(asset, gains);
    WorldOptions opt;
    opt.timestep_s = schedule.timestep_s;
    opt.object_position_m = Vec3(-1, 0, 0);  // out of the way while the grasp is designed
    GraspFrame frame;
    {
        World probe(world_xml(hand, sc.object, opt));
        frame = place_object(hand, probe, sc.object);
    }
    std::mt19937 rng(sc.seed);
    std::uniform_real_distribution<double> jitter(-sc.jitter_m, sc.jitter_m);
    Vec3 start = frame.centre_m;
    for (int i = 0; i < 3; ++i) start[i] += float(jitter(rng));
    opt.object_position_m = start;
    opt.object_rotation_wxyz = frame.rotation_wxyz;
    opt.gravity_m_s2 = frame.down * float(sc.gravity_m_s2);
    World w(world_xml(hand, sc.object, opt));
    std::vector<double> ref = reference_grasp(hand, w, frame.preshape_rad);
    mj_resetData(w.m(), w.d());
    set_hand_qpos(hand, w, ref);
    mj_forward(w.m(), w.d());
    GripController ctl(hand, w, ref, sc.shares,
                       sc.force_tracking ? GripController::kForceGainPerS : 0.0, sc.thumb_target);
    ContactProbe probe(hand, w);
    PoseMapper mapper(asset, hand.moving_bodies);

    SimResult r;
    for (const Hinge& h : hand.hinges) r.hinge_names.push_back(h.name);
    r.reference_rad = ref;
    r.object = object_shape(sc.object);
    r.shares = sc.shares;
    r.thumb_target = sc.thumb_target;
    r.force_tracking = sc.force_tracking;
    r.tracking_until_s = sc.tracking_until_s;
    r.object_start_m = start;
    r.gravity_dir = frame.down;
    if (sc.spring) r.spring_s = std::make_pair(sc.spring->start_s, sc.spring->end_s);
    const mjModel* m = w.m();
    mjData* d = w.d();
    const int object_body = w.id(mjOBJ_BODY, "object");
    std::vector<int> moving_body, parent_body;
    for (const std::string& b : hand.moving_bodies) {
        moving_body.push_back(w.id(mjOBJ_BODY, b));
        parent_body.push_back(m->body_parentid[moving_body.back()]);
    }
    Vec3 spring_start(0);
    if (sc.spring) {
        const Vec3 a = sc.spring->attach_local_m;
        const mjtNum* R = d->xmat + 9 * object_body;
        for (int i = 0; i < 3; ++i)
            spring_start[i] = float(d->xpos[3 * object_body + i] + R[3 * i] * a.x +
                                    R[3 * i + 1] * a.y + R[3 * i + 2] * a.z);
    }

    const long steps = schedule.steps, log_every = schedule.steps_per_record;
    const double dt = schedule.timestep_s;
    auto t0 = std::chrono::steady_clock::now();
    for (long step = 0; step <= steps; ++step) {
        const double t = double(step) * dt;
        const double grip = sc.grip_at(t);
        mj_step1(m, d);  // kinematics and collision at time t
        mju_zero(d->qfrc_applied, m->nv);
        const FingerForces target = ctl.targets(w, grip);
        ctl.apply(w, target);
        if (sc.spring) apply_spring(*sc.spring, w, object_body, spring_start, t);
        // Sample this state before integrating: mj_step2 solves the contact forces at time t
        // and advances qpos, leaving d->contact, efc_force and xquat at time t.
        std::vector<double> hinge(hand.hinges.size());
        // Every record interval, and the last step (the duration, when it is not a whole
        // number of intervals).
        bool log = step % log_every == 0 || step == steps;
        if (log)
            for (size_t h = 0; h < hinge.size(); ++h) hinge[h] = d->qpos[ctl.qpos_address(h)];
        mj_step2(m, d);
        const FingerForces measured = ctl.measured_forces(w);
        if (!sc.tracking_until_s || t < *sc.tracking_until_s) ctl.track(measured, target, dt);
        if (!log) continue;
        SimSample s;
        // k / rate exactly on the grid (1.0 at 300 Hz, not 300 * (1/300) rounded).
        s.t_s = step % log_every == 0 ? double(step / log_every) / sc.rate_hz : t;
        s.grip_n = grip;
        s.forces_n = measured;
        s.targets_n = target;
        s.contact = probe.measure(w, hinge);
        s.on_object = probe.object_forces(w);
        std::vector<Quat> rel;
        for (size_t b = 0; b < moving_body.size(); ++b)
            rel.push_back((from_mj(d->xquat + 4 * parent_body[b]).conjugate() *
                           from_mj(d->xquat + 4 * moving_body[b]))
                              .normalized());
        s.pose = mapper.pose(rel);
        s.hinge_rad = hinge;
        s.object_m = Vec3(float(d->xpos[3 * object_body]), float(d->xpos[3 * object_body + 1]),
                          float(d->xpos[3 * object_body + 2]));
        s.object_rotation = from_mj(d->xquat + 4 * object_body).normalized();
        r.samples.push_back(std::move(s));
    }
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.steps = steps + 1;
    return r;
}

std::array<double, 5> tracking_error(const SimResult& r, double t0_s, double t1_s) {
    std::array<double, 5> force{}, target{}, out{};
    int n = 0;
    for (const SimSample& s : r.samples)
        if (s.t_s >= t0_s && s.t_s <= t1_s) {
            for (size_t f = 0; f < 5; ++f) force[f] += s.forces_n[f], target[f] += s.targets_n[f];
            ++n;
        }
    for (size_t f = 0; f < 5; ++f)
        out[f] = n > 0 && target[f] > 0 ? force[f] / target[f] - 1
                                        : std::numeric_limits<double>::quiet_NaN();
    return out;
}

std::pair<double, double> tracking_window(const SimResult& r) {
    if (r.samples.empty()) return {0, 0};
    const double until = r.tracking_until_s.value_or(r.samples.back().t_s);
    // The longest run of records at one grip while tracking (the higher grip on a tie).
    double best_t0 = 0, best_t1 = -1, best_grip = -1;
    for (size_t i = 0; i < r.samples.size();) {
        size_t j = i;
        while (j + 1 < r.samples.size() && r.samples[j + 1].grip_n == r.samples[i].grip_n &&
               r.samples[j + 1].t_s <= until)
            ++j;
        const double t0 = r.samples[i].t_s, t1 = std::min(r.samples[j].t_s, until);
        const double len = t1 - t0, best = best_t1 - best_t0;
        if (t0 <= until &&
            (len > best + 1e-9 || (len > best - 1e-9 && r.samples[i].grip_n > best_grip))) {
            best_t0 = t0, best_t1 = t1, best_grip = r.samples[i].grip_n;
        }
        i = j + 1;
    }
    if (best_t1 < best_t0) best_t0 = best_t1 = until;
    return {std::max(best_t0, best_t1 - 0.5), best_t1};
}

double object_drop_m(const SimResult& r) {
    if (r.samples.empty()) return 0;
    return dot(r.samples.back().object_m - r.samples.front().object_m, r.gravity_dir);
}

}  // namespace blanch::sim
