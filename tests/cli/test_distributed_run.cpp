// How a distributed `sssval mc` batch is handed out and sized (mc/run/distributed_run.h): the
// pieces that processes claim from one shared counter tile the batch in whole chunks, each
// chunk in exactly one piece, whatever the interleaving, and shrink as the batch runs out; the
// tally of the pieces, merged in any order, is bitwise the tally of the batch in one call; the
// next batch lasts about the time asked for at the group's rate.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <mutex>
#include <random>
#include <thread>
#include <tuple>
#include <vector>

#include "mc/run/distributed_run.h"
#include "mc/simulation.h"

using namespace sssval;

namespace {

// A SharedCounter for processes played by threads: LocalCounter behind a lock. The threads
// pause after each piece for a time drawn from a per-thread seeded generator, so that the
// claims interleave differently from run to run.
class ThreadedCounter final : public SharedCounter {
  public:
    std::uint64_t FetchAdd(std::uint64_t n) override {
        const std::lock_guard<std::mutex> lock(mutex_);
        return counter_.FetchAdd(n);
    }

  private:
    std::mutex mutex_;
    LocalCounter counter_;
};

// The pieces that `processes` threads claim of photons [first, first + count) starting at
// counter value `base`, each thread's in claim order.
std::vector<std::vector<PhotonShare>> ClaimConcurrently(ThreadedCounter& counter,
                                                        std::uint64_t base, std::uint64_t first,
                                                        std::uint64_t count, int processes,
                                                        unsigned workers, unsigned seed) {
    std::vector<std::vector<PhotonShare>> pieces(static_cast<std::size_t>(processes));
    std::vector<std::thread> threads;
    for (int p = 0; p < processes; ++p)
        threads.emplace_back([&, p] {
            std::mt19937 random(seed + static_cast<unsigned>(p));
            const std::uint64_t next = ClaimBatch(
                counter, base, first, count, processes, workers, [&](const PhotonShare& piece) {
                    pieces[static_cast<std::size_t>(p)].push_back(piece);
                    std::this_thread::sleep_for(std::chrono::microseconds(random() % 300));
                    return true;
                });
            const std::uint64_t chunks = (count + mc::kChunkPhotons - 1) / mc::kChunkPhotons;
            CHECK(next == base + BatchPieces(chunks, processes, workers).size() - 1 +
                              static_cast<std::uint64_t>(processes));
        });
    for (std::thread& t : threads) t.join();
    // Every process took one ticket past the last piece: the counter is at the next base.
    const std::uint64_t chunks = (count + mc::kChunkPhotons - 1) / mc::kChunkPhotons;
    CHECK(counter.FetchAdd(0) == base + BatchPieces(chunks, processes, workers).size() - 1 +
                                     static_cast<std::uint64_t>(processes));
    return pieces;
}

}  // namespace

TEST_CASE("BatchPieces: a 2P-th of what is left, at least a chunk per worker, to the end",
          "[mc_run]") {
    // 100 chunks, 2 processes: 25, then 75 / 4 = 18, 57 / 4 = 14, ... down to 1 chunk.
    const std::vector<std::uint64_t> starts = BatchPieces(100, 2, 1);
    REQUIRE(starts.size() >= 3);
    CHECK(starts[0] == 0);
    CHECK(starts[1] == 25);
    CHECK(starts[2] == 43);
    CHECK(starts[3] == 57);
    CHECK(starts.back() == 100);
    for (std::size_t i = 1; i < starts.size(); ++i) {
        CHECK(starts[i] > starts[i - 1]);
        if (i > 1) CHECK(starts[i] - starts[i - 1] <= starts[i - 1] - starts[i - 2]);  // shrink
    }
    CHECK(starts[starts.size() - 1] - starts[starts.size() - 2] == 1);
    // Never less than one chunk per worker, but for what is left at the end.
    const std::vector<std::uint64_t> four = BatchPieces(10, 3, 4);
    CHECK(four == std::vector<std::uint64_t>{0, 4, 8, 10});
    CHECK(BatchPieces(0, 2, 1) == std::vector<std::uint64_t>{0});
    CHECK_THROWS_AS(BatchPieces(10, 0, 1), BadInput);
    LocalCounter counter;
    CHECK(counter.FetchAdd(3) == 0);
    CHECK(counter.FetchAdd(1) == 3);
    CHECK(counter.FetchAdd(0) == 4);
}

