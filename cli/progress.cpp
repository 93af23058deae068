#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace solidkit::cli {
namespace {

constexpr auto kFirstDraw = std::chrono::seconds(1);
constexpr auto kRedraw = std::chrono::milliseconds(100);
constexpr int kWidth = 24;  // cells of the bar

}  // namespace

ProgressBar::ProgressBar(std::string label) : ProgressBar(std::move(label), isatty(STDERR_FILENO) == 1) {}

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), start_(Clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() { clear(); }

bool ProgressBar::due(Clock::time_point now) const {
    return enabled_ && !(now - start_ < kFirstDraw || (drawn_ && now - last_ < kRedraw));
}

void ProgressBar::update(std::string_view stage, double fraction, std::string_view detail) {
    const Clock::time_point now = Clock::now();
    if (!due(now)) return;
    last_ = now;
    fraction = std::clamp(fraction, 0.0, 1.0);
    const int filled = static_cast<int>(fraction * kWidth + 0.5);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.append(static_cast<size_t>(kWidth - filled), '.');
    const double seconds = std::chrono::duration<double>(now - start_).count();
    // \r and erase-to-end-of-line: the line is rewritten in place.
    std::fprintf(stderr, "\r%s: %.*s [%s] %3d%% %.*s %.0fs\033[K", label_.c_str(), static_cast<int>(stage.size()), stage.data(),
                 bar.c_str(), static_cast<int>(fraction * 100 + 0.5), static_cast<int>(detail.size()), detail.data(), seconds);
    std::fflush(stderr);
    drawn_ = true;
}

void ProgressBar::clear() {
    if (!drawn_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
}

std::function<void(size_t)> ProgressBar::counter(std::string stage, size_t total, std::string unit) {
    if (!enabled_) return {};
    return [this, stage = std::move(stage), total, unit = std::move(unit), begun = Clock::now()](size_t done) {
        const Clock::time_point now = Clock::now();
        if (!due(now)) return;  // before any formatting: a loop may call this at every step
        const double seconds = std::chrono::duration<double>(now - begun).count();
        const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0;
        char pace[64] = "";
        if (rate > 0 && done < total)
            std::snprintf(pace, sizeof pace, ", %.3g a second, %.0fs left", rate, static_cast<double>(total - done) / rate);
        update(stage, total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total),
               std::to_string(done) + "/" + std::to_string(total) + " " + unit + pace);
    };
}

}  // namespace solidkit::cli
