// A one-line progress display on stderr for long commands (decompose): drawn
// only when stderr is a terminal, so pipelines and logs never see it; first
// drawn after a second, so quick runs stay silent; redrawn at most ten times
// a second; cleared when the work ends or the bar goes out of scope.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace solidkit::cli {

class ProgressBar {
public:
    // `label`: the command's name, shown first. `enabled`: whether to draw at
    // all; by default, whether stderr is a terminal.
    explicit ProgressBar(std::string label);
    ProgressBar(std::string label, bool enabled);
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    // `fraction` in [0, 1] of the current `stage`, and a short detail.
    void update(std::string_view stage, double fraction, std::string_view detail);
    // Clears the line (if drawn); later updates draw again.
    void clear();
    // A count's progress (the core's BatchProgress): "<done>/<total> <unit>,
    // <rate> a second, <N>s left" in `stage`, the rate since the counter was
    // made; an empty function when the bar does not draw, so that the work
    // makes no calls. Cheap between redraws (a clock read). The bar must
    // outlive it.
    std::function<void(size_t done)> counter(std::string stage, size_t total, std::string unit);
    // Whether the bar draws at all (stderr a terminal, by default): commands
    // ask for progress reports only then.
    bool enabled() const { return enabled_; }

private:
    using Clock = std::chrono::steady_clock;
    bool due(Clock::time_point now) const;  // whether an update now would draw
    std::string label_;
    bool enabled_;
    bool drawn_ = false;
    Clock::time_point start_, last_;
};

}  // namespace solidkit::cli
