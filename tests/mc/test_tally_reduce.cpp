// The exact sum of tallies over processes (mc/tally_reduce.h), with a stand-in process group:
// two processes holding the same tally must give bitwise the tally merged with itself,
// including carries between limbs and negative (roulette) sums.
#include <catch2/catch.hpp>

#include "mc/tally_reduce.h"

using namespace sssval;

namespace {

// Size() processes that all hold the caller's values: a sum is values * Size(), a maximum the
// values themselves.
class IdenticalProcesses final : public ProcessGroup {
  public:
    explicit IdenticalProcesses(int size) : size_(size) {}
    int Rank() const override { return 0; }
    int Size() const override { return size_; }
    void SumExact(std::span<std::uint64_t> values) const override {
        for (std::uint64_t& v : values) v *= static_cast<std::uint64_t>(size_);
    }
    void Max(std::span<std::uint64_t>) const override {}
    void Broadcast(std::string&) const override {}
    std::vector<std::string> GatherToRoot(const std::string& b) const override { return {b}; }
    std::unique_ptr<SharedCounter> MakeCounter() const override {
        return std::make_unique<LocalCounter>();
    }

  private:
    int size_;
};

mc::Tally SampleTally() {
    const mc::TallyLayout layout{.layers = 2, .radial_bins = 3};
    mc::Tally tally(layout);
    const int touched[] = {0, 1, 2, mc::kRouletteGain};
    std::vector<double> x(static_cast<std::size_t>(layout.Cells()), 0.0);
    // Values whose fixed-point sums and squares fill the low limbs: carries must propagate.
    const double values[] = {0.999999999999, 1e-18, 0.75, -0.999999999};
    for (int photon = 0; photon < 1000; ++photon) {
        for (int i = 0; i < 4; ++i)
            x[static_cast<std::size_t>(touched[i])] = values[i] * (1 + photon % 7);
        tally.AddPhoton(x.data(), touched, 4, 3);
    }
    return tally;
}

}  // namespace

TEST_CASE("SumTallyOverProcesses: P identical processes give the tally merged P times",
          "[mc][tally]") {
    for (int processes : {1, 2, 3, 7}) {
        const mc::Tally one = SampleTally();
        mc::Tally expected = one;
        for (int p = 1; p < processes; ++p) expected.Merge(one);
        mc::Tally summed = one;
        mc::SumTallyOverProcesses(summed, IdenticalProcesses(processes));
        INFO("processes = " << processes);
        CHECK(summed.photons() == 1000u * static_cast<unsigned>(processes));
        CHECK(summed.events() == expected.events());
        CHECK(summed == expected);  // bitwise, every cell
        CHECK(summed.Cell(mc::kRouletteGain).Sum() < 0);
    }
}
