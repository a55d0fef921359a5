// A team of worker threads that a Renderer keeps across frames, and that runs each parallel phase
// of a frame (the vertex stage, assembly, the bands) as contiguous chunks of an index range.
//
// Nothing here knows about GL: the pipeline hands it loops whose split depends only on their
// length and the chunk count, never on timing, so that results do not depend on it.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace glint::runtime {

// The calling thread and size() − 1 workers. Each parallel phase is handed out by bumping
// `phase_`; between phases the workers poll it, yielding the CPU at each look, for up to kSpin
// before they sleep on it, so that a phase following a short serial step starts at once. rest()
// sends them to sleep without polling, for the time between frames.
// (Starting threads per phase cost more than the vertex stage itself on a 2-core machine: a
// halted vCPU takes that long to wake. Polling without yielding was worse still whenever a worker
// shared a CPU with the caller: it held the CPU for whole time slices.)
class Team {
public:
    // How a worker is started: std::thread's constructor, or a stand-in that fails (tests).
    using StartThread = std::thread (*)(std::function<void()>);
    static std::thread startThread(std::function<void()> f) { return std::thread(std::move(f)); }

    // Throws std::runtime_error when a worker cannot be started (the system's thread limit), after
    // joining those that were: a std::thread destroyed while joinable would call std::terminate.
    explicit Team(int threads, StartThread startWorker = &startThread) : size_(std::max(threads, 1)) {
        workers_.reserve(std::size_t(size_ - 1));
        for (int t = 1; t < size_; ++t) {
            try {
                workers_.push_back(startWorker([this, t] { serve(std::size_t(t)); }));
            } catch (const std::exception& e) {
                stopWorkers();
                throw std::runtime_error("render: could not start thread " + std::to_string(t + 1) + " of " +
                                         std::to_string(size_) + ": " + e.what());
            }
        }
    }
    Team(const Team&) = delete;
    Team& operator=(const Team&) = delete;
    [[nodiscard]] int size() const { return size_; }
    ~Team() { stopWorkers(); }

    // Runs body(chunk, begin, end) over [0, n) split into contiguous chunks of at least minChunk,
    // at most maxChunks and size() of them, one thread each; chunk 0 runs on the calling thread.
    // The split depends only on n and the chunk count, never on timing.
    template <class Body> void run(std::size_t n, int maxChunks, std::size_t minChunk, Body&& body) {
        const std::size_t chunks = std::clamp<std::size_t>(n / std::max<std::size_t>(minChunk, 1), 1,
                                                           std::size_t(std::clamp(maxChunks, 1, size_)));
        if (chunks == 1) {
            body(std::size_t(0), std::size_t(0), n);
            return;
        }
        using B = std::remove_reference_t<Body>;
        start({n, chunks, [](void* f, std::size_t c, std::size_t b, std::size_t e) { (*static_cast<B*>(f))(c, b, e); },
               static_cast<void*>(&body), false});
        std::exception_ptr failure;
        try {
            body(std::size_t(0), std::size_t(0), n / chunks);
        } catch (...) {
            failure = std::current_exception();  // rethrown once the workers are done with `body`
        }
        awaitAcknowledged();
        if (failure) std::rethrow_exception(failure);
    }

    // Runs body(worker, item) for items 0 … n − 1, taken in turn by up to maxWorkers threads
    // (worker 0 the calling one, at most size()): which worker takes which item depends on
    // timing, so that body's result must not.
    template <class Body> void forEachItem(std::size_t n, int maxWorkers, Body&& body) {
        const int workers = int(std::clamp<std::size_t>(n, 1, std::size_t(std::clamp(maxWorkers, 1, size_))));
        std::atomic<std::size_t> next{0};
        run(std::size_t(workers), workers, 1, [&](std::size_t worker, std::size_t, std::size_t) {
            for (std::size_t item = next++; item < n; item = next++) body(worker, item);
        });
    }

    // Until the next run(), the workers sleep instead of polling: a caller that is done with the
    // team for a while (between frames) leaves the CPUs to others.
    void rest() {
        if (size_ == 1) return;
        start({0, 0, nullptr, nullptr, true});
        awaitAcknowledged();
    }

private:
    void stopWorkers() {
        stop_.store(true, std::memory_order_relaxed);
        phase_.fetch_add(1, std::memory_order_release);
        phase_.notify_all();
        for (std::thread& w : workers_) w.join();
        workers_.clear();
    }

    struct Job {
        std::size_t n = 0, chunks = 0;
        void (*call)(void*, std::size_t, std::size_t, std::size_t) = nullptr;
        void* body = nullptr;
        bool rest = false;  // sleep until the next phase without polling
    };
    static constexpr auto kSpin = std::chrono::milliseconds(2);

    void start(const Job& job) {
        job_ = job;
        // Every worker acknowledges every phase, so that none still reads job_ when the next is set.
        pending_.store(size_ - 1, std::memory_order_relaxed);
        phase_.fetch_add(1, std::memory_order_release);
        phase_.notify_all();
    }
    void awaitAcknowledged() {
        awaitChange(pending_, [&] { return pending_.load(std::memory_order_acquire) == 0; }, true);
    }

    // Polls done(), yielding in between, for up to kSpin (not at all unless `poll`), then sleeps
    // on `a` between checks.
    template <class T, class Done> static void awaitChange(std::atomic<T>& a, Done done, bool poll) {
        const auto start = std::chrono::steady_clock::now();
        for (unsigned spin = 0; !done(); ++spin) {
            if (poll) {
                std::this_thread::yield();
                if (spin % 16 != 15 || std::chrono::steady_clock::now() - start <= kSpin) continue;
            }
            const T seen = a.load(std::memory_order_acquire);
            if (!done()) a.wait(seen, std::memory_order_acquire);
        }
    }

    void serve(std::size_t t) {
        std::uint64_t seen = 0;
        bool poll = true;
        for (;;) {
            awaitChange(phase_, [&] { return phase_.load(std::memory_order_acquire) != seen; }, poll);
            seen = phase_.load(std::memory_order_acquire);
            if (stop_.load(std::memory_order_relaxed)) return;
            const Job job = job_;
            poll = !job.rest;
            if (t < job.chunks) job.call(job.body, t, job.n * t / job.chunks, job.n * (t + 1) / job.chunks);
            if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
        }
    }

    int size_;
    std::vector<std::thread> workers_;
    Job job_;
    std::atomic<std::uint64_t> phase_{0};
    std::atomic<int> pending_{0};
    std::atomic<bool> stop_{false};
};

}  // namespace glint::runtime
