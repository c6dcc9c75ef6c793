#pragma once
// The versions of sssval's results: what the Monte Carlo cache (mc/run/cache.h) and the render
// cache (compare/image/render_cache.h) key on in place of the program's version, its git
// revision or a hash of its source bytes (docs/design.md#file-contracts, "Results versions").
//
// A cache entry is reused exactly when its inputs and these numbers are equal, so a reformat,
// a comment, a refactor or a new release that leaves every number unchanged keeps every cached
// result, and a change of any result must come with a new number here. The test
// tests/cli/test_results_version.cpp holds each number to a fingerprint of results (a layered
// slab, a mesh run, renders of the built-in scenes by both methods) recorded in
// data/results_fingerprints.json: change a result without a new number and it fails.
// Checkpoints record these numbers and a build of other numbers refuses to resume them, so a new
// number also needs the checkpoint seeds of the fuzz corpus written again
// (fuzz/corpus/checkpoint/ for the MC's, fuzz/corpus/render_checkpoint/ for the render's:
// tests/fuzz/test_fuzz_corpus.cpp wants each seed corpus to hold an accepted input).

namespace sssval {

/// Monte Carlo results of `sssval mc` (mc/, core/): every tally of every configuration.
inline constexpr int kMcResultsVersion = 1;

/// Rendered images (scene/, render/, diffusion/, and the MC kernel they run on): an MC render
/// depends on kMcResultsVersion too, and its cache keys on both.
/// 2: area lights occlude every shadow ray of both renderers (docs/rendering.md section 1): a
///    scene with an emitter between a light and a surface renders differently (no built-in
///    scene has one: their fingerprints are unchanged).
/// 3: a dirpole layer is evaluated with the light's direction, not as its normal-incidence Rd(r)
///    (docs/rendering.md#directional-layers-dirpole).
/// 4: a chromatic medium's walk picks a channel for every free flight (and scattering) in
///    proportion to throughput x albedo, with MIS per event, instead of one hero channel per walk
///    (docs/rendering.md#21-one-path-for-all-channels): chromatic renders change; grey ones do
///    not.
/// 5: the MC renderer takes the light seen straight through a chromatic medium by its
///    expectation and reaches quad and disc lights from inside where few face planes face them
///    (docs/rendering.md#27-light-straight-through-by-its-expectation,
///    docs/rendering.md#26-area-lights-from-inside), and a point light's refraction point stops
///    at its rounding (last bits): chromatic renders and point-light renders change.
inline constexpr int kRenderResultsVersion = 5;

}  // namespace sssval
