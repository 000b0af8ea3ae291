// Bad example sets: each is an InputError naming the file (and line), exit 2 from the CLI.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image.h"
#include "fitting/fit.h"
#include "synth_fixture.h"

namespace fs = std::filesystem;
using namespace blanch::fitting;

namespace {

// A fresh copy of a tiny good set (3 examples, 32²) to break.
std::string copy_of_tiny_set(const std::string& name) {
    SynthOptions o = fixture::small_synth(1, 0.004);
    o.width = o.height = 32;
    o.count = 3;
    std::string good = fixture::synth_set("tiny", o);
    fs::path dst = fixture::scratch_dir() / ("bad_" + name);
    fs::remove_all(dst);
    fs::copy(good, dst, fs::copy_options::recursive);
    return dst.string();
}

void write_forces(const std::string& dir, const std::string& csv) {
    blanch::write_text_file(dir + "/forces.csv", csv);
}

// Runs the whole API path (read, prepare, fit) and returns the InputError.
blanch::InputError api_error(const std::string& dir) {
    try {
        FitOptions o;
        o.resolution = 32;
        fit_model(prepare_examples(read_example_set(dir), o), o);
    } catch (const blanch::InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for " << dir;
    return blanch::InputError("", "");
}

void expect_cli_error(const std::string& dir, const std::string& file_named) {
    auto r = fixture::run_blanch("fit \"" + dir + "\" -o \"" + dir + "/model\" --no-report");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("blanch: error: " + file_named), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/model/model.json"));
}

}  // namespace

TEST(BadInput, GoodTinySetFits) {
    std::string dir = copy_of_tiny_set("good");
    auto r = fixture::run_blanch("fit \"" + dir + "\" -o \"" + dir + "/model\" --resolution 32");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir + "/model/model.json"));
    EXPECT_TRUE(fs::exists(dir + "/model/report/coefficients.png"));
}

TEST(BadInput, FewerThanTwoExamplesCli) {
    std::string dir = copy_of_tiny_set("one");
    write_forces(dir, "image,force_n\nex00.png,0\n");
    expect_cli_error(dir, dir + "/forces.csv");
}

TEST(BadInput, ImagesOfDifferentSizesCliNamesTheOddOne) {
    std::string dir = copy_of_tiny_set("sizes");
    blanch::Image img(40, 32, 3);
    blanch::write_png(dir + "/ex01.png", img);
    expect_cli_error(dir, dir + "/ex01.png");
}

TEST(BadInput, RowNamingAMissingImageCliNamesLine) {
    std::string dir = copy_of_tiny_set("missing");
    write_forces(dir, "image,force_n\nex00.png,0\nex01.png,3\nnope.png,5\n");
    expect_cli_error(dir, dir + "/forces.csv:4:");
}

TEST(BadInput, ForceNotAFiniteNonNegativeNumber) {
    for (std::string bad : {"abc", "-1", "nan", "inf", ""}) {
        std::string dir = copy_of_tiny_set("force");
        write_forces(dir, "image,force_n\nex00.png,0\nex01.png," + bad + "\nex02.png,5\n");
        blanch::InputError e = api_error(dir);
        EXPECT_EQ(e.file(), dir + "/forces.csv") << bad;
        EXPECT_EQ(e.line(), 3) << bad;
    }
}

TEST(BadInput, DuplicateForceIsRefused) {
    std::string dir = copy_of_tiny_set("dup");
    write_forces(dir, "image,force_n\nex00.png,0\nex01.png,3\nex02.png,3\n");
    blanch::InputError e = api_error(dir);
    EXPECT_EQ(e.file(), dir + "/forces.csv");
    EXPECT_EQ(e.line(), 4);
    EXPECT_NE(std::string(e.what()).find("duplicate force"), std::string::npos);
}

TEST(BadInput, NoZeroForceExample) {
    std::string dir = copy_of_tiny_set("nozero");
    write_forces(dir, "image,force_n\nex00.png,1\nex01.png,3\nex02.png,5\n");
    blanch::InputError e = api_error(dir);
    EXPECT_EQ(e.file(), dir + "/forces.csv");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("zero-force"), std::string::npos);
}

TEST(BadInput, UnreadableImage) {
    std::string dir = copy_of_tiny_set("corrupt");
    blanch::write_text_file(dir + "/ex02.png", "this is not a PNG");
    EXPECT_EQ(api_error(dir).file(), dir + "/ex02.png");
}

TEST(BadInput, EmptyMask) {
    std::string dir = copy_of_tiny_set("mask");
    blanch::write_png(dir + "/mask.png", blanch::Image(32, 32, 1), false);
    blanch::InputError e = api_error(dir);
    EXPECT_EQ(e.file(), dir + "/mask.png");
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
}

TEST(BadInput, MissingPressureGridNamesTheImage) {
    std::string dir = copy_of_tiny_set("pressure");
    fs::remove(dir + "/forces.csv");
    fs::remove(dir + "/pressure/ex01.csv");
    EXPECT_EQ(api_error(dir).file(), dir + "/ex01.png");
}

TEST(BadInput, UsageErrorsExitTwo) {
    EXPECT_EQ(fixture::run_blanch("fit").exit_code, 2);
    EXPECT_EQ(fixture::run_blanch("synth --size 12").exit_code, 2);
    EXPECT_EQ(fixture::run_blanch("fit --help").exit_code, 0);
}

TEST(BadInput, ForcesCsvWithAUtf8BomIsAccepted) {
    std::string dir = copy_of_tiny_set("bom");
    std::string csv = blanch::read_text_file(dir + "/forces.csv");
    write_forces(dir, "\xEF\xBB\xBF" + csv);
    EXPECT_EQ(read_example_set(dir).examples.size(), 3u);
}

TEST(BadInput, ForceOf1e300NewtonsNamesTheLine) {
    std::string dir = copy_of_tiny_set("huge_force");
    write_forces(dir, "image,force_n\nex00.png,0\nex01.png,1e300\nex02.png,1e301\n");
    blanch::InputError e = api_error(dir);
    EXPECT_EQ(e.file(), dir + "/forces.csv");
    EXPECT_EQ(e.line(), 3);
    expect_cli_error(dir, dir + "/forces.csv:3:");
}
