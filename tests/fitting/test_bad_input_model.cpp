// model.json at the edge (every field present, typed and finite, σh non-zero, "1e999") and the
// model folder's atomicity: a fit that fails at any file of the set leaves the previous good
// model byte-identical and loadable.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "fitting/fit.h"
#include "support/test_paths.h"
#include "synth_fixture.h"

using blanch::testing::blanch_binary;

namespace fs = std::filesystem;
using namespace blanch::fitting;
using nlohmann::json;

namespace {

// A good model folder (fitted once per test run) copied to `name`.
std::string good_model_copy(const std::string& name) {
    static std::string good;
    if (good.empty()) {
        SynthOptions o = fixture::small_synth(1, 0.004);
        o.width = o.height = 32;
        o.count = 3;
        std::string set = fixture::synth_set("model_edge", o);
        FitOptions f;
        f.resolution = 32;
        good = (fixture::scratch_dir() / "model_edge_good").string();
        save_model(fit_model(prepare_examples(read_example_set(set), f), f).model, good);
    }
    fs::path dst = fixture::scratch_dir() / ("model_edge_" + name);
    fs::remove_all(dst);
    fs::copy(good, dst, fs::copy_options::recursive);
    return dst.string();
}

// Edits model.json with `edit`, then load_model must throw an InputError naming `file` (in the
// folder) and saying `words`.
template <typename Edit>
void expect_refused(const std::string& name, Edit edit, const std::string& words,
                    const std::string& file = "model.json") {
    std::string dir = good_model_copy(name);
    std::string path = dir + "/model.json";
    json j = json::parse(blanch::read_text_file(path));
    std::string text = edit(j);
    blanch::write_text_file(path, text.empty() ? j.dump(2) : text);
    try {
        load_model(dir);
    } catch (const blanch::InputError& e) {
        EXPECT_EQ(e.file(), dir + "/" + file) << name;
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find("json.exception"), std::string::npos) << e.what();
        return;
    }
    ADD_FAILURE() << name << ": no InputError (wanted '" << words << "')";
}

std::map<std::string, std::string> folder_bytes(const std::string& dir) {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file())
            out[e.path().filename().string()] = blanch::read_text_file(e.path().string());
    return out;
}

}  // namespace

TEST(BadModel, MissingOrMistypedFieldsNameTheKey) {
    expect_refused(
        "no_files", [](json& j) { return j.erase("files"), std::string(); }, "files: missing");
    expect_refused(
        "no_resolution", [](json& j) { return j.erase("resolution"), std::string(); },
        "resolution: missing");
    expect_refused(
        "files_string", [](json& j) { return j["files"] = "eigen.exr", std::string(); },
        "expected a JSON object");
    expect_refused(
        "width_string", [](json& j) { return j["resolution"]["width"] = "wide", std::string(); },
        "resolution.width: expected an integer");
    expect_refused(
        "weights_short", [](json& j) { return j["spline"]["weights"].erase(3), std::string(); },
        "spline.weights: has 3 entries");
    expect_refused(
        "force_text", [](json& j) { return j["examples"][1]["force_n"] = "three", std::string(); },
        "examples[1].force_n: expected a number");
}

TEST(BadModel, ZeroSigmaHIsRefused) {
    expect_refused(
        "sigma_zero",
        [](json& j) {
            return j["sigma_h"] = {0, 0, 0}, std::string();
        },
        "sigma_h: must be a non-zero direction");
}

TEST(BadModel, NumberBeyondDouble) {
    expect_refused(
        "1e999",
        [](json& j) {
            std::string t = j.dump(2);
            t.replace(t.find("\"components\": 4"), 15, "\"components\": 1e999");
            return t;
        },
        "out of range");
}

TEST(BadModel, ImageOfTheWrongSize) {
    expect_refused(
        "resolution_lies", [](json& j) { return j["resolution"]["width"] = 31, std::string(); },
        "but the model's resolution is 31x32", "eigen.exr");
}

TEST(BadModel, CliNamesTheFile) {
    std::string dir = good_model_copy("cli");
    json j = json::parse(blanch::read_text_file(dir + "/model.json"));
    j.erase("files");
    blanch::write_text_file(dir + "/model.json", j.dump(2));
    auto r = fixture::run_blanch("bake --model \"" + dir + "\" -o \"" + dir + "/bake\" -q");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("blanch: error: " + dir + "/model.json: files: missing"),
              std::string::npos)
        << r.output;
}

TEST(ModelAtomicity, RefitReplacesTheModelUnderTheSameNames) {
    std::string dir = good_model_copy("refit");
    auto before = folder_bytes(dir);
    FingertipModel m = load_model(dir);
    m.sigma_h = blanch::normalize(blanch::Rgb(0.2f, 0.7f, 0.6f));
    save_model(m, dir);
    auto after = folder_bytes(dir);
    std::vector<std::string> names;
    for (const auto& [name, bytes] : after) names.push_back(name);
    EXPECT_EQ(names, (std::vector<std::string>{"base.exr", "eigen.exr", "mask.exr", "model.json"}));
    EXPECT_NE(after["model.json"], before["model.json"]);
    EXPECT_FLOAT_EQ(load_model(dir).sigma_h.x, m.sigma_h.x);
}

TEST(ModelAtomicity, AFitFailingAtAnyFileLeavesTheOldModelByteIdentical) {
    SynthOptions o = fixture::small_synth(1, 0.004);
    o.width = o.height = 32;
    o.count = 3;
    std::string set = fixture::synth_set("model_edge", o);
    for (const char* file : {"eigen", "mask", "base", "model.json"}) {
        std::string dir = good_model_copy(std::string("fail_") + file);
        auto before = folder_bytes(dir);
        std::string cmd = std::string("BLANCH_TEST_FAIL_WRITE=") + dir + "/" + file + " \"" +
                          blanch_binary() + "\" fit \"" + set + "\" -o \"" + dir +
                          "\" --resolution 24 --no-report -q >/dev/null 2>&1";
        int status = std::system(cmd.c_str());
        EXPECT_NE(WEXITSTATUS(status), 0) << file;
        EXPECT_EQ(folder_bytes(dir), before) << "failing at " << file;
        EXPECT_EQ(load_model(dir).width(), 32) << file;
    }
}
