// How much photons in SIMD lanes could give on this machine (issue 28, goal 1): the rendering
// case (semi-infinite, albedo 0.99, g = 0, eta = 1.3, Rd(r) in 2000 bins) traced by the scalar
// kernel (mc/transport.h, as `sssval mc` runs it) and by a study kernel that keeps 8 photons in
// the 8 double lanes of AVX-512 registers, on the same photons, with the same tallies.
//
// The lanes take the common step in vector form: a free flight that ends inside the layer
// (LayerGeometry's own test), the collision's absorption, the isotropic direction and the
// roulette, with the draws gathered from each lane's refill (the same per-photon Philox events,
// mc/event_rng.h). Everything else (the entry, a flight that may reach the surface, the Fresnel
// exit, a photon's end) is done for its lane by scalar code that follows TracePhoton line by
// line. Every photon therefore makes the same arithmetic in the same order as in the scalar
// kernel, and the tallies are exact sums (mc/tally.h), so the two runs must give bitwise equal
// tallies: the study checks that before it measures, and refuses to measure otherwise.
//
// What it leaves out (a product kernel would need them): the stop request's poll, media with
// g != 0 (RotateAbout in lanes), layer stacks, the random-boundary and analog modes, the
// absorption-position tallies. docs/guide/speed.md#photons-in-simd-lanes reports what it measured.
//
// Run: build-dir/bench/study_photon_lanes --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <cstdint>
#include <ctime>
#include <stdexcept>
#include <vector>

#include "mc/direction_sampling.h"
#include "mc/event_rng.h"
#include "mc/fresnel_boundary.h"
#include "mc/layer_geometry.h"
#include "mc/photon_record.h"
#include "mc/rng.h"
#include "mc/simulation.h"
#include "mc/source.h"
#include "mc/tally.h"
#include "mc/transport.h"

using namespace sssval;
using namespace sssval::mc;

