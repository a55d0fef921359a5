// The worker threads (src/runtime/team.h) and the thread count a render uses.
#include "runtime/team.h"

#include "glint/reference/render.h"

#include "render_helpers.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <cstddef>
#include <system_error>
#include <vector>

using namespace glint;

namespace {

// Starts the first three workers, then fails as std::thread does at the system's thread limit.
std::atomic<int> started{0};
std::thread startThreeThenFail(std::function<void()> f) {
    if (started.fetch_add(1) >= 3) throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
    return std::thread(std::move(f));
}

}  // namespace

TEST_CASE("reference.team.a_failed_thread_start_joins_the_started_ones_and_throws", "[unit]") {
    // Before: the three started threads were destroyed joinable, and std::terminate ended the run.
    started = 0;
    REQUIRE_THROWS_WITH(runtime::Team(8, &startThreeThenFail), Catch::Contains("could not start thread 5 of 8"));
    REQUIRE(started == 4);
}

TEST_CASE("reference.team.runs_every_chunk_and_item_once", "[unit]") {
    runtime::Team team(4);
    std::vector<int> hits(1000, 0);
    team.run(hits.size(), 4, 1, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++hits[i];
    });
    team.forEachItem(hits.size(), 4, [&](std::size_t, std::size_t i) { ++hits[i]; });
    team.rest();
    team.run(hits.size(), 4, 1, [&](std::size_t, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++hits[i];
    });
    for (std::size_t i = 0; i < hits.size(); ++i) {
        INFO("item " << i);
        REQUIRE(hits[i] == 3);
    }
}

TEST_CASE("reference.render.a_huge_thread_count_is_clamped", "[unit]") {
    // A million threads asked for: kMaxRenderThreads are started, and the image is the one-thread one.
    SceneDesc s = test::windowScene(32, 32);
    s.objects.push_back(test::object(Primitive::triangles, {{1, 1, 0}, {30, 2, 0}, {12, 29, 0}}));
    const RefImage one = render(s, Policy{}, {1});
    const RefImage many = render(s, Policy{}, {1000000});
    REQUIRE(many.color.pixels == one.color.pixels);
    REQUIRE(many.coverage == one.coverage);
    REQUIRE(many.candidates == one.candidates);
}
