"""sssval.mc and sssval.load_mc against `sssval mc`: bitwise the same totals and profiles for
the same configuration, seed and photon count, whatever the thread counts."""
import json
import os

import numpy as np
import pytest

import sssval
from conftest import as_keywords, cli_error, read_csv_rows, read_json, run_cli

PHOTONS = 20000
TOTALS = {"rd": "Rd", "rd_single": "Rd_single", "rd_multiple": "Rd_multiple",
          "r_specular": "R_specular", "tt": "Tt", "tt_single": "Tt_single",
          "tt_multiple": "Tt_multiple", "absorbed": "A"}


def assert_same_as_summary(result, summary_dir):
    summary = read_json(os.path.join(summary_dir, "summary.json"))
    assert result.photons == summary["photons"] == PHOTONS
    assert result.seed == summary["seed"] and result.events == summary["events"]
    for attribute, key in TOTALS.items():
        mean, stderr = getattr(result, attribute)
        assert (mean, stderr) == (summary[key]["mean"], summary[key]["stderr"]), attribute
    with open(os.path.join(summary_dir, "rd.csv")) as f:
        rows = read_csv_rows(f.read())
    profile = result.rd_profile
    assert len(rows) == len(profile["rd"]) > 0
    for column, values in profile.items():
        assert np.array_equal(values, np.array([float(row[column]) for row in rows])), column
    assert result.rd_profile["rd"].sum() > 0


def test_medium_keywords_equal_cli_flags_bitwise(tmp_path):
    out = tmp_path / "cli"
    run_cli("mc", "--mua", "0.1", "--mus", "10", "--g", "0.8", "--eta", "1.4", "--photons",
            PHOTONS, "--seed", 7, "--threads", 1, "--bins", 50, "--r-max", 4, "--out", out,
            "--quiet")
    for threads in (1, 2):
        result = sssval.mc(mua=0.1, mus=10.0, g=0.8, eta=1.4, photons=PHOTONS, seed=7,
                           threads=threads, bins=50, r_max=4.0)
        assert not result.partial and result.stop_reason == "photons"
        assert_same_as_summary(result, out)
    # The scattering-order split adds up (rd = single + multiple + unscattered, per bin too).
    p = result.rd_profile
    assert np.allclose(p["rd_single"] + p["rd_multiple"], p["rd"], rtol=1e-12, atol=0)


def test_layers_equal_cli_config_file_bitwise(tmp_path):
    config = {"layers": [{"mua": 0.05, "mus": 5.0, "g": 0.9, "n": 1.4, "thickness": 0.7},
                         {"mua": 0.2, "mus": 2.0, "g": 0.5, "n": 1.33, "thickness": 1.5}],
              "n_above": 1.0, "n_below": 1.2,
              "tallies": {"r_max": 3.0, "bins": 30, "log_bins": True, "r_min": 0.01}}
    path = tmp_path / "stack.json"
    path.write_text(json.dumps(config))
    out = tmp_path / "cli"
    run_cli("mc", "--config", path, "--photons", PHOTONS, "--seed", 3, "--threads", 2, "--out",
            out, "--quiet")
    result = sssval.mc(layers=config["layers"], n_above=1.0, n_below=1.2, r_max=3.0, bins=30,
                       log_bins=True, r_min=0.01, photons=PHOTONS, seed=3, threads=1)
    assert_same_as_summary(result, out)
    assert result.is_slab and result.tt_profile is not None
    assert len(result.absorbed_per_layer) == 2
    # The same through config=: the whole --config object.
    again = sssval.mc(config=config, photons=PHOTONS, seed=3, threads=2)
    assert again.rd == result.rd and again.tt == result.tt
    # Energy balance: everything is reflected, transmitted or absorbed (within roulette noise).
    total = result.rd[0] + result.r_specular[0] + result.tt[0] + result.absorbed[0]
    assert abs(total - 1.0) < 1e-2