TEST_CASE("ClaimBatch: the pieces of concurrent claimers tile the batch, each chunk once",
          "[mc_run]") {
    const std::uint64_t chunk = mc::kChunkPhotons;
    ThreadedCounter counter;
    std::uint64_t base = 0;
    std::uint64_t first = 5 * chunk + 11;  // a resumed run need not start on a chunk
    unsigned seed = 1;
    for (const auto& [count, processes, workers] :
         std::vector<std::tuple<std::uint64_t, int, unsigned>>{{1, 2, 1},
                                                               {chunk, 3, 1},
                                                               {400 * chunk, 2, 1},
                                                               {300 * chunk + 17, 3, 2},
                                                               {50 * chunk, 5, 4}}) {
        INFO("count " << count << ", " << processes << " processes x " << workers << " workers");
        const auto pieces =
            ClaimConcurrently(counter, base, first, count, processes, workers, seed++);
        std::vector<PhotonShare> all;
        for (const auto& mine : pieces) {
            // Each process's pieces come in increasing order, each a whole number of chunks
            // from the batch's start (the batch's last one may end short).
            for (std::size_t i = 0; i < mine.size(); ++i) {
                CHECK((mine[i].first - first) % chunk == 0);
                CHECK(mine[i].count > 0);
                if (i > 0) CHECK(mine[i].first > mine[i - 1].first);
            }
            all.insert(all.end(), mine.begin(), mine.end());
        }
        std::sort(all.begin(), all.end(),
                  [](const PhotonShare& a, const PhotonShare& b) { return a.first < b.first; });
        std::uint64_t next = first;
        for (const PhotonShare& piece : all) {
            REQUIRE(piece.first == next);  // no gap, no overlap
            if (piece.first + piece.count != first + count) CHECK(piece.count % chunk == 0);
            // Never more than a 2P-th of the whole batch, or one chunk per worker.
            const std::uint64_t chunks = (count + chunk - 1) / chunk;
            CHECK(piece.count <=
                  chunk * std::max<std::uint64_t>(
                              chunks / (2 * static_cast<std::uint64_t>(processes)), workers));
            next += piece.count;
        }
        CHECK(next == first + count);
        // Guided: the last piece of a long batch is the smallest one, one chunk per worker.
        if (count >= 300 * chunk) CHECK(all.back().count <= workers * chunk);
        base += BatchPieces((count + chunk - 1) / chunk, processes, workers).size() - 1 +
                static_cast<std::uint64_t>(processes);
        first += count;
    }
}

TEST_CASE("ClaimBatch: a claimer that stops leaves the rest of the batch to the others",
          "[mc_run]") {
    const std::uint64_t chunk = mc::kChunkPhotons;
    LocalCounter counter;
    std::uint64_t stopped = 0, rest = 0;
    // The first process takes one piece and stops (a signal, a failure).
    ClaimBatch(counter, 0, 0, 100 * chunk, 2, 1, [&](const PhotonShare& piece) {
        stopped += piece.count;
        return false;
    });
    CHECK(stopped == 25 * chunk);
    ClaimBatch(counter, 0, 0, 100 * chunk, 2, 1, [&](const PhotonShare& piece) {
        rest += piece.count;
        return true;
    });
    CHECK(rest == 75 * chunk);
    // The tickets ran out: a late claimer of the same batch gets nothing.
    ClaimBatch(counter, 0, 0, 100 * chunk, 2, 1, [](const PhotonShare&) {
        FAIL("nothing was left to claim");
        return true;
    });
}

TEST_CASE("ClaimBatch: the tallies of the pieces merged in any order are the batch's, bitwise",
          "[mc_run]") {
    mc::SimulationConfig c;
    c.stack.layers = {mc::Layer{0.3, 2.0, 0.6, 1.4, 1.0}};  // short photons: a fast test
    c.tallies.radial = {3.0, 12};
    c.tallies.angle_bins = 3;
    c.seed = 77;
    const std::uint64_t first = 3 * mc::kChunkPhotons, count = 24 * mc::kChunkPhotons + 100;
    const mc::Tally whole = mc::Simulate(c, first, count, 1);
    for (unsigned seed : {1u, 2u}) {
        ThreadedCounter counter;
        const auto pieces = ClaimConcurrently(counter, 0, first, count, 3, 1, seed);
        std::vector<mc::Tally> parts;
        for (const auto& mine : pieces) {
            mc::Tally part(whole.layout());
            for (const PhotonShare& piece : mine)
                part.Merge(mc::Simulate(c, piece.first, piece.count, 1));
            parts.push_back(part);
        }
        mc::Tally forward(whole.layout()), backward(whole.layout());
        for (std::size_t i = 0; i < parts.size(); ++i) {
            forward.Merge(parts[i]);
            backward.Merge(parts[parts.size() - 1 - i]);
        }
        CHECK(forward == whole);
        CHECK(backward == whole);
    }
}

TEST_CASE("NextBatchPhotons: the horizon at the smaller of rank 0's rate and the last cycle's",
          "[mc_run]") {
    const std::uint64_t min_batch = 2 * mc::kChunkPhotons;
    // No cycle yet: rank 0's own rate, 1e6 photons/s, for 0.5 s, rounded up to whole batches.
    const std::uint64_t half_second = NextBatchPhotons(0.5, {1000000, 1.0}, {}, min_batch);
    CHECK(half_second % min_batch == 0);
    CHECK(half_second >= 500000);
    CHECK(half_second < 500000 + min_batch);
    // Rank 0's share was one chunk of a 1e6-photon batch and took 2 ms (its rate was low in the
    // batch before, so its weight is small): its own rate would be 5e8/s and 0.05 s of it the
    // whole run. The last cycle, 1e6 photons in 1 s, bounds it: 50000 photons, not 2.5e7.
    const std::uint64_t bounded =
        NextBatchPhotons(0.05, {1000000, 0.002}, {1000000, 1.0}, min_batch);
    CHECK(bounded >= 50000);
    CHECK(bounded < 50000 + min_batch);
    // A slower own rate than the cycle's is kept (the cycle may have been quick).
    CHECK(NextBatchPhotons(0.5, {1000000, 1.0}, {4000000, 1.0}, min_batch) == half_second);
    // A horizon already passed (a checkpoint or time limit due), or no rate: one batch.
    CHECK(NextBatchPhotons(-0.1, {1000000, 1.0}, {1000000, 1.0}, min_batch) == min_batch);
    CHECK(NextBatchPhotons(0.5, {1000000, 0.0}, {}, min_batch) == min_batch);
    // An absurd rate saturates instead of wrapping around.
    CHECK(NextBatchPhotons(1e30, {1000000, 1e-300}, {}, min_batch) > (std::uint64_t{1} << 61));
}
