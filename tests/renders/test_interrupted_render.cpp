// Ctrl-C on a plain `blanch render` (no time limit, no checkpoint): a real SIGINT to a real
// process, sent once its progress bar shows the render under way (it runs on a pseudo-terminal,
// where the bar is drawn). The render is progressive, so the EXR it writes is whole: every pixel
// holds at least the completed rounds (and at most the round in flight), the samples layer says
// how many, the summary's mean is that layer's mean, and the exit code is 130.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/image.h"
#include "renders/render_image.h"
#include "support/scratch_dir.h"
#include "support/test_paths.h"

using namespace blanch;

namespace {

// Reads what the child writes to the terminal until `until` returns true or the child closes it
// (EOF / EIO), at most `timeout_s` seconds of silence. Returns whether `until` was met.
template <typename Until>
bool read_terminal(int master, std::string& out, Until until, int timeout_s = 120) {
    char buf[4096];
    for (;;) {
        if (until(out)) return true;
        pollfd p{master, POLLIN, 0};
        if (poll(&p, 1, timeout_s * 1000) <= 0) return false;
        const ssize_t n = read(master, buf, sizeof buf);
        if (n <= 0) return false;
        out.append(buf, size_t(n));
    }
}

int channel(const Image& film, const std::string& name) {
    auto it = std::find(film.channel_names.begin(), film.channel_names.end(), name);
    return it == film.channel_names.end() ? -1 : int(it - film.channel_names.begin());
}

}  // namespace

TEST(InterruptedRender, SigintWritesAWholeImageWithHonestSampleCounts) {
    const auto dir = blanch::testing::scratch_dir("interrupted_render");
    const std::string exr = (dir / "i.exr").string();
    const int spp = 1 << 20;
    // Everything the child needs is built before the fork (the test process may have threads).
    const std::string bin = blanch::testing::blanch_binary(), spp_arg = std::to_string(spp);
    int master = -1;
    const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        execl(bin.c_str(), bin.c_str(), "render", "--res", "48x32", "--spp", spp_arg.c_str(),
              "--threads", "2", "-o", exr.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    std::string out;
    // The bar's "elapsed" appears once samples have been taken: the render is under way.
    const bool under_way = read_terminal(
        master, out, [](const std::string& o) { return o.find("elapsed") != std::string::npos; });
    kill(pid, SIGINT);
    read_terminal(master, out, [](const std::string&) { return false; });  // to the end
    close(master);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(under_way) << out;
    ASSERT_TRUE(WIFEXITED(status)) << out;
    EXPECT_EQ(WEXITSTATUS(status), 130) << out;

    Image film = read_image(exr, false);
    const int samples = channel(film, "samples"), alpha = channel(film, "A");
    ASSERT_GE(samples, 0);
    ASSERT_GE(alpha, 0);
    const size_t n = size_t(film.width) * size_t(film.height);
    float lo = 1e30f, hi = 0;
    double sum = 0;
    size_t hand = 0;
    for (size_t p = 0; p < n; ++p) {
        const float s = film.pixels[p * size_t(film.channels) + size_t(samples)];
        lo = std::min(lo, s);
        hi = std::max(hi, s);
        sum += s;
        EXPECT_EQ(std::fmod(s, 16.0f), 0.0f) << "pixel " << p << " kept part of a packet";
        const float* px = &film.pixels[p * size_t(film.channels)];
        for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(px[c]));
        if (px[alpha] > 0.5f) {
            ++hand;
            EXPECT_GT(px[0] + px[1] + px[2], 0.0f) << "pixel " << p << " on the hand is black";
        }
    }
    EXPECT_GT(hand, n / 10);
    EXPECT_GE(lo, 16.0f) << "a pixel lacks the first round";
    EXPECT_LT(hi, float(spp));
    // Every pixel is within one round: at least where the round in flight began.
    const std::vector<int> ends = round_ends(spp, true, 16);
    const auto next = std::upper_bound(ends.begin(), ends.end(), int(lo));
    ASSERT_NE(next, ends.end());
    EXPECT_LE(hi, float(*next)) << "samples " << lo << " .. " << hi;
    // The summary's mean is the samples layer's.
    const double mean = sum / double(n);
    const auto at = out.find(" spp (mean; at most ");
    ASSERT_NE(at, std::string::npos) << out;
    const auto start = out.rfind(' ', at - 1) + 1;
    EXPECT_NEAR(std::stod(out.substr(start, at - start)), mean, 0.051) << out;
    EXPECT_NE(out.find("interrupted"), std::string::npos) << out;
}
