// One medium's MC result against every report row; see comparison.h.
#include "compare/comparison.h"

#include <chrono>
#include <exception>
#include <stdexcept>

#include "core/errors.h"

namespace sssval {

const std::vector<McBin>& McTallies::Reflectance(McTally tally) const {
    switch (tally) {
        case McTally::kMultiple:
            return rd_multiple;
        case McTally::kSingle:
            return rd_single;
        case McTally::kTotal:
            break;
    }
    return rd;
}

McTotal McTallies::ReflectanceTotal(McTally tally) const {
    switch (tally) {
        case McTally::kMultiple:
            return rd_multiple_total;
        case McTally::kSingle:
            return rd_single_total;
        case McTally::kTotal:
            break;
    }
    return rd_total;
}

const std::vector<McBin>& McTallies::Transmittance(McTally tally) const {
    switch (tally) {
        case McTally::kMultiple:
            return tt_multiple;
        case McTally::kSingle:
            return tt_single;
        case McTally::kTotal:
            break;
    }
    return tt;
}

McTotal McTallies::TransmittanceTotal(McTally tally) const {
    switch (tally) {
        case McTally::kMultiple:
            return tt_multiple_total;
        case McTally::kSingle:
            return tt_single_total;
        case McTally::kTotal:
            break;
    }
    return tt_total;
}

namespace {

// T(r) of a row is compared only for a model standing alone: "M+ss" would repeat M's T
// (ss defines none).
bool ComparesTransmittance(const Pairing& pairing) {
    return pairing.models.size() == 1;
}

RowComparison CompareRow(const Pairing& pairing, const OpticalParams& params, const McTallies& mc,
                         const CompareOptions& options) {
    RowComparison row;
    row.pairing = pairing;
    const auto start = std::chrono::steady_clock::now();
    try {
        // An MCML .mco reference has only the total (mc_tallies.h, McoReferenceFromFile).
        if (mc.Reflectance(pairing.tally).empty() && !mc.rd.empty())
            throw BadInput(std::string("the MC reference has no ") + ToString(pairing.tally) +
                           " part (an MCML .mco holds totals only)");
        const CombinedProfile profile(pairing, params, options.model_options);
        const double mfp = params.MeanFreePath();
        // Per entering photon (the models) to per incident photon (the MC).
        const double scale = mc.entry_transmittance;
        auto per_incident = [scale](Evaluation e) {
            e.value *= scale;
            return e;
        };
        auto reflectance = [&](double r) { return per_incident(profile.Reflectance(r)); };
        row.reflectance.bins =
            CompareBins(reflectance, mc.Reflectance(pairing.tally), options.quadrature_rel_tol);
        row.reflectance.metrics = ComputeProfileMetrics(row.reflectance.bins, options.range_mfp,
                                                        mfp, options.max_mc_rel_stderr);
        const McTotal total = mc.ReflectanceTotal(pairing.tally);
        row.reflectance.total =
            CompareTotal(per_incident(profile.TotalReflectance()), total.mean, total.std_error);

        const std::vector<McBin>& tt = mc.Transmittance(pairing.tally);
        if (!params.IsSemiInfinite() && !tt.empty() && ComparesTransmittance(pairing) &&
            !(profile.TotalTransmittance().flags & kNotDefined)) {
            row.has_transmittance = true;
            auto transmittance = [&](double r) { return per_incident(profile.Transmittance(r)); };
            row.transmittance.bins = CompareBins(transmittance, tt, options.quadrature_rel_tol);
            row.transmittance.metrics = ComputeProfileMetrics(
                row.transmittance.bins, options.range_mfp, mfp, options.max_mc_rel_stderr);
            const McTotal tt_total = mc.TransmittanceTotal(pairing.tally);
            row.transmittance.total = CompareTotal(per_incident(profile.TotalTransmittance()),
                                                   tt_total.mean, tt_total.std_error);
        }
    } catch (const BadInput& e) {
        row = RowComparison{};
        row.pairing = pairing;
        row.error = e.what();
    }
    row.model_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return row;
}

}  // namespace

MediumComparison CompareMedium(std::string name, const OpticalParams& params, McTallies mc,
                               const CompareOptions& options) {
    params.Validate();
    if (!(options.range_mfp.min >= 0 && options.range_mfp.max > options.range_mfp.min))
        throw BadInput("r-range must satisfy 0 <= min < max (mean free paths)");
    MediumComparison out;
    out.name = std::move(name);
    out.params = params;
    out.mc = std::move(mc);
    out.options = options;
    for (const Pairing& pairing : MakePairings(options.models))
        out.rows.push_back(CompareRow(pairing, params, out.mc, options));
    return out;
}

}  // namespace sssval
