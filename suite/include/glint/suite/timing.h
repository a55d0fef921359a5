// Wall-clock timing for the benchmarks (glint bench, glint_render_bench): medians of repeated
// runs after one warm-up run, with the minimum and maximum. Measurements of the machine they ran
// on, printed, never asserted by a test.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

namespace glint::suite {

struct Timing {
    double median = 0, min = 0, max = 0;  // milliseconds (or a plain ratio, for PairTiming::ratio)
};

[[nodiscard]] inline Timing summarize(std::vector<double> samples) {
    if (samples.empty()) return {};
    std::sort(samples.begin(), samples.end());
    const std::size_t n = samples.size();
    return {n % 2 ? samples[n / 2] : (samples[n / 2 - 1] + samples[n / 2]) / 2, samples.front(), samples.back()};
}

template <class F> double elapsedMs(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Runs f once untimed, then `reps` times timed (reps ≥ 1).
template <class F> Timing timeIt(int reps, F&& f) {
    f();
    std::vector<double> ms;
    for (int r = 0; r < std::max(reps, 1); ++r) ms.push_back(elapsedMs(f));
    return summarize(std::move(ms));
}

// Two contenders timed in alternation (a, b, a, b, …, after one warm-up of each), so that a
// machine whose speed drifts during the run slows both alike; `ratio` summarizes a/b per pair.
struct PairTiming {
    Timing a, b, ratio;
};

template <class A, class B> PairTiming timePair(int reps, A&& a, B&& b) {
    a();
    b();
    std::vector<double> ta, tb, ratio;
    for (int r = 0; r < std::max(reps, 1); ++r) {
        ta.push_back(elapsedMs(a));
        tb.push_back(elapsedMs(b));
        ratio.push_back(ta.back() / tb.back());
    }
    return {summarize(std::move(ta)), summarize(std::move(tb)), summarize(std::move(ratio))};
}

}  // namespace glint::suite