namespace {

double ProcessCpuSeconds() {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

SimulationConfig RenderingCase() {
    SimulationConfig c;
    c.stack.layers = {Layer{0.01, 0.99, 0.0, 1.3, kInfinity}};
    c.tallies.radial = {20.0, 2000};
    return c;
}

// What both kernels share: the geometry, the source, the controls and the tally layout.
struct Case {
    explicit Case(const SimulationConfig& c)
        : config(c),
          geometry(c.stack),
          source(c.source),
          layout(LayoutFor(c.tallies, geometry.Regions())),
          controls{c.roulette.threshold, c.roulette.survival, c.max_steps} {
        if (c.stack.layers.size() != 1 || c.stack.layers[0].thickness != kInfinity ||
            c.stack.layers[0].g != 0.0 || c.estimator != Estimator::kWeighted ||
            c.boundary != BoundaryMode::kSplit || c.tallies.z_bins != 0)
            throw std::logic_error("the lanes study runs one semi-infinite isotropic layer");
    }
    SimulationConfig config;
    LayerGeometry geometry;
    PreparedSource source;
    TallyLayout layout;
    TransportControls controls;
};

// The scalar kernel as SimulateGeometry runs it (mc/simulate_geometry.h, RunPhotonChunk).
Tally RunScalar(const Case& c, std::uint64_t first, std::uint64_t count, std::uint64_t& events) {
    Tally tally(c.layout);
    PhotonRecord record(c.layout, c.config.tallies);
    events = 0;
    for (std::uint64_t photon = first; photon < first + count; ++photon) {
        PhotonRng source_rng(c.config.seed, photon, kSourceStreamBlock);
        const Entry entry = SampleSourceEntry(c.source, source_rng);
        EventRng rng(c.config.seed, photon);
        const std::uint64_t collisions =
            TracePhoton<true, true>(c.geometry, c.controls, entry, rng, record);
        record.Finish(tally, collisions);
        events += rng.Events();
    }
    return tally;
}

constexpr int kLanes = 8;
constexpr int kEvents = EventRng::kEventsPerRefill;

// The lanes' photons, stored between the vector steps (the vector loop holds them in registers).
struct alignas(64) LaneState {
    double x[kLanes], y[kLanes], z[kLanes], ux[kLanes], uy[kLanes], uz[kLanes];
    double w[kLanes], tau[kLanes], absorbed[kLanes], roulette[kLanes], path[kLanes];
    std::int64_t scatters[kLanes], collisions[kLanes], steps[kLanes], phase[kLanes];
    std::uint64_t photon[kLanes], refills[kLanes], taken[kLanes];
    // The events, by round: a lane takes exactly one event per round of the loop below (a
    // collision or an interface hit, in the vector step or the scalar one), so the event it
    // takes in round r sits in slot r mod 16 of its column, and the 8 lanes' draws of a round
    // are one aligned vector load. A lane whose photon entered in round r0 refills its column
    // in the rounds r0 + 16 k, rotated by its phase r0 mod 16.
    double tau_of[kEvents][kLanes], mu_of[kEvents][kLanes], cos_of[kEvents][kLanes];
    double sin_of[kEvents][kLanes], aux_of[kEvents][kLanes];
};

class LaneKernel {
  public:
    LaneKernel(const Case& c, Tally& tally)
        : c_(c), medium_(c.geometry.MediumOf(0)), tally_(tally) {
        for (int l = 0; l < kLanes; ++l) records_.emplace_back(c.layout, c.config.tallies);
    }

    void Run(std::uint64_t first, std::uint64_t count);
    std::uint64_t Events() const { return events_; }

  private:
    // The event of lane l in this round: what EventRng::Next (mc/event_rng.h) would give.
    EventDraws NextEvent(int l) {
        const std::size_t slot = round_ % kEvents;
        ++s_.taken[l];
        return {s_.tau_of[slot][l], s_.mu_of[slot][l], {s_.cos_of[slot][l], s_.sin_of[slot][l]},
                s_.aux_of[slot][l]};
    }
    // EventRng::Refill, the 16 events written to the lane's column from its phase on.
    void Refill(int l) {
        alignas(64) double u[2 * PhotonRng::kBlocksPerRefill], sin_phi[kEvents];
        PhiloxUniforms(c_.config.seed, s_.photon[l], s_.refills[l] * PhotonRng::kBlocksPerRefill,
                       u);
        TransformEventUniformsVia(BestPhiloxPath(), u, sin_phi);
        for (int i = 0; i < kEvents; ++i) {
            const std::size_t slot = static_cast<std::size_t>((s_.phase[l] + i) % kEvents);
            s_.tau_of[slot][l] = u[i];
            s_.mu_of[slot][l] = u[16 + i];
            s_.cos_of[slot][l] = u[32 + i];
            s_.aux_of[slot][l] = u[48 + i];
            s_.sin_of[slot][l] = sin_phi[i];
        }
        ++s_.refills[l];
    }
    bool SurvivesRoulette(int l, double aux);
    bool Enter(int l);
    bool Iterate(int l);
    void Finish(int l);
    bool StartNext(int l);

    const Case& c_;
    const KernelMedium& medium_;
    Tally& tally_;
    std::vector<PhotonRecord> records_;
    LaneState s_{};
    std::uint64_t next_photon_ = 0, end_photon_ = 0, events_ = 0;
    std::uint64_t round_ = 0;  ///< the loop's round (NextEvent)
};

// TracePhoton's survives_roulette, the gain kept per lane until the photon ends (the same sum).
bool LaneKernel::SurvivesRoulette(int l, double aux) {
    double& w = s_.w[l];
    if (!(w < c_.controls.roulette_threshold)) return true;
    if (aux < c_.controls.roulette_survival) {
        const double boosted = w / c_.controls.roulette_survival;
        s_.roulette[l] += boosted - w;
        w = boosted;
        return true;
    }
    s_.roulette[l] -= w;
    return false;
}

// TracePhoton's entry (kSplit, a record that does not take the reflection); false when the
// photon ends there.
bool LaneKernel::Enter(int l) {
    const std::uint64_t photon = s_.photon[l];
    PhotonRng source_rng(c_.config.seed, photon, kSourceStreamBlock);
    const Entry entry = SampleSourceEntry(c_.source, source_rng);
    s_.refills[l] = s_.taken[l] = 0;
    s_.phase[l] = static_cast<std::int64_t>(round_ % kEvents);
    Refill(l);  // the entry takes this round's event
    s_.absorbed[l] = s_.roulette[l] = s_.path[l] = 0.0;
    s_.scatters[l] = s_.collisions[l] = s_.steps[l] = 0;
    Vec3 pos = entry.position, dir = entry.direction;
    double w = 1.0;
    const Interface first = c_.geometry.NextInterface(pos, dir, kOutsideTop);
    s_.w[l] = w;
    if (first.distance == kInfinity) {
        records_[static_cast<std::size_t>(l)].Lost(w);
        return false;
    }
    pos = pos + first.distance * dir;
    const EventDraws draw = NextEvent(l);
    const FresnelEvent f = EvaluateFresnel(dir, first.normal, first.n_here, first.n_beyond);
    records_[static_cast<std::size_t>(l)].Specular(w * f.reflectance);
    w -= w * f.reflectance;
    s_.w[l] = w;
    if (!(w > 0.0)) return false;
    dir = RefractDirection(dir, first.normal, f);
    s_.x[l] = pos.x, s_.y[l] = pos.y, s_.z[l] = pos.z;
    s_.ux[l] = dir.x, s_.uy[l] = dir.y, s_.uz[l] = dir.z;
    s_.tau[l] = draw.tau;
    return true;
}

// One pass of TracePhoton's loop for lane l (kWeighted, kSplit, one region, g = 0); false when
// the photon ends.
bool LaneKernel::Iterate(int l) {
    PhotonRecord& record = records_[static_cast<std::size_t>(l)];
    double& w = s_.w[l];
    if (++s_.steps[l] > static_cast<std::int64_t>(c_.controls.max_steps)) {
        record.Lost(w);
        return false;
    }
    Vec3 pos{s_.x[l], s_.y[l], s_.z[l]}, dir{s_.ux[l], s_.uy[l], s_.uz[l]};
    const double free_path = medium_.sigma_t > 0.0 ? s_.tau[l] * medium_.inv_sigma_t : kInfinity;
    const Interface hit = c_.geometry.NextInterfaceWithin(pos, dir, 0, free_path);
    bool goes_on = true;
    if (free_path < hit.distance) {
        pos = pos + free_path * dir;
        s_.path[l] += free_path;
        ++s_.collisions[l];
        const EventDraws draw = NextEvent(l);
        const double kept = w * medium_.albedo;
        s_.absorbed[l] += w - kept;
        w = kept;
        if (!(w > 0.0)) return false;
        dir = IsotropicDirection(draw.mu_u, draw.azimuth);
        ++s_.scatters[l];
        goes_on = SurvivesRoulette(l, draw.aux);
        s_.tau[l] = draw.tau;
    } else {
        if (hit.distance == kInfinity) {
            record.Lost(w);
            return false;
        }
        pos = pos + hit.distance * dir;
        s_.path[l] += hit.distance;
        if (medium_.sigma_t > 0.0) {
            s_.tau[l] -= hit.distance * medium_.sigma_t;
            if (s_.tau[l] < 0.0) s_.tau[l] = 0.0;
        }
        const FresnelEvent f = EvaluateFresnel(dir, hit.normal, hit.n_here, hit.n_beyond);
        const EventDraws draw = NextEvent(l);
        const double out = w - w * f.reflectance;
        if (out > 0.0)
            record.Exit(hit.beyond == kOutsideBottom, pos, f.cos_t, out,
                        static_cast<int>(s_.scatters[l]), s_.path[l]);
        w -= out;
        if (!(w > 0.0)) return false;
        dir = ReflectDirection(dir, hit.normal, f.cos_i);
        goes_on = SurvivesRoulette(l, draw.aux);
    }
    s_.x[l] = pos.x, s_.y[l] = pos.y, s_.z[l] = pos.z;
    s_.ux[l] = dir.x, s_.uy[l] = dir.y, s_.uz[l] = dir.z;
    return goes_on;
}

// The end of TracePhoton (flush the absorption) and RunPhotonChunk's Finish.
void LaneKernel::Finish(int l) {
    PhotonRecord& record = records_[static_cast<std::size_t>(l)];
    record.Absorbed(0) += s_.absorbed[l];
    record.RouletteGain(s_.roulette[l]);
    record.Finish(tally_, static_cast<std::uint64_t>(s_.collisions[l]));
    events_ += s_.taken[l];
}

// Starts photons in lane l until one gets past its entry; false when none are left.
bool LaneKernel::StartNext(int l) {
    while (next_photon_ < end_photon_) {
        s_.photon[l] = next_photon_++;
        if (Enter(l)) return true;
        Finish(l);
    }
    return false;
}

// GCC 12's AVX-512 headers trip -Wmaybe-uninitialized falsely (as in mc/rng.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f,avx512dq"))) void LaneKernel::Run(std::uint64_t first,
                                                                  std::uint64_t count) {
    next_photon_ = first;
    end_photon_ = first + count;
    round_ = 0;  // the entries of the first photons are round 0's scalar part
    __mmask8 active = 0;
    for (int l = 0; l < kLanes; ++l)
        if (StartNext(l)) active |= static_cast<__mmask8>(1u << l);
    ++round_;

    const __m512d top = _mm512_setzero_pd();  // the layer's top plane z = 0; no bottom plane
    const __m512d inv_sigma_t = _mm512_set1_pd(medium_.inv_sigma_t);
    const __m512d albedo = _mm512_set1_pd(medium_.albedo);
    const __m512d threshold = _mm512_set1_pd(c_.controls.roulette_threshold);
    const __m512d survival = _mm512_set1_pd(c_.controls.roulette_survival);
    const __m512d one = _mm512_set1_pd(1.0), two = _mm512_set1_pd(2.0);
    const __m512i one_i = _mm512_set1_epi64(1);
    const __m512i max_steps = _mm512_set1_epi64(static_cast<std::int64_t>(c_.controls.max_steps));

    while (active) {
        __m512d x = _mm512_load_pd(s_.x), y = _mm512_load_pd(s_.y), z = _mm512_load_pd(s_.z);
        __m512d ux = _mm512_load_pd(s_.ux), uy = _mm512_load_pd(s_.uy);
        __m512d uz = _mm512_load_pd(s_.uz), w = _mm512_load_pd(s_.w);
        __m512d tau = _mm512_load_pd(s_.tau), absorbed = _mm512_load_pd(s_.absorbed);
        __m512d roulette = _mm512_load_pd(s_.roulette), path = _mm512_load_pd(s_.path);
        __m512i scatters = _mm512_load_si512(s_.scatters);
        __m512i collisions = _mm512_load_si512(s_.collisions);
        __m512i steps = _mm512_load_si512(s_.steps), taken = _mm512_load_si512(s_.taken);
        const __m512i phase = _mm512_load_si512(s_.phase);
        __mmask8 scalar = 0, ended = 0;
        // The vector steps, a round each, until a lane needs the scalar code.
        for (;; ++round_) {
            const std::size_t slot = round_ % kEvents;
            // Lanes whose column is used up refill it first (the rest of the state stays in
            // registers, but for the calls' spills).
            const __mmask8 refill = _mm512_mask_cmpeq_epi64_mask(
                active, phase, _mm512_set1_epi64(static_cast<std::int64_t>(slot)));
            if (refill) {
                for (int l = 0; l < kLanes; ++l)
                    if (refill & (1u << l)) Refill(l);
            }
            const __m512d free_path = _mm512_mul_pd(tau, inv_sigma_t);
            // LayerGeometry::NextInterfaceWithin: the flight ends strictly below the top plane
            // (z < +inf always holds in the half-space): no interface, a collision.
            const __m512d z_end = _mm512_add_pd(z, _mm512_mul_pd(free_path, uz));
            const __mmask8 collide = _mm512_mask_cmp_pd_mask(active, z_end, top, _CMP_GT_OQ) &
                                     _mm512_cmp_epi64_mask(steps, max_steps, _MM_CMPINT_LT);
            scalar = active & static_cast<__mmask8>(~collide);
            const __m512d d_tau = _mm512_load_pd(s_.tau_of[slot]);
            const __m512d mu_u = _mm512_load_pd(s_.mu_of[slot]);
            const __m512d cos_phi = _mm512_load_pd(s_.cos_of[slot]);
            const __m512d sin_phi = _mm512_load_pd(s_.sin_of[slot]);
            const __m512d aux = _mm512_load_pd(s_.aux_of[slot]);
            taken = _mm512_mask_add_epi64(taken, collide, taken, one_i);
            steps = _mm512_mask_add_epi64(steps, collide, steps, one_i);
            collisions = _mm512_mask_add_epi64(collisions, collide, collisions, one_i);
            // pos + free_path dir, path += free_path: as Vec3's operators, no contraction.
            x = _mm512_mask_add_pd(x, collide, x, _mm512_mul_pd(free_path, ux));
            y = _mm512_mask_add_pd(y, collide, y, _mm512_mul_pd(free_path, uy));
            z = _mm512_mask_mov_pd(z, collide, z_end);
            path = _mm512_mask_add_pd(path, collide, path, free_path);
            // Implicit capture [Wang1995 sec. 3.5]: kept = w albedo, absorbed += w - kept.
            const __m512d kept = _mm512_mul_pd(w, albedo);
            absorbed = _mm512_mask_add_pd(absorbed, collide, absorbed, _mm512_sub_pd(w, kept));
            w = _mm512_mask_mov_pd(w, collide, kept);
            const __mmask8 empty = _mm512_mask_cmp_pd_mask(collide, w, _mm512_setzero_pd(),
                                                           _CMP_NGT_UQ);  // !(w > 0)
            const __mmask8 scatter = collide & static_cast<__mmask8>(~empty);
            // IsotropicDirection (mc/direction_sampling.h).
            const __m512d cos_theta = _mm512_sub_pd(_mm512_mul_pd(two, mu_u), one);
            const __m512d sin_theta = _mm512_mul_pd(
                two, _mm512_sqrt_pd(_mm512_mul_pd(mu_u, _mm512_sub_pd(one, mu_u))));
            ux = _mm512_mask_mov_pd(ux, scatter, _mm512_mul_pd(sin_theta, cos_phi));
            uy = _mm512_mask_mov_pd(uy, scatter, _mm512_mul_pd(sin_theta, sin_phi));
            uz = _mm512_mask_mov_pd(uz, scatter, cos_theta);
            scatters = _mm512_mask_add_epi64(scatters, scatter, scatters, one_i);
            // Russian roulette below the threshold [Wang1995 sec. 3.6].
            const __mmask8 play = _mm512_mask_cmp_pd_mask(scatter, w, threshold, _CMP_LT_OQ);
            ended = empty;
            if (play) {  // about one step in 20 of a lane: the division only then
                const __mmask8 survive = _mm512_mask_cmp_pd_mask(play, aux, survival, _CMP_LT_OQ);
                const __mmask8 die = play & static_cast<__mmask8>(~survive);
                const __m512d boosted = _mm512_div_pd(w, survival);
                roulette =
                    _mm512_mask_add_pd(roulette, survive, roulette, _mm512_sub_pd(boosted, w));
                roulette = _mm512_mask_sub_pd(roulette, die, roulette, w);
                w = _mm512_mask_mov_pd(w, survive, boosted);
                ended |= die;
            }
            tau = _mm512_mask_mov_pd(tau, scatter, d_tau);
            if (scalar | ended) break;
        }

        _mm512_store_pd(s_.x, x), _mm512_store_pd(s_.y, y), _mm512_store_pd(s_.z, z);
        _mm512_store_pd(s_.ux, ux), _mm512_store_pd(s_.uy, uy), _mm512_store_pd(s_.uz, uz);
        _mm512_store_pd(s_.w, w), _mm512_store_pd(s_.tau, tau);
        _mm512_store_pd(s_.absorbed, absorbed), _mm512_store_pd(s_.roulette, roulette);
        _mm512_store_pd(s_.path, path);
        _mm512_store_si512(s_.scatters, scatters), _mm512_store_si512(s_.collisions, collisions);
        _mm512_store_si512(s_.steps, steps), _mm512_store_si512(s_.taken, taken);
        for (int l = 0; l < kLanes; ++l) {
            const unsigned bit = 1u << l;
            bool done = (ended & bit) != 0;
            if (scalar & bit) done = !Iterate(l);
            if (!done) continue;
            Finish(l);
            if (!StartNext(l)) active &= static_cast<__mmask8>(~bit);
        }
        ++round_;  // the end of the round the scalar lanes took part in
    }
}

#pragma GCC diagnostic pop

Tally RunLanes(const Case& c, std::uint64_t first, std::uint64_t count, std::uint64_t& events) {
    Tally tally(c.layout);
    LaneKernel lanes(c, tally);
    lanes.Run(first, count);
    events = lanes.Events();
    return tally;
}

const Case& Rendering() {
    static const Case c(RenderingCase());
    return c;
}

// The two kernels must agree bit for bit before either is timed.
void CheckLanesEqualScalar() {
    static const bool checked = [] {
        std::uint64_t scalar_events = 0, lane_events = 0;
        const Tally scalar = RunScalar(Rendering(), 1000, 20'000, scalar_events);
        const Tally lanes = RunLanes(Rendering(), 1000, 20'000, lane_events);
        return scalar == lanes && scalar_events == lane_events;
    }();
    if (!checked) throw std::logic_error("the lanes' tallies differ from the scalar kernel's");
}

template <Tally (*kRun)(const Case&, std::uint64_t, std::uint64_t, std::uint64_t&)>
void Measure(benchmark::State& state) {
    if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512dq")) {
        state.SkipWithError("this CPU has no AVX-512");
        return;
    }
    CheckLanesEqualScalar();
    constexpr std::uint64_t kPhotons = 200'000;
    std::uint64_t photons = 0, events = 0, first = 0;
    const double cpu_start = ProcessCpuSeconds();
    for (auto _ : state) {
        std::uint64_t run_events = 0;
        benchmark::DoNotOptimize(kRun(Rendering(), first, kPhotons, run_events));
        first += kPhotons;
        photons += kPhotons;
        events += run_events;
    }
    const double cpu = ProcessCpuSeconds() - cpu_start;
    state.counters["photons_per_cpu_s"] = static_cast<double>(photons) / cpu;
    state.counters["events_per_cpu_s"] = static_cast<double>(events) / cpu;
}

void BM_RenderingScalar(benchmark::State& state) {
    Measure<RunScalar>(state);
}
void BM_RenderingLanes(benchmark::State& state) {
    Measure<RunLanes>(state);
}

}  // namespace

BENCHMARK(BM_RenderingScalar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderingLanes)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
