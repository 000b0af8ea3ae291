// Resuming sees every input (scenes/job_inputs.h): a checkpoint or a finished frame whose
// model folder file, glTF or trace record changed is not resumed, and the refusal names the
// file; two `blanch trace` processes writing one folder leave each frame's EXR, PNG and
// sidecar from one run (renders/frame_sequence.h).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/image.h"
#include "geometry/skinning.h"
#include "renders/render_checkpoint.h"
#include "renders/trace_render.h"
#include "scenes/job_inputs.h"
#include "scenes/scene.h"
#include "support/cli_run.h"
#include "support/scratch_dir.h"
#include "support/test_paths.h"

using namespace blanch;
namespace fs = std::filesystem;
using blanch::testing::source_dir;

namespace {

/// A folder holding a copy of the default model ("model/") and a tiny skin job "job.json"
/// naming it relatively and the vendored hand by its absolute path.
fs::path job_folder(const std::string& name) {
    const fs::path dir = blanch::testing::scratch_dir("inputs_" + name, true);
    fs::copy(source_dir() + "/scenes/models/default", dir / "model", fs::copy_options::recursive);
    nlohmann::json job =
        nlohmann::json::parse(blanch::testing::slurp(source_dir() + "/scenes/jobs/default.json"));
    job["scene"] = source_dir() + "/scenes/assets/hand/right.glb";
    job["materials"]["default"]["model"] = "model";
    job["subdivision"]["level"] = 1;
    job["render"] = {{"width", 24}, {"height", 18}, {"spp", 2}, {"seed", 0}, {"max_depth", 4}};
    std::ofstream(dir / "job.json") << job.dump(2);
    return dir;
}

void append(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::app) << text;
}

/// Index force ramping 0 -> 12 N over 0.1 s; the index distal joint bent by `bend_rad` from
/// record 5 on.
std::string ramp_trace(const GltfAsset& hand, float bend_rad) {
    const std::string distal = "index-finger-phalanx-distal";
    Quat q = joint_rest_rotation(hand, distal) * Quat::from_axis_angle(Vec3(1, 0, 0), bend_rad);
    std::ostringstream s;
    for (int i = 0; i <= 10; ++i) {
        s << "{\"t\": " << 0.01 * i << ", \"forces\": {\"index\": " << 1.2 * i << "}";
        if (i >= 5)
            s << ", \"joints\": {\"" << distal << "\": [" << q.x << ", " << q.y << ", " << q.z
              << ", " << q.w << "]}";
        s << "}\n";
    }
    return s.str();
}

TraceRenderOptions trace_options(const fs::path& log, const fs::path& dir) {
    TraceRenderOptions o;
    o.log_path = log.string();
    o.dir = dir.string();
    o.fps = 30;
    o.render.quiet = true;
    return o;
}

}  // namespace

TEST(JobInputs, ListsTheGltfAndEveryFileOfTheModelFolder) {
    const Job job = default_job(source_dir() + "/scenes");
    std::vector<std::string> names;
    for (const InputFile& f : job_input_files(job)) names.push_back(f.name);
    for (const char* want :
         {"../assets/hand/right.glb", "../models/default/base.exr", "../models/default/eigen.exr",
          "../models/default/mask.exr", "../models/default/model.json"})
        EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
    // A texture, an environment map and a .gltf's external buffer are inputs too.
    const fs::path dir = blanch::testing::scratch_dir("inputs_list", true);
    std::ofstream(dir / "mesh.gltf") << R"({"asset": {"version": "2.0"},
        "buffers": [{"uri": "mesh%20data.bin", "byteLength": 4}, {"uri": "data:,abcd"}]})";
    std::ofstream(dir / "mesh data.bin") << "abcd";
    std::ofstream(dir / "env.hdr") << "x";
    std::ofstream(dir / "wood.png") << "x";
    const std::string text = R"({"scene": "mesh.gltf", "environment": {"map": "env.hdr"},
        "materials": {"m": {"type": "diffuse", "texture": "wood.png"}}})";
    Job j;
    j.source = std::make_shared<JsonSource>(JsonSource{"job.json", text, dir.string()});
    j.doc = std::make_shared<nlohmann::json>(nlohmann::json::parse(text));
    names.clear();
    for (const InputFile& f : job_input_files(j)) names.push_back(f.name);
    EXPECT_EQ(names,
              (std::vector<std::string>{"env.hdr", "mesh data.bin", "mesh.gltf", "wood.png"}));
    const InputHashes before = hash_job_inputs(j);
    append(dir / "mesh data.bin", "e");
    EXPECT_EQ(input_changes(before, hash_job_inputs(j)), "mesh data.bin changed");
}

