// How much photons in SIMD lanes could give on this machine (issue 28, goal 1): the rendering
// case (semi-infinite, albedo 0.99, g = 0, eta = 1.3, Rd(r) in 2000 bins) traced by the scalar
// kernel (mc/transport.h, as `sssval mc` runs it) and by a study kernel that keeps 8 photons in
// the 8 double lanes of AVX-512 registers, on the same photons, with the same tallies.
//
// The lanes take every step in vector form that the half-space allows: a free flight that ends
// inside the layer (LayerGeometry's own test) with its collision (absorption, the isotropic
// direction), a flight that reaches the top plane with its Fresnel split (core/fresnel.h's
// operations, in their order), and the roulette after either, with each round's draws one
// aligned load from the lanes' columns of the same per-photon Philox events (mc/event_rng.h).
// The exits wait per lane, in order, for the photon's end (or 32 of them for the scalar code).
// Only the entry, a photon's end and the rare step the vector test cannot decide (a collision
// on the plane, the step cap) run as per-lane scalar code that follows TracePhoton line by line.
// Every photon therefore makes the same arithmetic in the same order as in the scalar kernel, and
// the tallies are exact sums (mc/tally.h), so the two runs must give bitwise equal tallies: main()
// checks that before it measures, and refuses to measure otherwise.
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
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "bench/bench_cases.h"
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

using sssval::bench::ProcessCpuSeconds;
using sssval::bench::RenderingCase;

