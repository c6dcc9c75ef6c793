/* sssval model plugins: your profile code, compiled as a shared library, under sssval's ground
 * truth (docs/plugins.md). C, so that any renderer can implement it.
 *
 * A plugin exports one symbol, sssval_plugin_entry, returning a table of models. sssval loads
 * it with `--plugin lib.so` (or SSSVAL_PLUGIN_PATH) and every subcommand that takes --model or
 * --models takes the plugin's models by name, as it takes a built-in model.
 *
 * Conventions (the same as sssval's own models):
 *   - lengths in mm, coefficients in mm^-1, R(r) and T(r) in mm^-2;
 *   - a normally incident pencil beam; values per unit power that ENTERED the medium (sssval
 *     multiplies by the entry transmittance 1 - F(0) when it compares with the Monte Carlo);
 *   - eta = n_medium / n_outside.
 *
 * Versioning: SSSVAL_PLUGIN_ABI_VERSION changes whenever a struct below changes; sssval refuses
 * a plugin built against another version (exit status 2, naming the plugin).
 */
#ifndef SSSVAL_PLUGIN_H
#define SSSVAL_PLUGIN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SSSVAL_PLUGIN_ABI_VERSION 1

/* The medium a model is evaluated for. */
typedef struct sssval_medium {
    double mua;       /* absorption coefficient sigma_a (mm^-1) */
    double mus;       /* scattering coefficient sigma_s (mm^-1) */
    double g;         /* Henyey-Greenstein mean cosine */
    double eta;       /* n_medium / n_outside at the top surface */
    double thickness; /* slab thickness (mm); INFINITY for a semi-infinite medium */
    double eta_below; /* n_medium / n_below at the bottom face (= eta when not given) */
    /* Derived, for convenience: */
    double sigma_t_reduced; /* sigma_a + (1 - g) sigma_s (mm^-1) */
    double albedo_reduced;  /* (1 - g) sigma_s / sigma_t_reduced */
    double mean_free_path;  /* 1 / sigma_t_reduced (mm) */
    /* The boundary as sssval's own models see it (Fresnel moments by exact quadrature, or the
     * papers' fits with --moments fit): C1, C2 of the internal reflectance at eta, and the
     * internal diffuse reflectance Fdr (= 2 C1 exactly, or the fit). */
    double fresnel_c1;
    double fresnel_c2;
    double fdr;
} sssval_medium;

/* Which part of the reflected light a model describes: the Monte Carlo tally it is compared
 * with. */
enum sssval_light {
    SSSVAL_LIGHT_MULTIPLE = 0, /* light scattered two or more times */
    SSSVAL_LIGHT_SINGLE = 1,   /* light scattered exactly once */
    SSSVAL_LIGHT_TOTAL = 2     /* both */
};

/* Validity flags a model may set per value (the same bits as sssval's own). */
enum sssval_flag {
    SSSVAL_FLAG_OUTSIDE_DOMAIN = 1u << 1, /* the medium or radius is outside the model's domain */
    SSSVAL_FLAG_NOT_CONVERGED = 1u << 2,  /* a series or quadrature missed its tolerance */
    SSSVAL_FLAG_NEAR_FIELD_UNRELIABLE = 1u << 3 /* e.g. too close to the source */
};

/* R(r) or T(r) at n radii: out[i] the value at r[i] (mm^-2), flags[i] its flags (sssval
 * zeroes both first). Return 0 on success; anything else means the model cannot be evaluated
 * for this medium (sssval reports the status with the plugin's and the model's names). */
typedef int (*sssval_profile_fn)(const sssval_medium* medium, const double* r, size_t n,
                                 double* out, unsigned* flags);

/* A total (dimensionless) into *out and *flags; return 0 on success. */
typedef int (*sssval_total_fn)(const sssval_medium* medium, double* out, unsigned* flags);

typedef struct sssval_model {
    const char* name;        /* the model's name in sssval (letters, digits, '_', '-', '.') */
    const char* description; /* one line for reports */
    int light;               /* an sssval_light */
    int handles_slab;        /* 1: finite thickness modelled (else flagged semi-infinite-only) */
    int thread_safe;         /* 1: the functions may run on several threads at once */
    sssval_profile_fn reflectance;       /* required */
    sssval_profile_fn transmittance;     /* optional (NULL): T(r) of a slab */
    sssval_total_fn total_reflectance;   /* optional: NULL = sssval integrates R(r) */
    sssval_total_fn total_transmittance; /* optional: NULL = sssval integrates T(r) */
} sssval_model;

typedef struct sssval_plugin {
    unsigned abi_version; /* SSSVAL_PLUGIN_ABI_VERSION */
    const char* name;     /* for messages */
    size_t model_count;
    const sssval_model* models;
} sssval_plugin;

/* The one symbol a plugin exports. */
const sssval_plugin* sssval_plugin_entry(void);

#ifdef __cplusplus
}
#endif

#endif /* SSSVAL_PLUGIN_H */
