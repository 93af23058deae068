// What the bench/ drivers share: a steady clock in seconds, medians, and the
// FILE [--repeat N] [--obj OUT] argument loop.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

namespace solidkit::bench {

using Clock = std::chrono::steady_clock;

inline double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

inline double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The median time of `repeat` calls of pass(), after one untimed (warm-up).
template <class Pass>
double medianTime(Pass&& pass, int repeat) {
    pass();
    std::vector<double> t;
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = Clock::now();
        pass();
        t.push_back(seconds(t0, Clock::now()));
    }
    return median(t);
}

struct Args {
    std::string file;
    std::string obj;  // --obj OUT, where the driver takes it
    int repeat = 0;   // --repeat N; 0: the driver's default
    bool help = false;
};

// Parses FILE [--repeat N] [--obj OUT] [-h|--help]; false on anything else.
inline bool parseArgs(int argc, char** argv, bool takes_obj, Args& args) {
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--repeat" && i + 1 < argc) {
            args.repeat = std::atoi(argv[++i]);
            if (args.repeat < 1) return false;
        } else if (takes_obj && arg == "--obj" && i + 1 < argc) {
            args.obj = argv[++i];
        } else if (arg == "-h" || arg == "--help") {
            args.help = true;
        } else if (!arg.empty() && arg[0] == '-') {
            return false;
        } else if (args.file.empty()) {
            args.file = arg;
        } else {
            return false;
        }
    }
    return args.help || !args.file.empty();
}

}  // namespace solidkit::bench
