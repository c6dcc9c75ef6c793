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
