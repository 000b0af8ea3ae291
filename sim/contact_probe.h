// The contact state of each distal phalanx from MuJoCo's contacts (the
// paper's sections 4.4 and 7.1: centre of pressure, contact spread, distal joint
// angle): the total normal force; the centre of pressure, the force-weighted mean of the
// contact points, in the pad frame of domain/contact_state.h (millimetres; origin the pad
// centre, x across the pad toward the radial side, along the DIP flexion axis, y along the
// bone toward the tip, z out of the pad); the spread,
// the RMS radius of the pressure distribution; and the DIP (thumb: IP) flexion in degrees.
// Spread: MuJoCo gives a soft contact one point (or a few) with a penetration depth d; a
// capsule of radius R pressed by d touches over a disc of radius a = sqrt(2 R d) (Hertz),
// whose elliptical pressure has RMS radius a sqrt(2/5). The spread is the root of that
// squared plus the force-weighted variance of the contact points about the CoP.
#pragma once
#include <array>
#include <vector>

#include "domain/contact_state.h"
#include "sim/hand_model.h"
#include "sim/mujoco_world.h"

namespace blanch::sim {

/// The contact forces on the held object (world frame, newtons on the object): each distal
/// phalanx's total (normal and friction) with its force-weighted point of application, and
/// the rest of the hand's (proximal phalanges, palm) summed. With the object's weight and any
/// spring they are every force on it, so a test can check its statics.
struct ObjectContacts {
    std::array<Vec3, 5> distal_force_n{};
    std::array<Vec3, 5> distal_point_m{};  // zero where the phalanx does not touch
    Vec3 other_force_n{0, 0, 0};
};

/// Pad frames and joint addresses of the five distal phalanges of a world.
class ContactProbe {
  public:
    ContactProbe(const HandModel& hand, const World& world);
    /// Per digit (thumb .. pinky), from the solved contacts (after mj_step2): the force and
    /// the DIP angle always, the CoP and spread (kContactCop, kContactSpread) while the
    /// phalanx touches the object with a positive force. The DIP angle is read from
    /// `hinge_rad` (HandModel::hinges order): the angles of the instant the contacts describe,
    /// which mj_step2 has already advanced in qpos.
    FingerContacts measure(const World& world, const std::vector<double>& hinge_rad) const;
    /// The forces every hand contact applies on the object (after mj_step2).
    ObjectContacts object_forces(const World& world) const;

  private:
    const HandModel& hand_;
    std::array<int, 5> body_{}, geom_{};
    std::array<size_t, 5> dip_hinge_{};
    std::array<Vec3, 5> axis_x_{}, axis_y_{};  // pad tangents in the distal body frame
    int object_geom_ = -1;
};

}  // namespace blanch::sim