TEST(JobInputs, ACheckpointIsRefusedWhenAModelFileChangedNamingIt) {
    const fs::path dir = job_folder("checkpoint");
    const Job job = load_job((dir / "job.json").string());
    RenderSettings rs = job.render;
    RenderState st;
    st.width = rs.width;
    st.height = rs.height;
    st.sums.resize(size_t(rs.width) * size_t(rs.height));
    st.active.assign(st.sums.size(), 1);
    const std::string ckpt = (dir / "r.ckpt").string();
    write_checkpoint(ckpt, checkpoint_key(job, LightStrategy::Mis), st);
    EXPECT_NO_THROW(read_checkpoint(ckpt, checkpoint_key(job, LightStrategy::Mis), rs));
    append(dir / "model" / "eigen.exr", "refit");
    try {
        read_checkpoint(ckpt, checkpoint_key(job, LightStrategy::Mis), rs);
        FAIL() << "a checkpoint of another model was resumed";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("model/eigen.exr changed"), std::string::npos) << what;
        EXPECT_EQ(what.find("model.json"), std::string::npos) << what;
    }
}

TEST(JobInputs, TraceFramesRenderAgainWhenTheModelOrTheirRecordChanged) {
    const fs::path dir = job_folder("trace");
    const Job job = load_job((dir / "job.json").string());
    const GltfAsset hand = load_scene_asset(job);
    const fs::path log = dir / "ramp.jsonl", out = dir / "frames";
    std::ofstream(log) << ramp_trace(hand, -0.5f);
    std::ostringstream text;
    EXPECT_EQ(render_trace(job, trace_options(log, out), text).sequence.rendered.size(), 4u);
    EXPECT_EQ(render_trace(job, trace_options(log, out), text).sequence.rendered.size(), 0u);

    append(dir / "model" / "model.json", "\n");  // a refit model: every frame again
    std::ostringstream again;
    TraceRenderResult r = render_trace(job, trace_options(log, out), again);
    EXPECT_EQ(r.sequence.stale, (std::vector<int>{1, 2, 3, 4}));
    EXPECT_NE(again.str().find("model/model.json changed"), std::string::npos) << again.str();

    // Only the joint of records 5-10 changes: frames 1 and 2 (t = 0, 1/30 s) keep their pose,
    // frames 3 and 4 take the new one and are rendered again.
    std::ofstream(log) << ramp_trace(hand, -0.3f);
    r = render_trace(job, trace_options(log, out), again);
    EXPECT_EQ(r.sequence.skipped, (std::vector<int>{1, 2}));
    EXPECT_EQ(r.sequence.stale, (std::vector<int>{3, 4}));
}

TEST(JobInputs, AFrameWhoseExrIsNotItsSidecarsIsNotFinished) {
    const fs::path dir = job_folder("mixed");
    const Job job = load_job((dir / "job.json").string());
    const GltfAsset hand = load_scene_asset(job);
    const fs::path log = dir / "ramp.jsonl", out = dir / "frames";
    std::ofstream(log) << ramp_trace(hand, -0.5f);
    std::ostringstream text;
    render_trace(job, trace_options(log, out), text);
    // Frame 4's image under frame 3's name (a copy by hand, or a writer's rename raced).
    fs::copy_file(out / "frame_0004.exr", out / "frame_0003.exr",
                  fs::copy_options::overwrite_existing);
    TraceRenderResult r = render_trace(job, trace_options(log, out), text);
    EXPECT_EQ(r.sequence.rendered, std::vector<int>{3});
}

