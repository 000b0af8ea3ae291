// Hostile glTF files: every one is an InputError naming the file and the accessor, node, skin or
// camera at fault (exit 2 from the CLI, within a second), never a crash, an out-of-bounds read,
// an allocation sized by a lying count, or a NaN handed on to Embree.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"
#include "geometry/gltf.h"
#include "support/cli_run.h"
#include "support/cpu_budget.h"
#include "support/scratch_dir.h"

using namespace blanch;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir() {
    return blanch::testing::scratch_dir("bad_gltf");
}

void write_bytes(const fs::path& path, const void* data, size_t size) {
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(size));
}

// A skinned unit square (two triangles, normals, one joint) with a camera node. Each `{NAME}` in
// the template is replaced from `patch` (or its default), so a test changes one number.
// Positions whose index is in `nan_vertex` are NaN; `ibm_nan` makes the inverse bind matrix NaN.
struct SquareGltf {
    std::map<std::string, std::string> patch;
    bool nan_vertex = false;
    bool nan_ibm = false;
    std::array<uint16_t, 6> indices = {0, 1, 2, 0, 2, 3};

    std::string write(const std::string& stem) const {
        float positions[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
        if (nan_vertex) positions[4] = std::nanf("");
        const float normals[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
        const uint8_t joints[16] = {0};
        const float weights[16] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
        float ibm[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        if (nan_ibm) ibm[5] = std::nanf("");
        std::string bin(48 + 48 + 12 + 16 + 64 + 64, '\0');
        size_t o = 0;
        for (auto [p, n] : {std::pair<const void*, size_t>{positions, 48},
                            {normals, 48},
                            {indices.data(), 12},
                            {joints, 16},
                            {weights, 64},
                            {ibm, 64}}) {
            std::memcpy(&bin[o], p, n);
            o += n;
        }
        write_bytes(scratch_dir() / (stem + ".bin"), bin.data(), bin.size());

        std::map<std::string, std::string> v = {
            {"CAMERA_ROTATION", "[0, 0, 0, 1]"},
            {"CAMERA_SCALE", "[1, 1, 1]"},
            {"SQUARE_TRS", R"("translation": [0, 0, 0])"},
            {"POS_OFFSET", "0"},
            {"POS_COUNT", "4"},
            {"POS_VIEW_OFFSET", "0"},
            {"INDEX_COUNT", "6"},
            {"INDEX_TYPE", "5123"},
            {"INDEX_VIEW", "2"},
            {"JOINTS", "[1]"},
            {"JOINT_VALUE_VIEW", "3"},
        };
        for (const auto& [k, val] : patch) v[k] = val;
        std::string json = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1, 2]}],
  "nodes": [
    {"name": "square", "mesh": 0, "skin": 0, {SQUARE_TRS}},
    {"name": "bone"},
    {"name": "eye", "camera": 0, "translation": [0, 0, 5], "rotation": {CAMERA_ROTATION},
     "scale": {CAMERA_SCALE}}
  ],
  "skins": [{"joints": {JOINTS}, "inverseBindMatrices": 5}],
  "cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.01}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "JOINTS_0": 3,
                               "WEIGHTS_0": 4}, "indices": 2}]}],
  "buffers": [{"uri": ")" + stem +
                           R"(.bin", "byteLength": )" + std::to_string(bin.size()) + R"(}],
  "bufferViews": [{"buffer": 0, "byteOffset": {POS_VIEW_OFFSET}, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 12},
                  {"buffer": 0, "byteOffset": 108, "byteLength": 16},
                  {"buffer": 0, "byteOffset": 124, "byteLength": 64},
                  {"buffer": 0, "byteOffset": 188, "byteLength": 64}],
  "accessors": [
    {"bufferView": 0, "byteOffset": {POS_OFFSET}, "componentType": 5126, "count": {POS_COUNT},
     "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
    {"bufferView": {INDEX_VIEW}, "componentType": {INDEX_TYPE}, "count": {INDEX_COUNT},
     "type": "SCALAR"},
    {"bufferView": {JOINT_VALUE_VIEW}, "componentType": 5121, "count": 4, "type": "VEC4"},
    {"bufferView": 4, "componentType": 5126, "count": 4, "type": "VEC4"},
    {"bufferView": 5, "componentType": 5126, "count": 1, "type": "MAT4"}
  ]
})";
        for (const auto& [k, val] : v) {
            const std::string key = "{" + k + "}";
            for (size_t at; (at = json.find(key)) != std::string::npos;)
                json.replace(at, key.size(), val);
        }
        fs::path path = scratch_dir() / (stem + ".gltf");
        write_bytes(path, json.data(), json.size());
        return path.string();
    }
};