def test_load_mc_reads_what_the_run_wrote(tmp_path):
    out = tmp_path / "run"
    result = sssval.mc(mua=0.1, mus=1.0, photons=PHOTONS, seed=5, threads=2, out=str(out),
                       xy_bins=8, xy_half_width=2.0)
    for name in ("summary.json", "rd.csv", "checkpoint.json", "rd_xy.csv"):
        assert (out / name).is_file(), name
    loaded = sssval.load_mc(str(out))
    assert loaded.rd == result.rd and loaded.photons == PHOTONS and loaded.dir == str(out)
    for column in result.rd_profile:
        assert np.array_equal(loaded.rd_profile[column], result.rd_profile[column])
    assert result.rd_xy["rd"].shape == (8, 8) and loaded.rd_xy is None
    assert result.config["photons"] == PHOTONS and loaded.summary["seed"] == 5
    # The echoed configuration re-runs to the same result.
    assert sssval.mc(config=loaded.config, threads=1).rd == result.rd
    with pytest.raises(ValueError, match="summary.json"):
        sssval.load_mc(str(tmp_path / "missing"))


def test_xy_multiple_equals_cli_and_splits_the_map(tmp_path):
    """xy_multiple=True: the multiply scattered Rd(x, y) of `sssval mc --xy-multiple`, bitwise,
    never above the whole map, and the difference (light scattered once: nothing leaves a
    half-space unscattered without the specular reflection, which Rd excludes) brackets the
    radial tally's single scattering: the map's square holds the disc r < half width and lies
    inside the plane, photon by photon, so sum over the disc <= sum over the square <= rd_single
    (to rounding)."""
    n, half = 16, 3.0
    out = tmp_path / "cli"
    run_cli("mc", "--mua", "0.5", "--mus", "0.5", "--eta", "1.3", "--photons", PHOTONS, "--seed",
            11, "--threads", 2, "--xy-bins", n, "--xy-half-width", half, "--xy-multiple",
            "--bins", 40, "--r-max", half, "--out", out, "--quiet")
    result = sssval.mc(mua=0.5, mus=0.5, eta=1.3, photons=PHOTONS, seed=11, threads=1,
                       xy_bins=n, xy_half_width=half, xy_multiple=True, bins=40, r_max=half)
    with open(out / "rd_xy.csv") as f:
        rows = read_csv_rows(f.read())
    total, multiple = result.rd_xy, result.rd_xy_multiple
    assert multiple["rd"].shape == (n, n) and np.array_equal(multiple["edges"], total["edges"])
    # rd_xy.csv: rows by y then x, so row iy * n + ix is cell [iy, ix].
    for column, key in (("rd", "rd"), ("rd_stderr", "rd_stderr")):
        assert np.array_equal(total[key].ravel(), [float(r[column]) for r in rows]), column
    for column, key in (("rd_multiple", "rd"), ("rd_multiple_stderr", "rd_stderr")):
        assert np.array_equal(multiple[key].ravel(), [float(r[column]) for r in rows]), column
    assert np.all(multiple["rd"] <= total["rd"] * (1 + 1e-12))
    single = total["rd"] - multiple["rd"]
    assert single.sum() > 0.1 * total["rd"].sum()  # albedo 0.5: single scattering is large
    cell = (2 * half / n) ** 2
    in_square = single.sum() * cell
    p = result.rd_profile
    in_disc = np.sum(p["rd_single"] * np.pi * (p["r_hi"] ** 2 - p["r_lo"] ** 2))
    assert in_disc <= in_square * (1 + 1e-9)
    assert in_square <= result.rd_single[0] * (1 + 1e-9)
    assert in_square > 0.8 * result.rd_single[0]  # the map holds most of it (+-3 mfp)
    # Off: None; without a map: the config's own message.
    assert sssval.mc(mua=0.5, mus=0.5, photons=100, xy_bins=4,
                     xy_half_width=1.0).rd_xy_multiple is None
    with pytest.raises(ValueError, match="xy_multiple"):
        sssval.mc(mua=0.5, mus=0.5, photons=100, xy_multiple=True)


@pytest.mark.parametrize("cli_args,keywords", [
    (["--mua", "-1", "--mus", "1"], dict(mua=-1.0, mus=1.0)),
    (["--mua", "0.1"], dict(mua=0.1)),
    (["--mua", "0.1", "--mus", "1", "--g", "2"], dict(mua=0.1, mus=1.0, g=2.0)),
    (["--material", "skin1"], dict(material="skin1")),
    (["--material", "skin1:R", "--threads", "-1"], dict(material="skin1:R", threads=-1)),
])
def test_errors_are_value_errors_with_the_cli_message(tmp_path, cli_args, keywords):
    line = cli_error("mc", *cli_args, "--photons", 100, "--out", tmp_path / "x", "--quiet")
    with pytest.raises(ValueError) as error:
        sssval.mc(photons=100, **keywords)
    assert as_keywords(line).endswith(str(error.value)), (line, str(error.value))


