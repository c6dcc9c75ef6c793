"""examples/error_curves.py runs headless and draws the guide's error-curve figure."""
import os
import subprocess
import sys

from conftest import REPO


def test_error_curves_example(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, os.path.join(REPO, "examples", "error_curves.py"), "--photons", "20000",
         "--threads", "2", "--out", str(tmp_path)],
        capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 0, proc.stderr
    png = tmp_path / "relerr_skin1_R.png"
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000
    # One line per report row of the reflectance, all eight models present.
    assert "bd+ss" in proc.stdout and "ext@total" in proc.stdout and "ss " in proc.stdout
