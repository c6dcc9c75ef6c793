/* The classical dipole [Jensen2001] as an sssval plugin: the example of include/sssval/plugin.h.
 * Its rows equal the built-in `dipole` (tests/cli/test_cli_plugins.cpp checks 1e-12 relative).
 *
 * Build: cc -O2 -fPIC -shared -I<sssval>/include dipole_plugin.c -o dipole_plugin.so -lm
 * Use:   sssval compare --plugin ./dipole_plugin.so --models cdipole,bd --material skin1:R
 *
 * The built-in model's equations (diffusion/dipole.h): D = 1/(3 sigma_t'), sigma_tr = sqrt(sigma_a
 * / D), A = (1 + Fdr)/(1 - Fdr), z_r = 1/sigma_t', z_v = z_r + 4 A D, and R(r) = alpha' [E(z_r, r)
 * - E(-z_v, r)] with the point-source flux E(u, r) = u (1 + s rho) e^{-s rho} / (4 pi rho^3), rho =
 * sqrt(r^2 + u^2). */
#include <math.h>

#include "sssval/plugin.h"

struct dipole {
    double alpha, sigma_tr, z_r, z_v;
};

static struct dipole derive(const sssval_medium* m) {
    struct dipole d;
    const double diffusion = 1.0 / (3.0 * m->sigma_t_reduced);
    const double a = (1.0 + m->fdr) / (1.0 - m->fdr);
    d.alpha = m->albedo_reduced;
    d.sigma_tr = sqrt(m->mua / diffusion);
    d.z_r = 1.0 / m->sigma_t_reduced;
    d.z_v = d.z_r + 2.0 * (2.0 * a * diffusion);
    return d;
}

static double flux(double u, double r, double s) {
    const double rho = hypot(r, u);
    if (rho == 0.0) return 0.0;
    return u * (1.0 + s * rho) * exp(-s * rho) / (4.0 * 3.14159265358979323846 * rho * rho * rho);
}

static int reflectance(const sssval_medium* m, const double* r, size_t n, double* out,
                       unsigned* flags) {
    const struct dipole d = derive(m);
    (void)flags;
    if (!(m->fdr < 1.0)) return 1; /* no physical boundary */
    for (size_t i = 0; i < n; ++i)
        out[i] = d.alpha * (flux(d.z_r, r[i], d.sigma_tr) - flux(-d.z_v, r[i], d.sigma_tr));
    return 0;
}

static int total_reflectance(const sssval_medium* m, double* out, unsigned* flags) {
    const struct dipole d = derive(m);
    (void)flags;
    *out = 0.5 * d.alpha * (exp(-d.sigma_tr * d.z_r) + exp(-d.sigma_tr * d.z_v));
    return 0;
}

static const sssval_model models[] = {
    {"cdipole", "classical dipole written in C against include/sssval/plugin.h",
     SSSVAL_LIGHT_MULTIPLE, 0, 1, reflectance, 0, total_reflectance, 0},
};

static const sssval_plugin plugin = {SSSVAL_PLUGIN_ABI_VERSION, "example dipole", 1, models};

const sssval_plugin* sssval_plugin_entry(void) {
    return &plugin;
}