def test_config_errors_name_the_key():
    with pytest.raises(ValueError, match=r"layers\[0\]\.g"):
        sssval.mc(layers=[{"mua": 0.1, "mus": 1.0, "g": 1.5}], photons=100)
    with pytest.raises(ValueError, match="bins"):
        sssval.mc(mua=0.1, mus=1.0, bins=-3, photons=100)
    with pytest.raises(TypeError, match="did you mean 'photons'"):
        sssval.mc(mua=0.1, mus=1.0, photon=100)
    with pytest.raises(ValueError, match="not both"):
        sssval.mc(mua=0.1, mus=1.0, layers=[{"mua": 0.1, "mus": 1.0}], photons=100)


def test_mcml_tallies_equal_the_cli_csvs(tmp_path):
    # A(z), A(r, z) and Rd/Tt by exit angle (the tallies `sssval mc --z-bins --dz --alpha-bins`
    # writes, issue 11) are the CLI's numbers bit for bit.
    out = tmp_path / "cli"
    run_cli("mc", "--mua", "0.1", "--mus", "5", "--g", "0.8", "--eta", "1.4", "--thickness", 1,
            "--photons", PHOTONS, "--seed", 9, "--bins", 20, "--r-max", 2, "--z-bins", 10,
            "--dz", 0.1, "--alpha-bins", 6, "--out", out, "--quiet")
    result = sssval.mc(mua=0.1, mus=5.0, g=0.8, eta=1.4, thickness=1.0, photons=PHOTONS, seed=9,
                       threads=2, bins=20, r_max=2.0, z_bins=10, dz=0.1, alpha_bins=6)

    def column(name, key):
        with open(out / name) as f:
            return np.array([float(row[key]) for row in read_csv_rows(f.read())])

    assert np.array_equal(result.a_z["a_z"], column("a_z.csv", "a_z"))
    assert np.array_equal(result.a_z["a_z_stderr"], column("a_z.csv", "a_z_stderr"))
    assert np.array_equal(result.a_z["edges"][:-1], column("a_z.csv", "z_lo"))
    assert result.a_z["a_z"].sum() > 0
    # a_rz.csv: radial bins by z bins, then one r >= r_max row per z bin.
    a_rz = column("a_rz.csv", "a_rz")
    assert result.a_rz["a_rz"].shape == (20, 10)
    assert np.array_equal(result.a_rz["a_rz"].ravel(), a_rz[:200])
    assert np.array_equal(result.a_rz["r_overflow"], a_rz[200:])
    for name, q in (("rd_alpha", "rd"), ("tt_alpha", "tt")):
        tally = getattr(result, name)
        assert np.array_equal(tally[q], column(name + ".csv", q)), name
        assert np.array_equal(tally[q + "_stderr"], column(name + ".csv", q + "_stderr")), name
        assert tally["edges"][0] == 0 and abs(tally["edges"][-1] - np.pi / 2) < 1e-15
        # Integrated over the solid angle, the per-sr values give the total (within rounding).
        solid = 2 * np.pi * (np.cos(tally["edges"][:-1]) - np.cos(tally["edges"][1:]))
        assert np.isclose((tally[q] * solid).sum(), getattr(result, q)[0], rtol=1e-9)
    for name, q in (("rd_r_alpha", "rd"), ("tt_r_alpha", "tt")):
        tally = getattr(result, name)
        assert tally[q].shape == (20, 6)
        assert np.array_equal(tally[q].ravel(), column(name + ".csv", q)), name
    # A semi-infinite run has no transmission tallies, and a run without them has none at all.
    semi = sssval.mc(mua=0.1, mus=5.0, photons=1000, seed=1, alpha_bins=4)
    assert semi.rd_alpha is not None and semi.tt_alpha is None and semi.a_z is None
