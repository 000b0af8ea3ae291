// Progress outside a terminal: exactly one summary line on finish, nothing before it or when
// quiet; on a terminal (a pseudo-terminal here): a rate-limited bar redrawn with '\r';
// concurrent advance() from several threads is counted exactly.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "core/progress.h"
#include "support/scratch_dir.h"

using namespace blanch;

namespace {

// Runs f with fd 2 redirected to a file (never a terminal) and returns what it wrote.
template <class F>
std::string capture_stderr(F f) {
    std::string path = (blanch::testing::scratch_dir("progress") / "stderr.txt").string();
    std::fflush(stderr);
    int saved = dup(2);
    FILE* file = std::fopen(path.c_str(), "w");
    dup2(fileno(file), 2);
    f();
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    std::fclose(file);
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::filesystem::remove(path);
    return ss.str();
}

}  // namespace

// Bytes written so far to fd 2 (a regular file while captured).
off_t stderr_size() {
    std::fflush(stderr);
    struct stat st {};
    fstat(2, &st);
    return st.st_size;
}

TEST(Progress, NonTerminalPrintsOneSummaryLineOnFinish) {
    off_t before_finish = -1;
    std::string out = capture_stderr([&] {
        Progress p("render", 10, "samples", false);
        for (int i = 0; i < 10; ++i) p.advance(1, 123456);
        before_finish = stderr_size();
        p.finish();
        p.finish();  // idempotent
    });
    EXPECT_EQ(before_finish, 0);
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_EQ(out.back(), '\n');
    EXPECT_EQ(out.find('\r'), std::string::npos);
    EXPECT_EQ(out.rfind("render: done in ", 0), 0u) << out;
    EXPECT_NE(out.find(" samples/s)"), std::string::npos) << out;
}

TEST(Progress, DestructorFinishesAnUnfinishedRun) {
    std::string out = capture_stderr([] {
        Progress p("fit", 3, "", false);
        p.advance(1, 0);
    });
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_EQ(out.rfind("fit: stopped at 33% after ", 0), 0u) << out;
    EXPECT_EQ(out.find("/s"), std::string::npos) << out;  // no rate unit, no rate
}

TEST(Progress, QuietPrintsNothing) {
    std::string out = capture_stderr([] {
        Progress p("quiet", 5, "samples", true);
        p.advance(5, 100);
        p.finish();
    });
    EXPECT_EQ(out, "");
}

TEST(Progress, ConcurrentAdvanceIsCountedExactly) {
    std::string out = capture_stderr([] {
        Progress p("tiles", 4000, "tiles", false);
        std::vector<std::thread> workers;
        for (int t = 0; t < 4; ++t)
            workers.emplace_back([&p] {
                for (int i = 0; i < 1000; ++i) p.advance(1, 1);
            });
        for (auto& w : workers) w.join();
        EXPECT_GE(p.elapsed_s(), 0.0);
    });
    EXPECT_EQ(out.rfind("tiles: done in ", 0), 0u) << out;  // all 4000 units arrived
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

// On a terminal (a pty), driven by a clock the test sets: 128 advances 1/256 s apart (half a
// second, no sleeping). At most ten redraws a second means a redraw at the first advance
// 0.1 s or more after the last one: at 26, 52, 78 and 104/256 s, four bars. The first bar's
// figures follow from its time: 26 of 128 units at 0.1015625 s, ETA 0.4 s, 26 x 2e6 samples
// in that time, 512 M samples/s.
TEST(Progress, TerminalRedrawsOneLineAtMostTenTimesASecond) {
    int master = -1, slave = -1;
    ASSERT_EQ(openpty(&master, &slave, nullptr, nullptr, nullptr), 0);
    std::fflush(stderr);
    int saved = dup(2);
    dup2(slave, 2);
    double now_s = 1000;
    {
        Progress p("bake", 128, "samples", false, [&now_s] { return now_s; });
        for (int i = 1; i <= 128; ++i) {
            now_s = 1000 + i / 256.0;
            p.advance(1, 2'000'000);
        }
        p.finish();
    }
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    close(slave);
    fcntl(master, F_SETFL, O_NONBLOCK);
    std::string out;
    char buf[4096];
    for (ssize_t n; (n = read(master, buf, sizeof buf)) > 0;) out.append(buf, size_t(n));
    close(master);
    size_t bars = 0;
    for (size_t at = 0; (at = out.find("\rbake [", at)) != std::string::npos; ++at) ++bars;
    EXPECT_EQ(bars, 4u) << out;
    const size_t first = out.find("\rbake [");
    ASSERT_NE(first, std::string::npos) << out;
    const std::string bar = out.substr(first, out.find("\033[K", first) - first);
    EXPECT_NE(bar.find("] 20%  elapsed 0.1s  ETA 0.4s  512.00 M samples/s"), std::string::npos)
        << bar;
    EXPECT_NE(out.find("bake: done in 0.5 s (512.00 M samples/s)"), std::string::npos) << out;
    // The bar is overwritten in place: only the summary ends a line.
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}
