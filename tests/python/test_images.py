"""sssval.load_exr on a file written by `sssval render`."""
import json

import numpy as np
import pytest

import sssval
from conftest import run_cli


def test_load_exr_of_a_render(tmp_path):
    out = tmp_path / "render"
    run_cli("render", "skin-sphere", "--width", 12, "--height", 9, "--spp", 2, "--out", out,
            "--threads", 2, "--quiet")
    exr = sssval.load_exr(str(out / "render.exr"))
    assert exr["width"] == 12 and exr["height"] == 9
    assert "beauty" in exr["layers"]
    for name, pixels in exr["layers"].items():
        assert pixels.shape == (9, 12, 3) and pixels.dtype == np.float32, name
        assert np.all(np.isfinite(pixels)), name
    assert set(exr["stderr"]) <= set(exr["layers"]) and "beauty" in exr["stderr"]
    assert np.all(exr["stderr"]["beauty"] >= 0)
    assert np.any(exr["layers"]["beauty"] > 0)
    # Provenance travels in the header's string attributes.
    assert exr["attributes"].get("seed") == "1"
    summary = json.loads((out / "summary.json").read_text())
    assert exr["attributes"].get("git") == summary.get("git", exr["attributes"].get("git"))


def test_load_exr_errors(tmp_path):
    with pytest.raises(ValueError, match="missing.exr"):
        sssval.load_exr(str(tmp_path / "missing.exr"))
    bad = tmp_path / "bad.exr"
    bad.write_bytes(b"not an exr file")
    with pytest.raises(ValueError, match="bad.exr"):
        sssval.load_exr(str(bad))


def test_imgdiff_equals_the_cli(tmp_path):
    # Two independent MC renders (seeds 1 and 2) of the same scene: Python's metrics are the
    # CLI's metrics.json, number for number, and an image against itself has no error.
    for seed in (1, 2):
        run_cli("render", "skin-sphere", "--width", 10, "--height", 8, "--spp", 2, "--seed", seed,
                "--out", tmp_path / f"r{seed}", "--threads", 2, "--quiet")
    ref, test = str(tmp_path / "r1" / "render.exr"), str(tmp_path / "r2" / "render.exr")
    run_cli("imgdiff", ref, test, "--layers", "beauty", "--mask", "mask", "--out",
            tmp_path / "cli")
    cli = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    py = sssval.imgdiff(ref, test, out=str(tmp_path / "py"), layers="beauty", mask="mask")
    assert py == cli
    assert (tmp_path / "py" / "metrics.json").read_text() == \
        (tmp_path / "cli" / "metrics.json").read_text()
    same = sssval.imgdiff(ref, ref, layers="beauty")
    # The MC render's own half images give a noise floor (half1 against half0), not zero.
    relmse = list(values_of(without_noise_floor(same), "relmse"))
    assert relmse and all(v == 0 for v in relmse)
    assert any(v > 0 for v in values_of(same, "relmse"))
    assert any(v > 0 for v in values_of(py, "relmse"))
    # FLIP through Python is the CLI's --metric flip.
    run_cli("imgdiff", ref, test, "--layers", "beauty", "--metric", "flip", "--ppd", "30",
            "--out", tmp_path / "cli_flip")
    py_flip = sssval.imgdiff(ref, test, layers="beauty", flip=True, ppd=30)
    assert py_flip == json.loads((tmp_path / "cli_flip" / "metrics.json").read_text())
    assert py_flip["pairs"][0]["flip"]["ppd"] == 30
    assert 0 < py_flip["pairs"][0]["flip"]["all"]["mean"] < 1


def without_noise_floor(tree):
    """The JSON tree without its noise_floor_* entries."""
    if isinstance(tree, dict):
        return {k: without_noise_floor(v) for k, v in tree.items()
                if not k.startswith("noise_floor")}
    if isinstance(tree, list):
        return [without_noise_floor(v) for v in tree]
    return tree


def values_of(tree, key):
    """Every number stored under `key` anywhere in a JSON tree (not the definitions' text)."""
    if isinstance(tree, dict):
        for k, v in tree.items():
            if k == key and isinstance(v, (int, float)):
                yield v
            else:
                yield from values_of(v, key)
    elif isinstance(tree, list):
        for v in tree:
            yield from values_of(v, key)


def test_imgdiff_errors(tmp_path):
    with pytest.raises(ValueError, match="missing.exr"):
        sssval.imgdiff(str(tmp_path / "missing.exr"), str(tmp_path / "missing.exr"))
