// A grasp scenario (paper section 5.3, Figures 13 and 14): the object in the hand, the grip
// strength schedule, an optional scripted spring pulling the object, duration, log rate, seed.
// Read from a small JSON file (scenes/scenarios/*.json; format in docs/simulation.md).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/vec.h"

namespace blanch::sim {

struct ObjectSpec {
    enum class Type { Box, Cylinder };
    Type type = Type::Box;
    // Box: full edge lengths x, y, z. Cylinder: diameter, height (axis along its local z).
    std::vector<double> size_m = {0.05, 0.03, 0.05};
    double mass_kg = 0.1;
    double friction = 1.0;  // Coulomb coefficient of the skin-object contact
    // Offset of the centre from its default place in the grasp frame (metres; x along the grip
    // axis from the finger pads to the thumb, y up against gravity, z across the fingers) and
    // orientation relative to that frame (x, y, z, w). Default place: between the thumb and
    // finger pads; a box hangs with its top face 1 mm below the pads.
    Vec3 offset_m{0, 0, 0};
    std::array<double, 4> rotation_xyzw = {0, 0, 0, 1};
};

/// A spring from a point on the object to an anchor that moves linearly from the point's
/// start position by `pull_m` over [start_s, end_s] and then stays (the paper's mouse spring).
struct SpringSpec {
    double start_s = 0, end_s = 0;
    double stiffness_n_per_m = 0, damping_ns_per_m = 0;
    Vec3 attach_local_m{0, 0, 0};  // on the object, in its frame
    Vec3 pull_m{0, 0, 0};          // anchor travel, world axes
};

/// Default share of the grip g per digit (thumb .. pinky): the thumb opposes the four fingers.
/// How the thumb's target normal force is set (grip_controller.h).
enum class ThumbTarget { Share, Balance };

constexpr std::array<double, 5> kGripShare = {1.0, 0.35, 0.30, 0.20, 0.15};

struct Scenario {
    std::string path;  // for messages
    ObjectSpec object;
    // Grip strength keys (time s, grip N: desired normal force of the thumb; the fingers
    // share it), linearly interpolated, held constant outside.
    std::vector<std::pair<double, double>> grip = {{0.0, 2.0}};
    // Each digit's target normal force is grip * share ("shares": {finger: share}; a finger the
    // object does not reach is given 0 and the others take its part).
    std::array<double, 5> shares = kGripShare;
    // "force_tracking": the fingers' integral force terms (grip_controller.h) are on, so each
    // pressing finger's normal force settles on grip * share; off, the PD controller alone.
    bool force_tracking = false;
    // "thumb_target": "share" (grip * the thumb's share) or "balance" (the force balancing
    // the fingers' targets along the thumb's normal; grip_controller.h).
    ThumbTarget thumb_target = ThumbTarget::Share;
    // "tracking_until_s": from this time on the integral terms hold their corrections, so the
    // grasp answers a later perturbation (the spring) with its compliance alone, as a hand
    // that has not yet reacted does; the targets stay logged.
    std::optional<double> tracking_until_s;
    std::optional<SpringSpec> spring;
    double duration_s = 5.0;
    double rate_hz = 100.0;
    double timestep_s = 0.001;
    double gravity_m_s2 = 9.81;  // along -Y (the glTF up axis), the hand hanging fingers down
    unsigned seed = 1;
    double jitter_m = 0.0002;  // seeded perturbation of the object's start position

    double grip_at(double t_s) const;
};

/// Parses scenario JSON text as if it were the file `path`. Throws InputError(path, what) for
/// malformed JSON, an unknown key (named with its path, e.g. "object.colour"), a wrong type,
/// an unknown object type, a negative or zero mass, non-positive sizes, duration or rate.
Scenario parse_scenario(const std::string& text, const std::string& path);
Scenario load_scenario(const std::string& path);

}  // namespace blanch::sim
