// `blanch simulate [SCENARIO] -o LOG.jsonl`: the grasp simulation of the paper's section 5.3 on
// MuJoCo (sim/), writing the JSON Lines force trace that `blanch trace` renders, and a plot of
// forces and joint angles beside it (LOG.png). Built only with MuJoCo (BLANCH_HAVE_MUJOCO).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/data_dir.h"
#include "cli/render_setup.h"
#include "core/error.h"
#include "scenes/force_trace.h"

#ifdef BLANCH_HAVE_MUJOCO
#include "geometry/gltf.h"
#include "sim/force_plot.h"
#include "sim/log_writer.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#endif

namespace blanch::cli {

namespace {

std::string fixed2(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}

std::string signed_percent(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%+.1f %%", 100 * v);
    return b;
}

}  // namespace

int cmd_simulate(const Args& args) {
    std::string scenario_path, output;
    double duration = -1, rate = -1;
    int seed = -1;
    double max_steps = 2e6;  // sim::kDefaultMaxSimSteps (sim/ may not be built)
    bool quiet = false;
    ArgParser p(
        "simulate",
        "Simulates a hand grasping an object in MuJoCo with the paper's grip controller (PD\n"
        "toward a reference grasp plus Jacobian-transpose fingertip forces) and writes the\n"
        "force trace and a plot LOG.png beside it. The extension of LOG picks the format:\n"
        ".jsonl JSON Lines (time, distal-phalanx normal forces and contact state, joint\n"
        "rotations, the held object), .csv the forces only (time_s,thumb,...,pinky). Default "
        "scenario: the data folder's scenarios/grip-ramp.json\n"
        "(scenes/scenarios/ in the source tree).");
    p.positional("SCENARIO",
                 "scenario file (JSON); default: the data folder's "
                 "scenarios/grip-ramp.json",
                 &scenario_path, false);
    p.option("-o,--output", "LOG.jsonl",
             "the trace to write, .jsonl or .csv (and LOG.png beside it)", &output);
    p.require("-o");
    p.option("--duration", "S", "simulated seconds (default: the scenario's)", &duration);
    p.option("--rate", "HZ", "log records per second (default: the scenario's, 100)", &rate);
    p.option("--seed", "N", "seed of the object's start jitter (default: the scenario's)", &seed);
    p.option("--max-steps", "N",
             "refuse a simulation of more physics steps than N (default 2000000: 2000 s at 1 ms)",
             &max_steps);
    p.flag("-q,--quiet", "no summary on stdout", &quiet);
    if (!p.parse(args)) return 0;
    if (p.given("--duration") && !(duration > 0 && std::isfinite(duration)))
        throw UsageError("--duration must be positive and finite");
    if (p.given("--rate") && !(rate > 0 && std::isfinite(rate)))
        throw UsageError("--rate must be positive and finite");
    if (!(max_steps >= 1 && max_steps <= 1e15)) throw UsageError("--max-steps must be 1..1e15");
    if (p.given("--seed") && seed < 0) throw UsageError("--seed must be >= 0");
    if (!trace_format_of_extension(output))
        throw UsageError("-o " + output +
                         ": the extension names no trace format; use .jsonl (JSON Lines, with "
                         "poses and contacts) or .csv (forces only)");
#ifndef BLANCH_HAVE_MUJOCO
    (void)quiet;
    throw std::runtime_error("blanch was built without MuJoCo: install libmujoco-dev and rebuild");
#else
    if (scenario_path.empty()) scenario_path = data_path("scenarios/grip-ramp.json");
    sim::Scenario sc = sim::load_scenario(scenario_path);
    if (duration > 0) sc.duration_s = duration;
    if (rate > 0) sc.rate_hz = rate;
    if (seed >= 0) sc.seed = unsigned(seed);
    GltfAsset asset = load_gltf(data_path("assets/hand/right.glb"));
    sim::simulation_schedule(sc,
                             long(max_steps));  // refuse an oversized run before building anything
    sim::SimResult r = sim::simulate(sc, asset, {}, long(max_steps));
    sim::write_trace(output, r);
    std::filesystem::path plot = std::filesystem::path(output).replace_extension(".png");
    sim::write_simulation_plot(plot.string(), r,
                               std::filesystem::path(scenario_path).stem().string());
    if (!quiet) {
        double peak[5] = {0, 0, 0, 0, 0};
        for (const auto& s : r.samples)
            for (int f = 0; f < 5; ++f) peak[f] = std::max(peak[f], s.forces_n[f]);
        std::printf(
            "simulated %.2f s (%ld steps) in %.2f s wall (%.1fx real time); %zu records -> %s, "
            "plot %s\n",
            sc.duration_s, r.steps, r.wall_s, sc.duration_s / std::max(r.wall_s, 1e-9),
            r.samples.size(), output.c_str(), plot.string().c_str());
        std::printf(
            "peak forces (N): thumb %.2f index %.2f middle %.2f ring %.2f pinky %.2f; object "
            "dropped %.1f mm\n",
            peak[0], peak[1], peak[2], peak[3], peak[4], 1000 * sim::object_drop_m(r));
        std::printf("targets: grip x share, %s index %.2f middle %.2f ring %.2f pinky %.2f\n",
                    r.thumb_target == sim::ThumbTarget::Balance
                        ? "thumb: the balance of the fingers' along its normal,"
                        : ("thumb " + fixed2(r.shares[0])).c_str(),
                    r.shares[1], r.shares[2], r.shares[3], r.shares[4]);
        if (r.force_tracking) {
            const auto [t0, t1] = sim::tracking_window(r);
            const std::array<double, 5> e = sim::tracking_error(r, t0, t1);
            std::string line;
            for (size_t f = 0; f < 5; ++f)
                if (std::isfinite(e[f]))
                    line += std::string(line.empty() ? "" : ", ") + kFingerNames[f] + " " +
                            signed_percent(e[f]);
            std::printf("force tracking%s: %.2f-%.2f s, force against target: %s\n",
                        r.tracking_until_s
                            ? (" (held from " + fixed2(*r.tracking_until_s) + " s)").c_str()
                            : "",
                        t0, t1, line.c_str());
        }
    }
    return 0;
#endif
}

}  // namespace blanch::cli
