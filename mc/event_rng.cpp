#include "mc/event_rng.h"

namespace sssval::mc {

namespace {

// One refill's transforms; inlined into one function per instruction set below, where GCC
// vectorizes both loops (8 or 4 lanes; the baseline build has SSE2's 2 lanes).
inline __attribute__((always_inline)) void TransformEventUniforms(double* __restrict u,
                                                                  double* __restrict sin_phi) {
    constexpr int n = EventRng::kEventsPerRefill;
    for (int i = 0; i < n; ++i) u[i] = NegLogUniform(u[i]);
    for (int i = 0; i < n; ++i) {
        const Azimuth a = UniformAzimuth(u[32 + i]);
        u[32 + i] = a.cos_phi;
        sin_phi[i] = a.sin_phi;
    }
}

__attribute__((target("avx512f,avx512dq"))) void TransformAvx512(double* u, double* sin_phi) {
    TransformEventUniforms(u, sin_phi);
}

__attribute__((target("avx2"))) void TransformAvx2(double* u, double* sin_phi) {
    TransformEventUniforms(u, sin_phi);
}

void TransformPortable(double* u, double* sin_phi) {
    TransformEventUniforms(u, sin_phi);
}

}  // namespace

void TransformEventUniformsVia(PhiloxPath path, double* u, double* sin_phi) {
    switch (path) {
        case PhiloxPath::kAvx512:
            TransformAvx512(u, sin_phi);
            return;
        case PhiloxPath::kAvx2:
            TransformAvx2(u, sin_phi);
            return;
        case PhiloxPath::kPortable:
            TransformPortable(u, sin_phi);
            return;
    }
}

void EventRng::Refill() {
    static const PhiloxPath best = BestPhiloxPath();
    PhiloxUniforms(seed_, photon_, refills_ * PhotonRng::kBlocksPerRefill, u_);
    TransformEventUniformsVia(best, u_, sin_phi_);
    ++refills_;
    next_ = 0;
}

}  // namespace sssval::mc
