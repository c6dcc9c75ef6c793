#pragma once
// A deterministic parallel loop over [0, count): items are handed out one at a time to worker
// threads; the result of each item must depend on the item only (the callers write into their
// own slot), so the outcome is the same for any thread count. The first exception of any worker
// is rethrown after all have stopped.

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace sssval::render {

/// \param body called as body(worker, item); worker in [0, Workers(threads, count))
template <class Body>
void ParallelItems(std::size_t count, unsigned workers, Body&& body) {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::vector<std::exception_ptr> errors(workers);
    auto work = [&](unsigned id) {
        try {
            while (!stop.load(std::memory_order_relaxed)) {
                const std::size_t i = next.fetch_add(1);
                if (i >= count) break;
                body(id, i);
            }
        } catch (...) {
            errors[id] = std::current_exception();
            stop.store(true);
        }
    };
    std::vector<std::thread> pool;
    for (unsigned id = 1; id < workers; ++id) pool.emplace_back(work, id);
    work(0);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

/// \brief Worker threads for `threads` (0 = all cores), at most `count`, at least 1.
inline unsigned Workers(int threads, std::size_t count) {
    unsigned n = threads > 0 ? static_cast<unsigned>(threads)
                             : std::max(1u, std::thread::hardware_concurrency());
    if (count < n) n = static_cast<unsigned>(std::max<std::size_t>(count, 1));
    return n;
}

}  // namespace sssval::render
