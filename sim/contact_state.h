// The contact state of each distal phalanx from MuJoCo's contacts (issue 14, Part B
// "Simulate"; the paper's section 4.4 and 7.1: centre of pressure, contact spread, distal joint
// angle): the total normal force; the centre of pressure, the force-weighted mean of the
// contact points, in the pad frame (millimetres; origin the pad centre, x across the finger
// along the DIP flexion axis, y along the bone toward the tip, z out of the pad); the spread,
// the RMS radius of the pressure distribution; and the DIP (thumb: IP) flexion in degrees.
// Spread: MuJoCo gives a soft contact one point (or a few) with a penetration depth d; a
// capsule of radius R pressed by d touches over a disc of radius a = sqrt(2 R d) (Hertz),
// whose elliptical pressure has RMS radius a sqrt(2/5). The spread is the root of that
// squared plus the force-weighted variance of the contact points about the CoP.
#pragma once
#include <array>

#include "sim/hand_model.h"
#include "sim/mujoco_world.h"

namespace blanch::sim {

struct DigitContact {
    double force_n = 0;
    double cop_mm[2] = {0, 0};  // pad frame x (across), y (along the bone)
    double spread_mm = 0;
    double dip_deg = 0;
    bool touching = false;  // any contact with the object
};

/// Pad frames and joint addresses of the five distal phalanges of a world.
class ContactProbe {
  public:
    ContactProbe(const HandModel& hand, const World& world);
    /// Per digit (thumb .. pinky), from the solved contacts (after mj_step2).
    std::array<DigitContact, 5> measure(const World& world) const;

  private:
    const HandModel& hand_;
    std::array<int, 5> body_{}, geom_{}, dip_qpos_{};
    std::array<Vec3, 5> axis_x_{}, axis_y_{};  // pad tangents in the distal body frame
    int object_geom_ = -1;
};

}  // namespace blanch::sim
