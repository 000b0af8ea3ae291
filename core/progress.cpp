// Progress reporting on stderr. On a terminal: one line redrawn in place ('\r') at most ten
// times a second, "label [####....] 42%  elapsed 3.1s  ETA 4.2s  1.23 M samples/s". Elsewhere
// (logs, CI): silence until finish(), then one summary line, so logs hold no bar litter.
// Workers only touch atomics; a redraw happens when try_lock wins, so nobody waits on it.
#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace blanch {
namespace {

constexpr double kRedrawInterval_s = 0.1;
constexpr int kBarWidth = 30;

// "1.23 M samples/s", "523 samples/s".
std::string format_rate(double per_s, const std::string& unit) {
    static constexpr const char* kPrefix[] = {"", " k", " M", " G", " T"};
    int p = 0;
    while (per_s >= 1000 && p < 4) per_s /= 1000, ++p;
    char buf[64];
    std::snprintf(buf, sizeof buf, p == 0 ? "%.0f%s " : "%.2f%s ", per_s, kPrefix[p]);
    return buf + unit + "/s";
}

std::string format_seconds(double s) {
    char buf[32];
    if (s < 60)
        std::snprintf(buf, sizeof buf, "%.1fs", s);
    else if (s < 3600)
        std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else
        std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, int(s) / 60 % 60);
    return buf;
}

double steady_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

Progress::Progress(std::string label, uint64_t total, std::string rate_unit, bool quiet,
                   Clock clock)
    : label_(std::move(label)),
      unit_(std::move(rate_unit)),
      total_(total),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) == 1),
      clock_(clock ? std::move(clock) : Clock(steady_seconds)),
      start_s_(clock_()),
      last_draw_s_(start_s_) {}

Progress::~Progress() {
    finish();
}

void Progress::advance(uint64_t units, uint64_t count) {
    done_.fetch_add(units, std::memory_order_relaxed);
    count_.fetch_add(count, std::memory_order_relaxed);
    if (quiet_ || !tty_) return;
    std::unique_lock<std::mutex> lock(draw_mutex_, std::try_to_lock);
    if (!lock.owns_lock() || finished_) return;
    const double now = clock_();
    if (now - last_draw_s_ < kRedrawInterval_s) return;
    last_draw_s_ = now;
    draw(false);
}

void Progress::finish() {
    std::lock_guard<std::mutex> lock(draw_mutex_);
    if (finished_) return;
    finished_ = true;
    if (!quiet_) draw(true);
}

double Progress::elapsed_s() const {
    return clock_() - start_s_;
}

// Called with draw_mutex_ held.
void Progress::draw(bool final_line) {
    double t = elapsed_s();
    uint64_t done = std::min(done_.load(std::memory_order_relaxed), total_);
    double frac = total_ == 0 ? 1.0 : double(done) / double(total_);
    int percent = int(frac * 100);
    std::string rate;
    if (!unit_.empty() && t > 0) rate = format_rate(double(count_.load()) / t, unit_);
    std::string line;
    if (final_line) {
        char buf[96];
        if (done >= total_)
            std::snprintf(buf, sizeof buf, ": done in %.1f s", t);
        else
            std::snprintf(buf, sizeof buf, ": stopped at %d%% after %.1f s", percent, t);
        line = label_ + buf + (rate.empty() ? "" : " (" + rate + ")") + "\n";
        if (tty_) line = "\r\033[K" + line;  // replace the bar
    } else {
        int filled = int(frac * kBarWidth);
        line = "\r" + label_ + " [" + std::string(filled, '#') +
               std::string(kBarWidth - filled, '.') + "] " + std::to_string(percent) +
               "%  elapsed " + format_seconds(t) + "  ETA " +
               (done > 0 ? format_seconds(t * double(total_ - done) / double(done)) : "?") +
               (rate.empty() ? "" : "  " + rate) + "\033[K";
    }
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
}

}  // namespace blanch
