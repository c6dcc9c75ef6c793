// How a distributed `sssval mc` batch is sized and split over processes
// (mc/run/distributed_run.h): the shares tile the batch in rank order, in whole chunks, as
// evenly as chunks allow; the next batch lasts about the time asked for at the group's rate.
#include <catch2/catch.hpp>

#include "mc/run/distributed_run.h"
#include "mc/simulation.h"

using namespace sssval;

TEST_CASE("ShareOfBatch tiles the batch in rank order with whole chunks", "[mc_run]") {
    const std::uint64_t chunk = mc::kChunkPhotons;
    for (std::uint64_t count :
         {std::uint64_t{1}, chunk, 3 * chunk + 5, 64 * chunk, 1000003 * chunk})
        for (int size : {1, 2, 3, 5, 64}) {
            const std::uint64_t first = 7 * chunk;
            std::uint64_t next = first, smallest = count, largest = 0;
            for (int rank = 0; rank < size; ++rank) {
                const PhotonShare share = ShareOfBatch(first, count, rank, size);
                INFO("count " << count << " size " << size << " rank " << rank);
                REQUIRE(share.first == next);
                if (share.first + share.count != first + count)
                    CHECK((share.first - first + share.count) % chunk == 0);
                next += share.count;
                smallest = std::min(smallest, share.count);
                largest = std::max(largest, share.count);
            }
            CHECK(next == first + count);
            // Even: shares differ by at most one chunk (plus the short last chunk).
            CHECK(largest - smallest <= chunk);
        }
    CHECK_THROWS_AS(ShareOfBatch(0, 10, 2, 2), std::invalid_argument);
}

TEST_CASE("ShareOfBatch by weights: shares in proportion, tiling the batch in rank order",
          "[mc_run]") {
    const std::uint64_t chunk = mc::kChunkPhotons;
    const std::uint64_t first = 3 * chunk, count = 1000 * chunk + 17;
    const std::vector<std::uint64_t> weights = {300000, 100000, 600000};
    std::uint64_t next = first;
    for (int rank = 0; rank < 3; ++rank) {
        const PhotonShare share = ShareOfBatch(first, count, rank, weights);
        INFO("rank " << rank);
        REQUIRE(share.first == next);
        next += share.count;
    }
    CHECK(next == first + count);
    // floor(1001 chunks x cumulative weight / total): boundaries at chunks 300 and 400.
    CHECK(ShareOfBatch(first, count, 0, weights).count == 300 * chunk);
    CHECK(ShareOfBatch(first, count, 1, weights).count == 100 * chunk);
    CHECK(ShareOfBatch(first, count, 2, weights).count == 600 * chunk + 17);
    // Equal weights are the equal shares.
    const std::vector<std::uint64_t> equal = {7, 7};
    for (int rank = 0; rank < 2; ++rank) {
        CHECK(ShareOfBatch(first, count, rank, equal).first ==
              ShareOfBatch(first, count, rank, 2).first);
        CHECK(ShareOfBatch(first, count, rank, equal).count ==
              ShareOfBatch(first, count, rank, 2).count);
    }
    const std::vector<std::uint64_t> zero = {1, 0};
    CHECK_THROWS_AS(ShareOfBatch(first, count, 0, zero), std::invalid_argument);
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
