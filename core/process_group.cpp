#include "core/process_group.h"

#include <array>

namespace sssval {
namespace {

class SingleProcessGroup final : public ProcessGroup {
  public:
    int Rank() const override { return 0; }
    int Size() const override { return 1; }
    void SumExact(std::span<std::uint64_t>) const override {}
    void Max(std::span<std::uint64_t>) const override {}
    void Broadcast(std::string&) const override {}
    std::vector<std::string> GatherToRoot(const std::string& bytes) const override {
        return {bytes};
    }
    std::unique_ptr<SharedCounter> MakeCounter() const override {
        return std::make_unique<LocalCounter>();
    }
};

}  // namespace

const ProcessGroup& SingleProcess() {
    static const SingleProcessGroup group;
    return group;
}

std::uint64_t LocalCounter::FetchAdd(std::uint64_t n) {
    const std::uint64_t old = value_;
    value_ += n;
    return old;
}

std::array<std::uint64_t, 2> FailureWords(const ProcessGroup& group,
                                          const std::exception_ptr& error, int exit_status) {
    const auto size = static_cast<std::uint64_t>(group.Size());
    const auto rank = static_cast<std::uint64_t>(group.Rank());
    // {exit status, size - lowest failing rank}: one maximum finds both.
    return {error ? static_cast<std::uint64_t>(exit_status) : 0, error ? size - rank : 0};
}

void ActOnFailureWords(const ProcessGroup& group, const std::exception_ptr& error,
                       const std::array<std::uint64_t, 2>& status) {
    if (status[1] == 0) return;
    const auto size = static_cast<std::uint64_t>(group.Size());
    const auto rank = static_cast<std::uint64_t>(group.Rank());
    const std::uint64_t failed = size - status[1];
    if (failed != rank || !error) throw OtherRankFailed(static_cast<int>(status[0]));
    if (rank == 0) std::rethrow_exception(error);
    try {
        std::rethrow_exception(error);
    } catch (const std::exception& e) {
        throw RankFailure(group.Rank(), e.what(), static_cast<int>(status[0]));
    } catch (...) {
        throw RankFailure(group.Rank(), "unknown exception", static_cast<int>(status[0]));
    }
}

void AgreeOnFailure(const ProcessGroup& group, const std::exception_ptr& error, int exit_status) {
    if (group.Size() == 1) {
        if (error) std::rethrow_exception(error);
        return;
    }
    std::array<std::uint64_t, 2> status = FailureWords(group, error, exit_status);
    group.Max(status);
    ActOnFailureWords(group, error, status);
}

}  // namespace sssval
