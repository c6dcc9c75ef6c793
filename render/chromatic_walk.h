#pragma once
// The MC renderer's random walk inside a chromatic medium: one walk for the three colour
// channels of a homogeneous object whose channels differ in sigma_a, sigma_s or g
// (docs/rendering.md#21-one-path-for-all-channels). A grey object (the three channels equal)
// takes the plane-parallel kernel itself (mc/transport.h) once, with one weight for all
// channels; this walk is the chromatic case, kept apart so that the kernel stays as it is.
//
// Hero channel with multiple importance sampling over the channels (one-sample MIS, balance
// heuristic, on the whole walk): at the entry one channel j is picked with probability q_j (q
// given by the caller, > 0 wherever a channel matters), and the walk is sampled as channel j's
// own walk would be (flights -ln u / sigma_t,j, HG with g_j). Each channel c is weighted by
//   W_c = f_c(walk) / sum_k q_k p_k(walk),
// f_c the walk's transport in channel c (sigma_s,c e^(-sigma_t,c t) per collision,
// e^(-sigma_t,c d) per flight cut by the boundary, p_HG,c per scattering; Fresnel choices are
// the same in every channel) and p_k the density of the same walk sampled as channel k. The
// walk carries w_c = f_c / P and r_k = p_k / P for a running scale P (renormalised after each
// event so that max_k r_k = 1: nothing over- or underflows that matters), so W_c = w_c / sum q r.
// Unbiased, and bounded: sum_k q_k p_k >= q_c p_c and f_c / p_c is channel c's weighted walk's
// weight (a product of albedos, <= 1), so W_c <= 1 / q_c. A grey medium gives W_c = the
// kernel's weight. At every scattering event the record is told W after the collision (the
// next-event estimation of the delta lights uses the walk so far, itself an MIS sample).
// Russian roulette below the kernel's threshold on the largest W_c, as the kernel does on its
// weight.
//
// Random numbers: the kernel's event stream (mc/event_rng.h: tau, the HG and azimuth uniforms,
// aux for the Fresnel choice and roulette) and the hero's uniform from the path's own stream
// at kChannelStreamBlock, so a walk depends on (seed, path) alone.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "mc/direction_sampling.h"
#include "mc/event_rng.h"
#include "mc/fresnel_boundary.h"
#include "mc/geometry.h"
#include "mc/henyey_greenstein.h"
#include "mc/photon_abort.h"
#include "mc/rng.h"
#include "mc/source.h"
#include "mc/transport.h"
#include "scene/scene.h"

namespace sssval::render {

/// First block of a camera path's stream for the chromatic walk's channel choices: after the
/// outside stream's (mc::kSourceStreamBlock, ...) and before the delta lights' reflection
/// chains (kSourceStreamBlock + 2^62, render/delta_lights.h), far from both.
inline constexpr std::uint64_t kChannelStreamBlock =
    mc::kSourceStreamBlock + (std::uint64_t{1} << 61);

/// The three channels' media of one object (one index of refraction).
struct ChromaticMedium {
    std::array<mc::KernelMedium, 3> channel;
    bool same_g = true;  ///< the three g equal: no phase-function weight