TEST(JobInputs, TwoTraceProcessesWritingOneFolderLeaveEachFrameFromOneRun) {
    // Two runs with different seeds render the same 31 frames into one folder at once. Each
    // frame's EXR (pixels: the file holds its write time), PNG (bytes) and sidecar (the seed)
    // must be one run's, as each run alone renders them into a reference folder, and the
    // sidecar must name that EXR and PNG.
    const fs::path dir = job_folder("concurrent");
    const Job job = load_job((dir / "job.json").string());
    std::ofstream(dir / "ramp.jsonl") << ramp_trace(load_scene_asset(job), -0.5f);
    auto args = [&](int seed, const fs::path& out) {
        return "trace " + (dir / "job.json").string() + " --log " + (dir / "ramp.jsonl").string() +
               " --fps 300 --threads 1 -q --seed " + std::to_string(seed) + " -o " + out.string();
    };
    for (int seed : {1, 2})
        ASSERT_EQ(
            blanch::testing::run_blanch(args(seed, dir / ("ref" + std::to_string(seed)))).code, 0);
    const fs::path shared = dir / "shared";
    const std::string err_a = (dir / "run1.err").string(), err_b = (dir / "run2.err").string();
    const pid_t a = blanch::testing::start_blanch(args(1, shared) + " 2>" + err_a);
    const pid_t b = blanch::testing::start_blanch(args(2, shared) + " 2>" + err_b);
    int status_a = 0, status_b = 0;
    ASSERT_EQ(waitpid(a, &status_a, 0), a);
    ASSERT_EQ(waitpid(b, &status_b, 0), b);
    EXPECT_TRUE(WIFEXITED(status_a) && WEXITSTATUS(status_a) == 0) << blanch::testing::slurp(err_a);
    EXPECT_TRUE(WIFEXITED(status_b) && WEXITSTATUS(status_b) == 0) << blanch::testing::slurp(err_b);
    using blanch::testing::slurp;
    auto pixels = [](const fs::path& p) { return read_image(p.string(), false).pixels; };
    int mixed = 0;
    for (int n = 1; n <= 31; ++n) {
        const std::string stem = frame_stem(n);
        const nlohmann::json sidecar = nlohmann::json::parse(slurp(shared / (stem + ".json")));
        std::vector<int> exr_from, png_from;
        for (int seed : {1, 2}) {
            const fs::path ref = dir / ("ref" + std::to_string(seed));
            if (pixels(shared / (stem + ".exr")) == pixels(ref / (stem + ".exr")))
                exr_from.push_back(seed);
            if (slurp(shared / (stem + ".png")) == slurp(ref / (stem + ".png")))
                png_from.push_back(seed);
        }
        const int seed = sidecar.value("seed", -1);
        const bool one_run = exr_from == std::vector<int>{seed} && png_from == exr_from;
        const bool named =
            sidecar.value("exr_hash", "") ==
                file_content_hash((shared / (stem + ".exr")).string()) &&
            sidecar.value("png_hash", "") == file_content_hash((shared / (stem + ".png")).string());
        mixed += !one_run || !named;
        EXPECT_TRUE(one_run) << stem << ": sidecar of seed " << seed << ", EXR of "
                             << (exr_from.empty() ? 0 : exr_from[0]) << ", PNG of "
                             << (png_from.empty() ? 0 : png_from[0]);
        EXPECT_TRUE(named) << stem << "'s sidecar does not name its EXR and PNG";
    }
    EXPECT_EQ(mixed, 0);
}