// What both kernels share: the geometry, the source, the controls and the tally layout.
struct Case {
    explicit Case(const SimulationConfig& c)
        : config(c),
          geometry(c.stack),
          source(c.source),
          layout(LayoutFor(c.tallies, geometry.Regions())),
          controls{c.roulette.threshold, c.roulette.survival, c.max_steps} {
        if (c.stack.layers.size() != 1 || c.stack.layers[0].thickness != kInfinity ||
            c.stack.layers[0].g != 0.0 || c.stack.layers[0].n == c.stack.n_above ||
            !(c.stack.layers[0].SigmaT() > 0.0) || c.estimator != Estimator::kWeighted ||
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

// The scalar kernel with random numbers that cost (nearly) nothing: each event's draws read in
// order from a table of 8,192 real events (EventRng's, of photons 0, 1, ...), a photon starting at
// its own place in it. The histories are not independent (only a bound on time, not a result),
// but the events have the right distributions, so the photons take about as many events as the
// real ones (events_per_photon: 61.7 against 61.2): what the transport, Fresnel and tallies alone
// cost, per event.
class TableDraws {
  public:
    static constexpr std::uint64_t kEvents = 8192;
    TableDraws(const std::vector<EventDraws>& table, std::uint64_t photon)
        : table_(table.data()), start_(photon * 4099), next_(start_) {}
    EventDraws Next() { return table_[next_++ & (kEvents - 1)]; }
    std::uint64_t Events() const { return next_ - start_; }

  private:
    const EventDraws* table_;
    std::uint64_t start_, next_;
};

const std::vector<EventDraws>& DrawTable() {
    static const std::vector<EventDraws> table = [] {
        std::vector<EventDraws> t;
        for (std::uint64_t photon = 0; t.size() < TableDraws::kEvents; ++photon) {
            EventRng rng(RenderingCase().seed, photon);
            for (int i = 0; i < 64 && t.size() < TableDraws::kEvents; ++i) t.push_back(rng.Next());
        }
        return t;
    }();
    return table;
}

Tally RunTableDraws(const Case& c, std::uint64_t first, std::uint64_t count,
                    std::uint64_t& events) {
    Tally tally(c.layout);
    PhotonRecord record(c.layout, c.config.tallies);
    const std::vector<EventDraws>& table = DrawTable();
    events = 0;
    for (std::uint64_t photon = first; photon < first + count; ++photon) {
        PhotonRng source_rng(c.config.seed, photon, kSourceStreamBlock);
        const Entry entry = SampleSourceEntry(c.source, source_rng);
        TableDraws rng(table, photon);
        const std::uint64_t collisions =
            TracePhoton<true, true, LayerGeometry, PhotonRecord, false, TableDraws>(
                c.geometry, c.controls, entry, rng, record);
        record.Finish(tally, collisions);
        events += rng.Events();
    }
    return tally;
}

constexpr int kLanes = 8;
// Events a lane's column holds: one of EventRng's refills. (Two, refilled every 32 rounds, made
// the lanes 3 % slower: the larger columns' stores and footprint cost more than the refill
// branch's fewer mispredictions saved.)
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

// An exit found by the vector step, kept until the lane's photon next runs scalar code or ends:
// PhotonRecord::Exit then sees every photon's exits in the order the scalar kernel makes them.
struct PendingExit {
    double x, y, z, cos_exit, w, path;
    std::int64_t scatters;
};
constexpr int kPendingExits = 32;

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
        return {s_.tau_of[slot][l],
                s_.mu_of[slot][l],
                {s_.cos_of[slot][l], s_.sin_of[slot][l]},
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
    PendingExit pending_[kLanes][kPendingExits];
    int pending_count_[kLanes] = {};
    void FlushExits(int l);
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
    FlushExits(l);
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

// The lane's pending exits to its record, in the order they were made.
void LaneKernel::FlushExits(int l) {
    PhotonRecord& record = records_[static_cast<std::size_t>(l)];
    for (int i = 0; i < pending_count_[l]; ++i) {
        const PendingExit& e = pending_[l][i];
        record.Exit(false, {e.x, e.y, e.z}, e.cos_exit, e.w, static_cast<int>(e.scatters), e.path);
    }
    pending_count_[l] = 0;
}

// The end of TracePhoton (flush the absorption) and RunPhotonChunk's Finish.
void LaneKernel::Finish(int l) {
    FlushExits(l);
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

    const __m512d zero = _mm512_setzero_pd();  // the layer's top plane z = 0; no bottom plane
    const __m512d sigma_t = _mm512_set1_pd(medium_.sigma_t);
    const __m512d half = _mm512_set1_pd(0.5), minus_one = _mm512_set1_pd(-1.0);
    // EvaluateFresnel's n_here / n_beyond at the top plane, and its square.
    const double n_ratio = medium_.n / c_.config.stack.n_above;
    const __m512d ratio = _mm512_set1_pd(n_ratio), ratio2 = _mm512_set1_pd(n_ratio * n_ratio);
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
        // Lanes whose pending exits have room for one more (else the scalar code flushes them).
        __mmask8 room = 0;
        for (int l = 0; l < kLanes; ++l)
            if (pending_count_[l] < kPendingExits) room |= static_cast<__mmask8>(1u << l);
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
            // LayerGeometry::NextInterfaceWithin: a flight that ends strictly below the top plane
            // (z < +inf always holds in the half-space) meets no interface: a collision.
            const __m512d z_end = _mm512_add_pd(z, _mm512_mul_pd(free_path, uz));
            const __mmask8 go =
                active & _mm512_cmp_epi64_mask(steps, max_steps, _MM_CMPINT_LT);  // ++steps <= cap
            const __mmask8 collide = _mm512_mask_cmp_pd_mask(go, z_end, zero, _CMP_GT_OQ);
            // The others going up reach the top plane at (0 - z) / uz (LayerGeometry::
            // NextInterface, clamped at 0) unless the collision comes first after all.
            const __mmask8 up =
                _mm512_mask_cmp_pd_mask(go & static_cast<__mmask8>(~collide), uz, zero, _CMP_LT_OQ);
            __mmask8 hit = 0;
            __m512d distance = zero;
            if (up) {
                distance = _mm512_div_pd(_mm512_sub_pd(zero, z), uz);
                distance = _mm512_mask_mov_pd(zero, _mm512_cmp_pd_mask(distance, zero, _CMP_GT_OQ),
                                              distance);
                hit = _mm512_mask_cmp_pd_mask(up & room, free_path, distance, _CMP_NLT_UQ);
            }
            scalar = active & static_cast<__mmask8>(~(collide | hit));
            const __mmask8 event = collide | hit;
            const __m512d d_tau = _mm512_load_pd(s_.tau_of[slot]);
            const __m512d mu_u = _mm512_load_pd(s_.mu_of[slot]);
            const __m512d cos_phi = _mm512_load_pd(s_.cos_of[slot]);
            const __m512d sin_phi = _mm512_load_pd(s_.sin_of[slot]);
            const __m512d aux = _mm512_load_pd(s_.aux_of[slot]);
            taken = _mm512_mask_add_epi64(taken, event, taken, one_i);
            steps = _mm512_mask_add_epi64(steps, event, steps, one_i);
            collisions = _mm512_mask_add_epi64(collisions, collide, collisions, one_i);
            // The flight: pos + length dir, path += length (Vec3's operators, no contraction).
            const __m512d length = _mm512_mask_mov_pd(free_path, hit, distance);
            x = _mm512_mask_add_pd(x, event, x, _mm512_mul_pd(length, ux));
            y = _mm512_mask_add_pd(y, event, y, _mm512_mul_pd(length, uy));
            z = _mm512_mask_mov_pd(z, collide, z_end);
            z = _mm512_mask_add_pd(z, hit, z, _mm512_mul_pd(distance, uz));
            path = _mm512_mask_add_pd(path, event, path, length);
            // Implicit capture [Wang1995 sec. 3.5]: kept = w albedo, absorbed += w - kept.
            const __m512d kept = _mm512_mul_pd(w, albedo);
            absorbed = _mm512_mask_add_pd(absorbed, collide, absorbed, _mm512_sub_pd(w, kept));
            w = _mm512_mask_mov_pd(w, collide, kept);
            __mmask8 empty = _mm512_mask_cmp_pd_mask(collide, w, zero, _CMP_NGT_UQ);  // !(w > 0)
            const __mmask8 scatter = collide & static_cast<__mmask8>(~empty);
            // IsotropicDirection (mc/direction_sampling.h).
            const __m512d cos_theta = _mm512_sub_pd(_mm512_mul_pd(two, mu_u), one);
            const __m512d sin_theta =
                _mm512_mul_pd(two, _mm512_sqrt_pd(_mm512_mul_pd(mu_u, _mm512_sub_pd(one, mu_u))));
            ux = _mm512_mask_mov_pd(ux, scatter, _mm512_mul_pd(sin_theta, cos_phi));
            uy = _mm512_mask_mov_pd(uy, scatter, _mm512_mul_pd(sin_theta, sin_phi));
            uz = _mm512_mask_mov_pd(uz, scatter, cos_theta);
            scatters = _mm512_mask_add_epi64(scatters, scatter, scatters, one_i);
            tau = _mm512_mask_mov_pd(tau, scatter, d_tau);
            __mmask8 reflected = 0;
            if (hit) {  // the top plane, normal (0, 0, -1) into the air
                // tau -= distance sigma_t, clamped at 0 (rounding at a collision on the plane).
                tau = _mm512_mask_sub_pd(tau, hit, tau, _mm512_mul_pd(distance, sigma_t));
                tau = _mm512_mask_mov_pd(tau, _mm512_mask_cmp_pd_mask(hit, tau, zero, _CMP_LT_OQ),
                                         zero);
                // EvaluateFresnel: cos_i = d . n = -uz exactly (the zero products add nothing),
                // clamped to [0, 1]; core/fresnel.h's FresnelReflectance and RefractedCosine,
                // each in its own order of operations.
                const __m512d cos_i =
                    _mm512_min_pd(_mm512_max_pd(_mm512_sub_pd(zero, uz), zero), one);
                const __m512d one_minus = _mm512_sub_pd(one, cos_i);
                const __m512d one_plus = _mm512_add_pd(one, cos_i);
                const __m512d sin2_t_r = _mm512_mul_pd(_mm512_mul_pd(ratio2, one_minus), one_plus);
                const __mmask8 total = _mm512_mask_cmp_pd_mask(hit, sin2_t_r, one, _CMP_GE_OQ);
                const __m512d cos_t_r = _mm512_sqrt_pd(_mm512_sub_pd(one, sin2_t_r));
                const __m512d r_s =
                    _mm512_div_pd(_mm512_sub_pd(_mm512_mul_pd(ratio, cos_i), cos_t_r),
                                  _mm512_add_pd(_mm512_mul_pd(ratio, cos_i), cos_t_r));
                const __m512d r_p =
                    _mm512_div_pd(_mm512_sub_pd(cos_i, _mm512_mul_pd(ratio, cos_t_r)),
                                  _mm512_add_pd(cos_i, _mm512_mul_pd(ratio, cos_t_r)));
                __m512d reflectance = _mm512_mul_pd(
                    half, _mm512_add_pd(_mm512_mul_pd(r_s, r_s), _mm512_mul_pd(r_p, r_p)));
                reflectance = _mm512_mask_mov_pd(reflectance, total, one);
                const __m512d sin2_t = _mm512_mul_pd(ratio2, _mm512_mul_pd(one_minus, one_plus));
                __m512d cos_t = _mm512_sqrt_pd(_mm512_sub_pd(one, sin2_t));
                cos_t = _mm512_mask_mov_pd(
                    cos_t,
                    _mm512_cmp_pd_mask(sin2_t, one, _CMP_GE_OQ) |
                        _mm512_cmp_pd_mask(reflectance, one, _CMP_NLT_UQ),
                    zero);  // RefractedCosine's 0, and EvaluateFresnel's 0 when R = 1
                // kSplit: the transmitted part leaves, the rest reflects.
                const __m512d out = _mm512_sub_pd(w, _mm512_mul_pd(w, reflectance));
                const __mmask8 leaves = _mm512_mask_cmp_pd_mask(hit, out, zero, _CMP_GT_OQ);
                if (leaves) {
                    alignas(64) double ex[kLanes], ey[kLanes], ez[kLanes], ec[kLanes], ew[kLanes],
                        ep[kLanes];
                    alignas(64) std::int64_t es[kLanes];
                    _mm512_store_pd(ex, x), _mm512_store_pd(ey, y), _mm512_store_pd(ez, z);
                    _mm512_store_pd(ec, cos_t), _mm512_store_pd(ew, out);
                    _mm512_store_pd(ep, path), _mm512_store_si512(es, scatters);
                    for (int l = 0; l < kLanes; ++l) {
                        if (!(leaves & (1u << l))) continue;
                        pending_[l][pending_count_[l]++] = {ex[l], ey[l], ez[l], ec[l],
                                                            ew[l], ep[l], es[l]};
                        if (pending_count_[l] == kPendingExits)
                            room &= static_cast<__mmask8>(~(1u << l));
                    }
                }
                w = _mm512_mask_sub_pd(w, hit, w, out);
                const __mmask8 gone = _mm512_mask_cmp_pd_mask(hit, w, zero, _CMP_NGT_UQ);
                empty |= gone;
                reflected = hit & static_cast<__mmask8>(~gone);
                // ReflectDirection: d - (2 cos_i) n; only uz changes (n's zeros subtract 0).
                uz = _mm512_mask_sub_pd(uz, reflected, uz,
                                        _mm512_mul_pd(_mm512_mul_pd(two, cos_i), minus_one));
            }
            // Russian roulette below the threshold [Wang1995 sec. 3.6], after a scattering or a
            // reflection.
            const __mmask8 play =
                _mm512_mask_cmp_pd_mask(scatter | reflected, w, threshold, _CMP_LT_OQ);
            // Branch-free: some lane plays in about 3 rounds out of 10, in no pattern.
            const __mmask8 survive = _mm512_mask_cmp_pd_mask(play, aux, survival, _CMP_LT_OQ);
            const __mmask8 die = play & static_cast<__mmask8>(~survive);
            const __m512d boosted = _mm512_div_pd(w, survival);
            roulette = _mm512_mask_add_pd(roulette, survive, roulette, _mm512_sub_pd(boosted, w));
            roulette = _mm512_mask_sub_pd(roulette, die, roulette, w);
            w = _mm512_mask_mov_pd(w, survive, boosted);
            ended = empty | die;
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

// The lanes need what mc/rng.cpp's AVX-512 path needs (avx512f, avx512dq).
bool HasAvx512() {
    return PhiloxPathAvailable(PhiloxPath::kAvx512);
}

// The two kernels must agree bit for bit (tallies and events drawn) before either is timed.
bool LanesEqualScalar() {
    std::uint64_t scalar_events = 0, lane_events = 0;
    const Tally scalar = RunScalar(Rendering(), 1000, 20'000, scalar_events);
    const Tally lanes = RunLanes(Rendering(), 1000, 20'000, lane_events);
    return scalar == lanes && scalar_events == lane_events;
}

template <Tally (*kRun)(const Case&, std::uint64_t, std::uint64_t, std::uint64_t&)>
void Measure(benchmark::State& state) {  // main has checked for AVX-512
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
    state.counters["events_per_photon"] =
        static_cast<double>(events) / static_cast<double>(photons);
}

void BM_RenderingScalar(benchmark::State& state) {
    Measure<RunScalar>(state);
}
void BM_RenderingLanes(benchmark::State& state) {
    Measure<RunLanes>(state);
}
void BM_RenderingTableDraws(benchmark::State& state) {
    Measure<RunTableDraws>(state);
}

}  // namespace

BENCHMARK(BM_RenderingScalar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderingLanes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderingTableDraws)->Unit(benchmark::kMillisecond);

// The bitwise check first (ctest bench_lanes_fast runs it with a short timing): a lanes kernel
// that differs from the scalar one measures nothing.
int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    // Without AVX-512 there are no lanes to check: say so, and tell ctest the test was skipped
    // (its SKIP_RETURN_CODE) rather than passed.
    if (!HasAvx512()) {
        std::fprintf(stderr, "study_photon_lanes: this CPU has no AVX-512; nothing to check\n");
        return 77;
    }
    if (!LanesEqualScalar()) {
        std::fprintf(stderr,
                     "study_photon_lanes: the lanes' tallies differ from the scalar "
                     "kernel's on photons 1000-20999\n");
        return 1;
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
