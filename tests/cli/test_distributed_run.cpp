// How a distributed `sssval mc` batch is split over processes (mc/run/distributed_run.h): the
// shares tile the batch in rank order, in whole chunks, as evenly as chunks allow.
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
