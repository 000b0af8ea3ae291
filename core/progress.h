// Progress reporting for long work: when stderr is a terminal, a live bar with percent,
// elapsed time, ETA and a rate (e.g. samples/s); otherwise one summary line at the end.
// Thread-safe: workers call advance() concurrently; redraws are rate-limited.
#pragma once
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>

namespace blanch {

class Progress {
  public:
    /// Seconds on a monotonic clock.
    using Clock = std::function<double()>;
    /// `total` units of work (e.g. tiles); `rate_unit` names what advance()'s `count` counts
    /// (e.g. "samples"). quiet: print nothing at all. `clock`: the time the bar, its rate and
    /// its redraw limit read (default: std::chrono::steady_clock), given by tests.
    Progress(std::string label, uint64_t total, std::string rate_unit, bool quiet,
             Clock clock = {});
    ~Progress();
    /// Marks `units` more of the total done, and `count` more of the rate unit.
    void advance(uint64_t units, uint64_t count);
    /// Prints the final line ("label: 100% in 3.2 s, 1.2 M samples/s"); idempotent.
    void finish();
    double elapsed_s() const;

  private:
    void draw(bool final_line);
    std::string label_, unit_;
    uint64_t total_;
    bool quiet_, tty_;
    std::atomic<uint64_t> done_{0}, count_{0};
    Clock clock_;
    double start_s_;
    std::mutex draw_mutex_;
    double last_draw_s_;
    bool finished_ = false;
};

}  // namespace blanch
