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
