// Resumable renders (renders/render_checkpoint.h): a render paused or stopped anywhere (a
// checkpoint after every packet, a cancel, a time limit) and resumed from the state it handed
// over, directly or through a checkpoint file, gives the uninterrupted render's image bit for
// bit, adaptive or not; a checkpoint of another job is refused naming what differs; a
// truncated, corrupt or out-of-range checkpoint is a clear InputError. Through the binary: a
// render killed by SIGTERM exits 143 with a checkpoint and the partial EXR, and the same
// command resumes it to the uninterrupted render's EXR; a different job and a truncated
// checkpoint exit 2.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "analytic_scenes.h"
#include "core/error.h"
#include "core/image.h"
#include "core/rect_light.h"
#include "renders/render_checkpoint.h"
#include "renders/render_image.h"
#include "support/cli_run.h"
#include "support/scratch_dir.h"

using namespace blanch;
using namespace blanch::testing;
namespace fs = std::filesystem;

namespace {

constexpr int kW = 24, kH = 20;

Scene sphere_scene() {
    return lit_sphere_scene(kW, kH, 0.002f);
}

RenderSettings settings(int spp, float threshold) {
    RenderSettings rs;
    rs.width = kW;
    rs.height = kH;
    rs.spp = spp;
    rs.seed = 7;
    rs.noise_threshold = threshold;
    return rs;
}

RenderOptions quiet(int threads = 2) {
    RenderOptions o;
    o.quiet = true;
    o.threads = threads;
    return o;
}

bool same_bits(const Image& a, const Image& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

uint64_t samples_in(const RenderState& st) {
    uint64_t n = 0;
    for (const PixelSums& p : st.sums) n += p.n;
    return n;
}

/// Renders with a checkpoint after every packet and keeps the states handed over at the
/// 1st, 2nd, 4th, 8th, ... checkpoint (and counts them all).
std::vector<RenderState> paused_states(const Scene& s, const RenderSettings& rs, int* count) {
    std::vector<RenderState> kept;
    RenderOptions o = quiet();
    o.checkpoint_interval_s = 0;
    int calls = 0;
    o.on_checkpoint = [&](const RenderState& st) {
        ++calls;
        if ((calls & (calls - 1)) == 0) kept.push_back(st);
    };
    render_image(s, rs, o);
    *count = calls;
    return kept;
}

CheckpointKey key_for(int spp, uint32_t seed) {
    return {{"spp", std::to_string(spp)}, {"seed", std::to_string(seed)}, {"job", "abc"}};
}

}  // namespace

// Adaptive sampling (active mask, brightness floor, rounds) and the plain render: resumed
// from states taken early, mid-way and late, each in its own render with another thread
// count, the film equals the uninterrupted render's.
TEST(Checkpoint, ResumedFromAnyPauseEqualsTheUninterruptedRenderBitForBit) {
    Scene s = sphere_scene();
    for (float threshold : {0.03f, 0.0f}) {
        const RenderSettings rs = settings(96, threshold);
        const RenderResult ref = render_image(s, rs, quiet());
        int count = 0;
        std::vector<RenderState> states = paused_states(s, rs, &count);
        ASSERT_GE(states.size(), 5u) << count;  // it did pause, many times
        const uint64_t total = ref.stats.samples;
        EXPECT_LT(samples_in(states.front()), total / 10);
        EXPECT_GT(samples_in(states.back()), total / 4);
        EXPECT_LT(samples_in(states.back()), total);
        // The first state, the first of a later round (the floor and the active mask set by
        // round 0's decisions), one mid-way and the last.
        size_t later = 0;
        while (later + 1 < states.size() && states[later].round == 0) ++later;
        bool resumed_in_a_later_round = false;
        for (size_t k : {size_t(0), later, states.size() / 2, states.size() - 1}) {
            RenderState st = states[k];
            resumed_in_a_later_round |= st.round > 0;
            RenderOptions o = quiet(k % 2 ? 1 : 2);
            o.resume = &st;
            RenderResult r = render_image(s, rs, o);
            EXPECT_TRUE(same_bits(ref.film, r.film)) << "threshold " << threshold << " state " << k;
            EXPECT_EQ(r.stats.samples, total);
        }
        EXPECT_TRUE(resumed_in_a_later_round);
    }
}

// A cancel and a time limit stop the render and hand over a final state; resumed through a
// checkpoint file, the film equals the uninterrupted render's.
TEST(Checkpoint, StoppedByACancelOrTimeLimitAndResumedFromAFileEqualsTheUninterruptedRender) {
    Scene s = sphere_scene();
    const RenderSettings rs = settings(128, 0.03f);
    const Image ref = render_image(s, rs, quiet()).film;
    const fs::path file = scratch_dir("checkpoint_stop", true) / "r.ckpt";
    const CheckpointKey key = key_for(rs.spp, rs.seed);

    std::atomic<bool> cancel{false};
    RenderOptions o = quiet();
    o.cancel = &cancel;
    o.on_round = [&](const Image&, int round) {
        if (round == 1) cancel = true;
    };
    int final_states = 0;
    o.on_checkpoint = [&](const RenderState& st) {
        ++final_states;
        write_checkpoint(file.string(), key, st);
    };
    RenderResult stopped = render_image(s, rs, o);
    ASSERT_TRUE(stopped.stats.stopped_early);
    EXPECT_EQ(final_states, 1);  // no interval checkpoint in a render this short
    EXPECT_FALSE(same_bits(ref, stopped.film));
    RenderState st = read_checkpoint(file.string(), key, rs);
    EXPECT_EQ(st.round, 2);
    RenderOptions r = quiet();
    r.resume = &st;
    EXPECT_TRUE(same_bits(ref, render_image(s, rs, r).film));

    // The time limit runs out after the first round (which always completes).
    RenderOptions t = quiet();
    t.time_limit_s = 1e-9;
    t.on_checkpoint = [&](const RenderState& state) {
        write_checkpoint(file.string(), key, state);
    };
    ASSERT_TRUE(render_image(s, rs, t).stats.stopped_early);
    RenderState st2 = read_checkpoint(file.string(), key, rs);
    EXPECT_EQ(samples_in(st2), uint64_t(16) * kW * kH);
    RenderOptions r2 = quiet(1);
    r2.resume = &st2;
    EXPECT_TRUE(same_bits(ref, render_image(s, rs, r2).film));
}

TEST(Checkpoint, ACheckpointOfADifferentJobIsRefusedNamingWhatDiffers) {
    Scene s = sphere_scene();
    const RenderSettings rs = settings(32, 0);
    const fs::path file = scratch_dir("checkpoint_key", true) / "r.ckpt";
    std::atomic<bool> cancel{true};
    RenderOptions o = quiet();
    o.cancel = &cancel;
    o.on_checkpoint = [&](const RenderState& st) {
        write_checkpoint(file.string(), key_for(32, 7), st);
    };
    render_image(s, rs, o);
    EXPECT_NO_THROW(read_checkpoint(file.string(), key_for(32, 7), rs));
    try {
        read_checkpoint(file.string(), key_for(32, 8), rs);
        FAIL() << "a different seed was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("checkpoint was written for a different job"), std::string::npos);
        EXPECT_NE(what.find("seed: 7 in the checkpoint, 8 now"), std::string::npos) << what;
        EXPECT_EQ(what.find("spp"), std::string::npos) << what;
    }
    CheckpointKey more = key_for(32, 7);
    more.emplace_back("version", "2");
    EXPECT_THROW(read_checkpoint(file.string(), more, rs), InputError);
    // The same key with another resolution: the film does not fit.
    RenderSettings other = rs;
    other.width = kW + 1;
    EXPECT_THROW(read_checkpoint(file.string(), key_for(32, 7), other), InputError);
    // The job's key follows every setting that changes the image.
    Job job;
    const CheckpointKey base = checkpoint_key(job, LightStrategy::Mis);
    for (int change = 0; change < 7; ++change) {
        Job j;
        if (change == 0) j.render.spp += 1;
        if (change == 1) j.render.seed += 1;
        if (change == 2) j.render.noise_threshold = 0.01f;
        if (change == 3) j.render.min_spp = 32;
        if (change == 4) j.render.max_depth += 1;
        if (change == 5) j.forces_n[1] = 2.0;
        if (change == 6) j.skin_mode_override = "naive";
        EXPECT_NE(checkpoint_key(j, LightStrategy::Mis), base) << change;
    }
    EXPECT_NE(checkpoint_key(job, LightStrategy::NeeOnly), base);
}

TEST(Checkpoint, TruncatedCorruptOrOutOfRangeCheckpointsAreInputErrors) {
    Scene s = sphere_scene();
    const RenderSettings rs = settings(64, 0.03f);
    const fs::path dir = scratch_dir("checkpoint_bad", true);
    const fs::path good = dir / "good.ckpt";
    const CheckpointKey key = key_for(64, 7);
    RenderState kept;
    RenderOptions o = quiet();
    o.time_limit_s = 1e-9;
    o.on_checkpoint = [&](const RenderState& st) {
        kept = st;
        write_checkpoint(good.string(), key, st);
    };
    render_image(s, rs, o);
    ASSERT_NO_THROW(read_checkpoint(good.string(), key, rs));
    std::ifstream in(good, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto expect_refused = [&](const std::string& content, const std::string& says) {
        const fs::path f = dir / "bad.ckpt";
        {
            std::ofstream out(f, std::ios::binary | std::ios::trunc);
            out.write(content.data(), std::streamsize(content.size()));
        }
        try {
            read_checkpoint(f.string(), key, rs);
            ADD_FAILURE() << "accepted: " << says;
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), f.string());
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    };
    for (size_t len : {size_t(0), size_t(5), size_t(20), bytes.size() / 2, bytes.size() - 1})
        expect_refused(bytes.substr(0, len), "truncated");
    expect_refused(bytes.substr(0, bytes.size() - 8), "truncated");
    expect_refused(bytes + "x", "too long");
    expect_refused("P6\n" + bytes.substr(3), "does not start with BLANCHCK");
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x10;
    expect_refused(flipped, "checksum");
    // Well-formed files whose values do not fit: a NaN sum, a sample count off its round.
    const fs::path f = dir / "values.ckpt";
    RenderState nan = kept;
    nan.sums[5].L.y = std::nanf("");
    write_checkpoint(f.string(), key, nan);
    EXPECT_THROW(read_checkpoint(f.string(), key, rs), InputError);
    RenderState off = kept;
    off.sums[3].n += 3;
    write_checkpoint(f.string(), key, off);
    EXPECT_THROW(read_checkpoint(f.string(), key, rs), InputError);
    RenderState round = kept;
    round.round = 99;
    write_checkpoint(f.string(), key, round);
    EXPECT_THROW(read_checkpoint(f.string(), key, rs), InputError);
    // A state handed to the render directly is checked too.
    RenderOptions r = quiet();
    r.resume = &off;
    EXPECT_THROW(render_image(s, rs, r), std::invalid_argument);
}

// Through the binary, on the built-in hand job: SIGTERM mid-way (sent once the first periodic
// checkpoint is on disk, so it lands inside the render however loaded the machine) exits 143
// from the handler (not killed by the signal) with a checkpoint and a partial EXR; a
// checkpoint of other settings or a truncated one exits 2 naming the file; the same command
// resumes and writes the uninterrupted render's EXR, bit for bit, and removes the checkpoint.
TEST(CheckpointCli, SigtermExits143AndTheSameCommandResumesToTheUninterruptedImage) {
    const fs::path d = scratch_dir("checkpoint_cli", true);
    const std::string job = " --res 32x24 --spp 2048 --noise-threshold 0.005 --threads 2 ";
    const std::string ckpt = (d / "r.ckpt").string(), out = (d / "r.exr").string();
    CliResult ref = run_blanch("render -q" + job + "-o " + (d / "ref.exr").string());
    ASSERT_EQ(ref.code, 0) << ref.err;

    // Checkpoints after every camera packet: the first is on disk after the first packet, and
    // the render cannot finish before it has written one per pass (thousands), so the signal
    // sent once the file exists lands inside the render whatever the machine's speed or load.
    const std::string err = (d / "killed.txt").string();
    pid_t pid = start_blanch("render" + job + "--checkpoint " + ckpt +
                             " --checkpoint-interval 0 -o " + out + " 2>" + err);
    ASSERT_GT(pid, 0);
    const bool under_way = wait_for_file(ckpt);
    const int code = signal_and_wait(pid, SIGTERM);  // -1: killed, no handler ran
    ASSERT_TRUE(under_way) << slurp(err);
    EXPECT_EQ(code, 143) << slurp(err);
    EXPECT_NE(slurp(err).find("interrupted"), std::string::npos) << slurp(err);
    ASSERT_TRUE(fs::exists(ckpt));
    Image partial = read_image(out, false);
    const Image whole = read_image((d / "ref.exr").string(), false);
    ASSERT_EQ(partial.pixels.size(), whole.pixels.size());
    EXPECT_FALSE(same_bits(partial, whole));  // it was stopped mid-way

    // Other settings, a truncated file: exit 2 naming the checkpoint, before rendering.
    CliResult other = run_blanch("render -q" + job + "--seed 5 --checkpoint " + ckpt + " -o " +
                                 (d / "o.exr").string());
    EXPECT_EQ(other.code, 2);
    EXPECT_NE(other.err.find("blanch: error: " + ckpt +
                             ": checkpoint was written for a different job (seed: "),
              std::string::npos)
        << other.err;
    const std::string cut = (d / "cut.ckpt").string();
    fs::copy_file(ckpt, cut);
    fs::resize_file(cut, fs::file_size(cut) / 2);
    CliResult truncated =
        run_blanch("render -q" + job + "--checkpoint " + cut + " -o " + (d / "o.exr").string());
    EXPECT_EQ(truncated.code, 2);
    EXPECT_NE(truncated.err.find("blanch: error: " + cut + ": not a valid checkpoint: truncated"),
              std::string::npos)
        << truncated.err;
    EXPECT_FALSE(fs::exists(d / "o.exr"));

    CliResult resumed = run_blanch("render" + job + "--checkpoint " + ckpt + " -o " + out);
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("resuming from " + ckpt), std::string::npos) << resumed.err;
    EXPECT_TRUE(same_bits(read_image(out, false), whole));
    EXPECT_FALSE(fs::exists(ckpt));
}