// The InputError load_gltf must throw; checks it names `path` and contains `words`.
void expect_refused(const std::string& path, const std::string& words) {
    try {
        load_gltf(path);
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        return;
    }
    ADD_FAILURE() << path << ": no InputError (wanted '" << words << "')";
}

// The CLI on a job rendering `gltf`: exit 2, "blanch: error: <gltf>: ...", within a second of
// CPU.
void expect_cli_refused(const std::string& gltf, const std::string& words) {
    fs::path job = fs::path(gltf).replace_extension(".job.json");
    std::string text = "{\"scene\": \"" + gltf + "\"}";
    write_bytes(job, text.data(), text.size());
    auto r = blanch::testing::run_blanch("info \"" + job.string() + "\"");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("blanch: error: " + gltf + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_LT(
        r.cpu_seconds,
        blanch::testing::refusal_cpu_budget());  // CPU, not wall: the test machine may be loaded
}

}  // namespace

TEST(BadGltf, TheFixtureLoads) {
    GltfAsset a = load_gltf(SquareGltf{}.write("good"));
    ASSERT_EQ(a.primitives.size(), 1u);
    EXPECT_EQ(a.primitives[0].indices.size(), 6u);
    EXPECT_EQ(a.primitives[0].dropped_triangles, 0u);
    ASSERT_TRUE(a.camera.has_value());
}

TEST(BadGltf, NanPositionNamesTheAccessorAndElement) {
    SquareGltf g;
    g.nan_vertex = true;
    std::string path = g.write("nan-position");
    expect_refused(path, "POSITION (accessor 0): element 1 is not finite");
    expect_cli_refused(path, "not finite");
}

TEST(BadGltf, NanInverseBindMatrix) {
    SquareGltf g;
    g.nan_ibm = true;
    std::string path = g.write("nan-ibm");
    expect_refused(path, "inverseBindMatrices (accessor 5): matrix 0 is not finite");
    expect_cli_refused(path, "inverseBindMatrices");
}

TEST(BadGltf, ZeroScaleCameraNode) {
    SquareGltf g;
    g.patch["CAMERA_SCALE"] = "[0, 0, 0]";
    std::string path = g.write("zero-scale-camera");
    expect_refused(path, "node 2 'eye': scale has a zero component");
    expect_cli_refused(path, "node 2");
}

TEST(BadGltf, ZeroQuaternionCameraNode) {
    SquareGltf g;
    g.patch["CAMERA_ROTATION"] = "[0, 0, 0, 0]";
    expect_refused(g.write("zero-rotation-camera"), "node 2 'eye': rotation quaternion");
}

TEST(BadGltf, NonFiniteOrSingularNodeMatrix) {
    SquareGltf g;
    g.patch["SQUARE_TRS"] = R"("matrix": [1,0,0,0, 0,1,0,0, 0,0,0,0, 0,0,0,1])";
    expect_refused(g.write("singular-matrix"), "node 0 'square': matrix is singular");
    g.patch["SQUARE_TRS"] = R"("translation": [0, 1e39, 0])";
    expect_refused(g.write("overflowing-translation"), "not finite");
}

