// Runs a grasp scenario in MuJoCo (paper section 5.3 and Figures 13-14): builds the hand and
// the object, finds the reference grasp, then steps the physics with the grip controller and
// the scripted spring, sampling at the log rate: time, the total normal contact force on each
// distal phalanx (newtons, raw: the renderer's viscosity filter smooths), every joint's local
// rotation under its WebXR name, the hinge angles and the object's position.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/gltf.h"
#include "geometry/skinning.h"
#include "scenes/fingers.h"
#include "scenes/held_object.h"
#include "sim/contact_probe.h"
#include "sim/hand_model.h"
#include "sim/scenario.h"

namespace blanch::sim {

/// Physics steps one simulation may take unless the user allows more (`--max-steps`): 2e6 is
/// 2000 s at the default 1 ms step, a few hours of wall time.
constexpr long kDefaultMaxSimSteps = 2'000'000;

/// How a scenario is stepped. The physics step is the scenario's `timestep_s` shortened so
/// that a whole number of steps fits one log interval (1 / rate_hz); records are then at
/// exactly k / rate_hz, and the last one at the duration.
struct SimSchedule {
    double timestep_s = 0;
    long steps_per_record = 1;
    long steps = 0;  // duration / timestep_s, rounded
};

/// The schedule of a scenario. Throws InputError naming the scenario when the step count
/// (duration / step, or one log interval / step) exceeds `max_steps`, before anything runs.
SimSchedule simulation_schedule(const Scenario& scenario, long max_steps);

struct SimSample {
    double t_s = 0;
    double grip_n = 0;
    FingerForces forces_n{};
    FingerForces targets_n{};       // the controller's target normal force per digit
    Pose pose;                      // every joint of the asset (local rotations)
    std::vector<double> hinge_rad;  // HandModel::hinges order
    Vec3 object_m;                  // object centre
    Quat object_rotation;           // object orientation (local to world)
    FingerContacts contact{};       // per distal phalanx: CoP, spread, DIP (sim/contact_probe.h)
    ObjectContacts on_object;       // the contact forces on the object (not logged to files)
};

struct SimResult {
    std::vector<SimSample> samples;
    std::vector<std::string> hinge_names;
    std::vector<double> reference_rad;  // the reference grasp
    ObjectShape object;                 // the held object's shape (the log's header record)
    std::array<double, 5> shares{};     // each digit's target is grip * share
    ThumbTarget thumb_target = ThumbTarget::Share;
    bool force_tracking = false;
    std::optional<double> tracking_until_s;  // when the integral terms stop, if they do
    Vec3 object_start_m;
    Vec3 gravity_dir;                                   // unit
    std::optional<std::pair<double, double>> spring_s;  // when the spring pulls (s), if any
    double wall_s = 0;                                  // wall time of the stepping loop
    long steps = 0;
};

/// The log's description of the scenario's object (millimetres; MuJoCo's shapes).
ObjectShape object_shape(const ObjectSpec& object);

/// Runs `scenario` (duration, rate and seed as in the scenario) on the hand `asset`.
/// Deterministic for a given scenario and seed. Throws std::runtime_error if MuJoCo fails.
SimResult simulate(const Scenario& scenario, const GltfAsset& asset, const JointGains& gains = {},
                   long max_steps = kDefaultMaxSimSteps);

/// Per digit, the mean normal force over the samples in [t0_s, t1_s] relative to the mean
/// target there, minus 1 (-0.05: 5 % short); NaN for a digit asked for no force there, or
/// when no sample falls in the window.
std::array<double, 5> tracking_error(const SimResult& r, double t0_s, double t1_s);

/// The window the CLI reports tracking over: the last half second of the longest run of
/// records at one grip while tracking (before `tracking_until_s`; the higher grip on a tie):
/// grip-ramp's plateau, not its release.
std::pair<double, double> tracking_window(const SimResult& r);

/// Distance the object's centre fell along gravity between the first and last sample (m).
double object_drop_m(const SimResult& r);

}  // namespace blanch::sim
