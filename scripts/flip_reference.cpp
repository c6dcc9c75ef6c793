// The reference values of tests/compare/test_flip.cpp: NVIDIA's own FLIP implementation
// (NVlabs/flip, commit 1eb247c, BSD-3-Clause; its header src/cpp/FLIP.h, not part of sssval and
// not built by it) on the synthetic pairs A, B, C that the test defines the same way.
// Build and run outside the repository, with a checkout of NVlabs/flip in flip/:
//   g++ -O2 -std=c++17 -I flip/src/cpp scripts/flip_reference.cpp -o flip_reference
//   ./flip_reference                           # pairs A (LDR and HDR) and B
//   ./flip_reference 0.488093790 0.625597313   # and pair C at sssval's exposures
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "FLIP.h"
constexpr int W = 40, H = 32;
struct RGB {
    double r, g, b;
};
RGB PairA(int x, int y, bool test) {
    RGB v{x / double(W - 1), y / double(H - 1), ((x / 4 + y / 4) % 2) ? 0.8 : 0.2};
    if (test) {
        if (x >= 10 && x < 20 && y >= 8 && y < 16) v = {0.7 * v.r, 0.7 * v.g, 0.7 * v.b};
        if (x == 30 && y == 20) v = {1, 1, 1};
    }
    return v;
}
RGB PairB(int x, int y, bool test) {
    const double l = std::exp2(-6.0 + 10.0 * x / (W - 1)) * (1.0 + 0.3 * std::sin(0.7 * y));
    RGB v{0.9 * l, 0.6 * l, 0.3 * l};
    if (test) {
        const double f = 1.0 + 0.2 * std::cos(0.9 * x + 0.4 * y);
        v = {v.r * f, v.g * f, v.b * f};
        if (x >= 5 && x < 9 && y >= 5 && y < 9) v = {0, 0, 0};
    }
    return v;
}
RGB PairC(int x, int y, bool test) {
    const double dx = x - 20, dy = y - 16;
    RGB v{0, 0, 0};
    if (dx * dx + dy * dy <= 100) {
        const double s = 2.0 * (1.0 + 0.5 * x / W);
        v = {0.8 * s, 0.5 * s, 0.3 * s};
        if (test) v = {1.05 * v.r, 1.05 * v.g, 1.05 * v.b};
    } else if (test) {
        v = {0.01, 0.01, 0.01};
    }
    return v;
}
template <typename F>
void Run(const char* name, F f, bool hdr, float start = INFINITY, float stop = INFINITY) {
    FLIP::image<FLIP::color3> ref(W, H), tst(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            RGB a = f(x, y, false), b = f(x, y, true);
            ref.set(x, y, FLIP::color3(float(a.r), float(a.g), float(a.b)));
            tst.set(x, y, FLIP::color3(float(b.r), float(b.g), float(b.b)));
        }
    FLIP::Parameters p;
    p.startExposure = start;
    p.stopExposure = stop;
    FLIP::image<float> err(W, H, 0.0f);
    FLIP::evaluate(ref, tst, hdr, p, err);
    double sum = 0, mx = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            sum += err.get(x, y);
            mx = std::max(mx, double(err.get(x, y)));
        }
    std::printf(
        "%s %s mean %.7f max %.7f ppd %.6f start %.6f stop %.6f n %d  px(15,12) %.7f px(30,20) "
        "%.7f\n",
        name, hdr ? "HDR" : "LDR", sum / (W * H), mx, p.PPD, p.startExposure, p.stopExposure,
        p.numExposures, err.get(15, 12), err.get(30, 20));
}
int main(int argc, char** argv) {
    Run("A", PairA, false);
    Run("A", PairA, true);
    Run("B", PairB, true);
    if (argc == 3) Run("C", PairC, true, std::atof(argv[1]), std::atof(argv[2]));
}