    explicit ChromaticMedium(const std::array<mc::KernelMedium, 3>& media)
        : channel(media), same_g(media[0].g == media[1].g && media[0].g == media[2].g) {}
    /// All three channels' coefficients equal: one kernel walk serves them all.
    bool Grey() const {
        auto same = [](const mc::KernelMedium& a, const mc::KernelMedium& b) {
            return a.sigma_a == b.sigma_a && a.sigma_s == b.sigma_s && a.g == b.g;
        };
        return same(channel[0], channel[1]) && same(channel[0], channel[2]);
    }
};

/// \brief The channel c with u S in [q_0 + ... + q_(c-1), q_0 + ... + q_c), S = q_0 + q_1 + q_2:
///        probability q_c / S. Never a channel of q = 0 (rounding at the top falls to the last
///        positive one).
inline int PickChannel(const scene::Rgb& q, double s, double u) {
    const double x = u * s;
    if (x < q[0]) return 0;
    if (x < q[0] + q[1] && q[1] > 0.0) return 1;
    if (q[2] > 0.0) return 2;
    return q[1] > 0.0 ? 1 : 0;
}

/// \brief One walk through a chromatic medium, from the entry on `entry` (outside) to its exit
///        or end (docs/rendering.md#21-one-path-for-all-channels).
/// \tparam G the object's boundary (one medium region: the media come from `medium`)
/// \tparam Record has Specular() (reflected at the entry: nothing entered), Lost(), Exit(pos,
///         direction outside, outward normal, weight W per channel, scatters) and Collision(pos,
///         incident, W, n) at every scattering event (W after the collision, n the event's
///         number on this walk), as the kernel's records do
/// \param hero the channels' probabilities of being the hero, up to a factor (>= 0, sum > 0;
///        a channel of 0 is never the hero and gets weight 0: give 0 only to a channel whose
///        light does not matter, e.g. of throughput 0)
/// \return the number of collisions
template <mc::Geometry G, class Record>
std::uint64_t TraceChromatic(const G& geometry, const ChromaticMedium& medium,
                             const mc::TransportControls& controls, const mc::Entry& entry,
                             const scene::Rgb& hero, mc::EventRng& rng, mc::PhotonRng& choices,
                             Record& record) {
    const std::array<mc::KernelMedium, 3>& m = medium.channel;
    Vec3 pos = entry.position;
    Vec3 dir = entry.direction;
    const mc::Interface first = geometry.NextInterface(pos, dir, mc::kOutsideTop);
    if (first.distance == kInfinity) {
        record.Lost();
        return 0;
    }
    pos = pos + first.distance * dir;
    mc::EventDraws draw = rng.Next();  // the entry's event
    {
        const mc::FresnelEvent f =
            mc::EvaluateFresnel(dir, first.normal, first.n_here, first.n_beyond);
        if (f.reflectance > 0.0 && draw.aux < f.reflectance) {
            record.Specular();
            return 0;
        }
        dir = mc::RefractDirection(dir, first.normal, f);
    }
    const double hero_sum = hero[0] + hero[1] + hero[2];
    const scene::Rgb q{hero[0] / hero_sum, hero[1] / hero_sum, hero[2] / hero_sum};
    const int j = PickChannel(hero, hero_sum, choices.Uniform());
    const mc::KernelMedium& mj = m[static_cast<std::size_t>(j)];
    scene::Rgb w{1.0, 1.0, 1.0}, r{1.0, 1.0, 1.0};
    // One event: w_c *= f_c, r_k *= p_k, then both scaled so that the largest r of a channel
    // that can be the hero (q > 0) is 1, so that sum q r >= min q > 0. False when no such
    // density is left (a walk of density < 1e-308 of the scale's: never in practice).
    auto update = [&](const scene::Rgb& f, const scene::Rgb& p) {
        double largest = 0.0;
        for (std::size_t c = 0; c < 3; ++c) {
            w[c] *= f[c];
            r[c] *= p[c];
            if (q[c] > 0.0) largest = std::max(largest, r[c]);
        }
        if (!(largest > 0.0) || !std::isfinite(largest)) return false;
        const double scale = 1.0 / largest;
        for (std::size_t c = 0; c < 3; ++c) {
            w[c] *= scale;
            r[c] *= scale;
        }
        return true;
    };
    // W_c; a channel that cannot be the hero gets 0 (its throughput outside is 0: nothing to
    // estimate, and its w and r may have left the range of doubles).
    auto weight = [&]() {
        double mixture = 0.0;
        for (std::size_t c = 0; c < 3; ++c)
            if (q[c] > 0.0) mixture += q[c] * r[c];
        scene::Rgb out{0.0, 0.0, 0.0};
        for (std::size_t c = 0; c < 3; ++c)
            if (q[c] > 0.0) out[c] = w[c] / mixture;
        return out;
    };
    const int region = first.beyond;
    int scatters = 0;
    std::uint64_t collisions = 0, steps = 0;
    for (;;) {
        if (++steps > controls.max_steps) {
            record.Lost();
            break;
        }
        if ((steps & (mc::kAbortPollSteps - 1)) == 0 && steps >= mc::kAbortGraceSteps &&
            mc::PhotonAbortRequested()) {
            mc::CountAbortedPhoton();
            record.Lost();
            break;
        }
        const double free_path = mj.sigma_t > 0.0 ? draw.tau * mj.inv_sigma_t : kInfinity;
        const mc::Interface hit = geometry.NextInterfaceWithin(pos, dir, region, free_path);

        if (free_path < hit.distance) {
            pos = pos + free_path * dir;
            ++collisions;
            scene::Rgb f, p;
            for (std::size_t c = 0; c < 3; ++c) {
                const double e = std::exp(-m[c].sigma_t * free_path);
                f[c] = m[c].sigma_s * e;
                p[c] = m[c].sigma_t * e;
            }
            draw = rng.Next();
            if (!update(f, p)) {
                record.Lost();
                break;
            }
            const scene::Rgb now = weight();
            if (!(now[0] > 0.0 || now[1] > 0.0 || now[2] > 0.0)) break;  // absorbed everywhere
            record.Collision(pos, dir, now, scatters + 1);
            if (medium.same_g) {  // p_HG,c = p_HG,k: no weight
                dir = mj.g == 0.0
                          ? mc::IsotropicDirection(draw.mu_u, draw.azimuth)
                          : mc::RotateAbout(dir, mc::SampleHenyeyGreenstein(mj.g, draw.mu_u),
                                            draw.azimuth);
            } else {
                // The hero's HG (exactly 2u - 1 at g = 0); every channel's density at it.
                const double cos_theta = mc::SampleHenyeyGreenstein(mj.g, draw.mu_u);
                scene::Rgb pdf;
                for (std::size_t c = 0; c < 3; ++c)
                    pdf[c] = mc::HenyeyGreensteinPdf(m[c].g, cos_theta);
                if (!update(pdf, pdf)) {
                    record.Lost();
                    break;
                }
                dir = mc::RotateAbout(dir, cos_theta, draw.azimuth);
            }
            ++scatters;
            const scene::Rgb after = weight();
            if (std::max(after[0], std::max(after[1], after[2])) < controls.roulette_threshold) {
                if (!(draw.aux < controls.roulette_survival)) break;
                for (double& x : w) x /= controls.roulette_survival;
            }
            continue;
        }

        if (hit.distance == kInfinity) {  // no boundary ahead and no collision
            record.Lost();
            break;
        }
        pos = pos + hit.distance * dir;
        {
            scene::Rgb e;
            for (std::size_t c = 0; c < 3; ++c) e[c] = std::exp(-m[c].sigma_t * hit.distance);
            if (!update(e, e)) {
                record.Lost();
                break;
            }
        }
        if (hit.beyond >= 0)
            throw std::logic_error("TraceChromatic: a geometry of one medium region only");
        const mc::FresnelEvent f = mc::EvaluateFresnel(dir, hit.normal, hit.n_here, hit.n_beyond);
        draw = rng.Next();
        if (f.reflectance > 0.0 && draw.aux < f.reflectance) {
            dir = mc::ReflectDirection(dir, hit.normal, f.cos_i);
            continue;
        }
        record.Exit(pos, mc::RefractDirection(dir, hit.normal, f), hit.normal, weight(), scatters);
        break;
    }
    return collisions;
}

}  // namespace sssval::render
