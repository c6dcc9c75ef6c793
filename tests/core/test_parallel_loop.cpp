// core/parallel_loop: every item exactly once for any worker count, a stop leaves a contiguous
// prefix finished, the error of the lowest failing item whatever the thread count, and the
// worker count rule.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/parallel_loop.h"

using sssval::ParallelItems;
using sssval::ParallelWorkers;

TEST_CASE("parallel loop: every item once, on workers in range", "[parallel_loop]") {
    for (unsigned workers : {1u, 2u, 3u, 8u}) {
        for (std::size_t count :
             {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
            std::vector<std::atomic<int>> seen(count);
            std::atomic<bool> bad_worker{false};
            const std::size_t finished =
                ParallelItems(count, workers, [&](unsigned id, std::size_t i) {
                    if (id >= workers) bad_worker = true;
                    seen[i].fetch_add(1);
                });
            CHECK(finished == count);
            CHECK_FALSE(bad_worker.load());
            for (std::size_t i = 0; i < count; ++i) CHECK(seen[i].load() == 1);
        }
    }
}

TEST_CASE("parallel loop: a stop leaves exactly a finished prefix", "[parallel_loop]") {
    // Worker 0 asks to stop after its third item; the others keep going until they see the
    // stop. Whatever the interleaving, the finished items must be [0, finished) (one worker:
    // exactly the three).
    for (unsigned workers : {1u, 2u, 4u}) {
        const std::size_t count = 10000;
        std::vector<std::atomic<int>> seen(count);
        int own = 0;
        const std::size_t finished = ParallelItems(count, workers, [&](unsigned id, std::size_t i) {
            seen[i].fetch_add(1);
            if (id != 0) return true;
            return ++own < 3;
        });
        CHECK(finished >= 3);
        if (workers == 1) CHECK(finished == 3);
        for (std::size_t i = 0; i < count; ++i) CHECK(seen[i].load() == (i < finished ? 1 : 0));
    }
}

TEST_CASE("parallel loop: the lowest failing item's error, for any worker count",
          "[parallel_loop]") {
    // Items 300 and 40 fail (40 takes longer, so that with several workers 300 often fails
    // first in time); the error rethrown must be item 40's every time.
    for (unsigned workers : {1u, 2u, 4u}) {
        for (int repeat = 0; repeat < 5; ++repeat) {
            std::string message;
            try {
                ParallelItems(1000, workers, [&](unsigned, std::size_t i) {
                    if (i == 40) {
                        std::this_thread::sleep_for(std::chrono::milliseconds(2));
                        throw std::runtime_error("item 40");
                    }
                    if (i == 300) throw std::runtime_error("item 300");
                });
            } catch (const std::runtime_error& e) {
                message = e.what();
            }
            CHECK(message == "item 40");
        }
    }
}

TEST_CASE("parallel loop: worker count", "[parallel_loop]") {
    CHECK(ParallelWorkers(3, 100) == 3);
    CHECK(ParallelWorkers(3, 2) == 2);
    CHECK(ParallelWorkers(3, 0) == 1);
    const unsigned all = std::max(1u, std::thread::hardware_concurrency());
    CHECK(ParallelWorkers(0, 1000000) == all);
}