TEST(BadGltf, WorldTransformThatOverflowsFloat) {
    SquareGltf g;
    g.patch["SQUARE_TRS"] = R"("scale": [1e30, 1e30, 1e30], "children": [1])";
    g.patch["JOINTS"] = "[1]";
    // The child "bone" is at the origin, but its world transform is scale 1e30 times its own
    // (identity) and its parent's: finite. Scale the child too so the product overflows.
    std::string path = g.write("overflow-world");
    std::string text;
    {
        std::ifstream in(path);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    size_t at = text.find(R"({"name": "bone"})");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 16, R"({"name": "bone", "scale": [1e30, 1e30, 1e30]})");
    write_bytes(path, text.data(), text.size());
    expect_refused(path, "node 1: world transform overflows");
}

TEST(BadGltf, AccessorOffsetThatWrapsPastTheBufferEnd) {
    // 2^64 - 8: offset + stride * (count - 1) + element wraps to a small number.
    SquareGltf g;
    g.patch["POS_OFFSET"] = "18446744073709551608";
    std::string path = g.write("wrapped-accessor-offset");
    expect_refused(path, "POSITION (accessor 0): accessor out of range");
    expect_cli_refused(path, "accessor 0");
}

TEST(BadGltf, BufferViewOffsetThatWraps) {
    SquareGltf g;
    g.patch["POS_VIEW_OFFSET"] = "18446744073709551600";
    std::string path = g.write("wrapped-view-offset");
    expect_refused(path, "bufferView 0 runs past the end of its buffer");
}

TEST(BadGltf, IndexCountWhoseByteSizeWraps) {
    // 2^62 + 1 four-byte indices: 4 * (count - 1) is 2^64, which wraps to 0.
    SquareGltf g;
    g.patch["INDEX_COUNT"] = "4611686018427387905";
    g.patch["INDEX_TYPE"] = "5125";
    std::string path = g.write("wrapped-index-count");
    expect_refused(path, "indices (accessor 2): accessor out of range");
    expect_cli_refused(path, "accessor 2");
}

TEST(BadGltf, HugeCountWithoutABufferView) {
    // No bufferView reads as zeros; a count of 10^15 must be refused before anything is
    // allocated for it.
    SquareGltf g;
    g.patch["POS_COUNT"] = "1000000000000000";
    std::string path = g.write("huge-count");
    std::string text;
    {
        std::ifstream in(path);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    size_t at = text.find(R"("bufferView": 0, )");
    ASSERT_NE(at, std::string::npos);
    text.erase(at, 17);
    write_bytes(path, text.data(), text.size());
    expect_refused(path, "POSITION (accessor 0): 1000000000000000 elements without a bufferView");
    expect_cli_refused(path, "without a bufferView");
}

TEST(BadGltf, JointIndexOutOfTheSkinsRange) {
    SquareGltf g;
    g.patch["JOINTS"] = "[]";
    expect_refused(g.write("joint-out-of-range"), "JOINTS_0 value 0 out of range");
}

TEST(BadGltf, DegenerateTrianglesAreDroppedAndCounted) {
    SquareGltf g;
    g.indices = {0, 1, 2, 0, 2, 2};  // the second triangle repeats vertex 2
    std::string path = g.write("degenerate");
    GltfAsset a = load_gltf(path);
    ASSERT_EQ(a.primitives.size(), 1u);
    EXPECT_EQ(a.primitives[0].indices, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(a.primitives[0].dropped_triangles, 1u);
    // `blanch info` says so.
    fs::path job = scratch_dir() / "degenerate.job.json";
    std::string text = "{\"scene\": \"" + path + "\"}";
    write_bytes(job, text.data(), text.size());
    std::string out = blanch::testing::run_blanch_stdout("info \"" + job.string() + "\"");
    EXPECT_NE(out.find("1 degenerate triangle dropped"), std::string::npos) << out;

    g.indices = {0, 0, 0, 1, 1, 2};  // nothing left: said plainly
    expect_refused(g.write("all-degenerate"), "no mesh");
}
