"""sssval.register_model: a Python function as a model, in sssval.profile, sssval.total and
sssval.compare, as a built-in model is (issue 20, part 2)."""
import math

import numpy as np
import pytest

import sssval

PI = math.pi


def classical_dipole(r, medium):
    """The classical dipole [Jensen2001] written in NumPy (diffusion/dipole.h), with the exact
    Fresnel moment Fdr taken from sssval's own model at r -> its A: here A for eta = 1 is 1."""
    assert medium.eta == 1.0
    a = 1.0
    d = 1.0 / (3.0 * medium.sigma_t_prime)
    s = math.sqrt(medium.mua / d)
    z_r = 1.0 / medium.sigma_t_prime
    z_v = z_r + 4.0 * a * d

    def flux(u):
        rho = np.hypot(r, u)
        return u * (1.0 + s * rho) * np.exp(-s * rho) / (4.0 * PI * rho ** 3)

    return medium.albedo_prime * (flux(z_r) - flux(-z_v))


@pytest.fixture
def dipole_model():
    calls = []

    def fn(r, medium):
        calls.append(len(r))
        return classical_dipole(r, medium)

    name = sssval.register_model("pydipole", fn, part="multiple")
    yield name, calls
    sssval.unregister_model(name)


def test_profile_and_total_take_a_python_model(dipole_model):
    name, calls = dipole_model
    assert name == "pydipole"
    r = np.geomspace(0.01, 30.0, 200)
    values, flags = sssval.profile(name, r, mua=0.05, mus=1.0, eta=1.0)
    expected, _ = sssval.profile("dipole", r, mua=0.05, mus=1.0, eta=1.0)
    # The same formula in NumPy: equal to rounding.
    np.testing.assert_allclose(values, expected, rtol=1e-12)
    assert (flags == 0).all()
    # Vectorised: one call for the whole array of one medium.
    assert calls == [200]
    # No total given: R integrated numerically, against the dipole's closed form.
    total, _ = sssval.total(name, mua=0.05, mus=1.0, eta=1.0)
    assert total == pytest.approx(sssval.total("dipole", mua=0.05, mus=1.0, eta=1.0)[0],
                                  rel=1e-7)
    listed = {m["name"]: m for m in sssval.models()}
    assert listed[name]["origin"] == "python"
    assert listed[name]["light"] == "multiple"


def test_compare_takes_a_python_model(dipole_model, tmp_path):
    name, _ = dipole_model
    out = tmp_path / "mc"
    sssval.mc(mua=0.05, mus=1.0, eta=1.0, photons=20000, seed=3, threads=2, bins=30,
              log_bins=True, r_min=0.02, r_max=12.0, out=str(out))
    rows = sssval.compare(sssval.load_mc(str(out)), models=["dipole", name])
    by_row = {r["row"]: r for r in rows}
    for suffix in ("", "+ss", "@total"):
        mine, builtin = by_row[name + suffix], by_row["dipole" + suffix]
        assert mine["error"] is None
        for key in ("l1", "l2", "max_abs_rel_error"):
            assert mine[key] == pytest.approx(builtin[key], rel=1e-9), (suffix, key)


def test_python_model_errors_name_the_model():
    def raises(r, medium):
        raise ZeroDivisionError("my bug")

    def wrong_length(r, medium):
        return np.ones(len(r) + 1)

    def nan(r, medium):
        return np.where(r > 1.0, np.nan, 1.0)

    def negative(r, medium):
        return -np.ones_like(r)

    for name, fn in (("raises", raises), ("wronglen", wrong_length), ("nanmodel", nan),
                     ("negative", negative)):
        sssval.register_model(name, fn)
    try:
        with pytest.raises(ValueError, match=r"model 'raises'.*ZeroDivisionError.*my bug"):
            sssval.profile("raises", [1.0], mua=0.1, mus=1.0)
        with pytest.raises(ValueError, match=r"model 'wronglen'.*1-d array of 2 numbers"):
            sssval.profile("wronglen", [1.0, 2.0], mua=0.1, mus=1.0)
        with pytest.raises(ValueError, match=r"model 'nanmodel': R at r = 2 mm is nan"):
            sssval.profile("nanmodel", [0.5, 2.0], mua=0.1, mus=1.0)
        values, flags = sssval.profile("negative", [0.5], mua=0.1, mus=1.0)
        assert values[0] == -1.0 and flags[0] == sssval.OUTSIDE_DOMAIN
    finally:
        for name in ("raises", "wronglen", "nanmodel", "negative"):
            sssval.unregister_model(name)
    # Names: a built-in's is refused, as are names that cannot be report rows.
    with pytest.raises(ValueError, match="built-in"):
        sssval.register_model("bd", negative)
    with pytest.raises(ValueError, match="only letters"):
        sssval.register_model("my+ss", negative)
    with pytest.raises(ValueError, match="part 'double'"):
        sssval.register_model("mine", negative, part="double")
    with pytest.raises(ValueError, match="no Python model"):
        sssval.unregister_model("dipole")


def test_redefining_a_python_model_replaces_it():
    sssval.register_model("twice", lambda r, m: np.full_like(r, 1.0))
    sssval.register_model("twice", lambda r, m: np.full_like(r, 2.0))
    try:
        values, _ = sssval.profile("twice", [1.0], mua=0.1, mus=1.0)
        assert values[0] == 2.0
        assert [m["name"] for m in sssval.models()].count("twice") == 1
    finally:
        sssval.unregister_model("twice")
