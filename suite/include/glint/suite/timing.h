// Wall-clock timing for the benchmarks (glint bench, glint_render_bench): the median of repeated
// runs after one warm-up run, with the minimum and maximum. Measurements of the machine they ran
// on, printed, never asserted by a test.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace glint::suite {

struct Timing {
    double median = 0, min = 0, max = 0;  // milliseconds
};

// Runs f once untimed, then `reps` times timed (reps ≥ 1).
template <class F> Timing timeIt(int reps, F&& f) {
    f();
    std::vector<double> ms;
    for (int r = 0; r < std::max(reps, 1); ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    const std::size_t n = ms.size();
    return {n % 2 ? ms[n / 2] : (ms[n / 2 - 1] + ms[n / 2]) / 2, ms.front(), ms.back()};
}

}  // namespace glint::suite
