"""scripts/speed_table.py without MCML or Blender (ctest speed_table_fast): the table written
between its markers from canned rows, bad input (exit 2, one line, nothing written), MCML's
output read back, and a --quick run of the two MCML rows against a fake MCML that writes .mco
files with a RAT section (the real sssval on the other side; skipped without SSSVAL_BUILD).

ctest runs it with SSSVAL_BUILD=build (tests/CMakeLists.txt).
"""
import json
import os
import stat
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "scripts", "speed_table.py")
BUILD = os.environ.get("SSSVAL_BUILD", os.path.join(REPO, "build"))
sys.path.insert(0, os.path.join(REPO, "scripts"))
import speed_table  # noqa: E402

DOC = """# Speed

Text before.

<!-- speed-table:begin -->
old table
<!-- speed-table:end -->

Text after.
"""

# A fake MCML: reads the .mci's runs (MCML's template: comments after '#', blank lines skipped)
# and writes each run's .mco with a RAT section, Rd differing between runs.
FAKE_MCML = r"""#!%s
import sys
lines = [l.split("#")[0].strip() for l in open(sys.argv[1])]
lines = [l for l in lines if l]
runs, at = int(lines[1]), 2
for k in range(runs):
    name, layers = lines[at].split()[0], int(lines[at + 4])
    with open(name, "w") as f:
        f.write("A1\n\nRAT #Reflectance, absorption, transmission.\n0.02 #Rsp\n%%.6f #Rd\n"
                "0.3 #A\n0.001 #Tt\n" %% (0.6 + 0.001 * k))
    at += 7 + layers
""" % sys.executable

# The same, instrumented as docs/guide/speed.md#mcmls-per-photon-variance describes: one moment
# line per run on stderr, as if every photon escaped with weight 1 or 0 (probability 0.6), so
# the per-photon variance is 0.24 N / (N - 1) and the fourth central moment 0.0672.
FAKE_MCML_MOMENTS = FAKE_MCML + r"""
at = 2
for k in range(runs):
    n, layers = int(lines[at + 1]), int(lines[at + 4])
    sys.stderr.write("MOMENTS photons=%d rd_s1=%r rd_s2=%r rd_s3=%r rd_s4=%r\n" %
                     ((n,) + (0.6 * n,) * 4))
    at += 7 + layers
"""


def row(**kw):
    base = {"when": "2026-12-24 15:00 UTC", "nproc": 2, "cpu": "AMD EPYC", "rounds": 3,
            "quick": False, "git": "abc", "load_before": [1.0, 1.0, 1.0],
            "load_after": [1.5, 1.2, 1.1]}
    base.update(kw)
    return base


def canned():
    return {"rows": {
        "rendering": row(sssval="1.3 M photons/CPU s", peer="120 k photons/CPU s",
                         figure="10.8× photons per CPU s", goal_text="≥ 20×", met=False),
        "skin": row(sssval="110 k photons/CPU s", peer="30 k photons/CPU s",
                    figure="3.7× photons per CPU s", goal_text="≥ 20× MCML", met=False),
        "diffusion": row(sssval="map + tables", peer="—", figure="0.34 s CPU",
                         goal_text="≤ 1 s", met=True),
        "cycles-grey": row(skipped="blender not on PATH"),
    }}


def run(*args, env=None):
    return subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True,
                          text=True, env=env)


def one_line_error(proc):
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    return lines[0]


@pytest.fixture
def files(tmp_path):
    doc, data = tmp_path / "speed.md", tmp_path / "speed_table.json"
    doc.write_text(DOC)
    data.write_text(json.dumps(canned()))
    return doc, data


def test_table_only_rewrites_between_the_markers(files):
    doc, data = files
    proc = run("--table-only", "--doc", doc, "--json", data)
    assert proc.returncode == 0, proc.stderr
    text = doc.read_text()
    assert text.startswith("# Speed\n\nText before.\n\n<!-- speed-table:begin -->\n")
    assert text.endswith("<!-- speed-table:end -->\n\nText after.\n")
    assert "old table" not in text
    assert "[`speed_table.json`](speed_table.json)" in text
    table = [line for line in text.splitlines() if line.startswith("| ")]
    # Header, then the rows in the script's order: rendering, skin, cycles-grey, diffusion.
    assert len(table) == 5
    assert table[1].startswith("| 1 | rendering case")
    # A goal the same kernel misses with its largest part free names that bound.
    assert "| no, nor with free random numbers ([bound](#photons-in-simd-lanes)) |" in table[1]
    assert "([where the time goes](#photons-in-simd-lanes))" in table[1]
    # A goal shown out of reach on this machine says so and links the argument.
    assert table[2].startswith("| 1 | 7-layer skin") and ("| no: cannot be met on this machine "
                                                          "([why](#where-sssvals-time-goes-and-what"
                                                          "-20-would-need)) |") in table[2]
    assert "10.8× photons per CPU s (3 rounds)" in table[1]
    assert "1.00 → 1.50" in table[1] and "2 × AMD EPYC" in table[1]
    assert table[3].startswith("| 2 |") and "not measured: blender not on PATH" in table[3]
    assert table[4].startswith("| 5 |") and "| **yes** |" in table[4]
    # Running it again changes nothing.
    run("--table-only", "--doc", doc, "--json", data)
    assert doc.read_text() == text


@pytest.mark.parametrize("doc_text, what", [
    ("# Speed\n", "needs exactly one line '<!-- speed-table:begin -->' (found 0)"),
    (DOC + "<!-- speed-table:end -->\n", "needs exactly one line '<!-- speed-table:end -->'"),
    ("<!-- speed-table:end -->\n<!-- speed-table:begin -->\n", "comes before"),
])
def test_bad_markers_exit_2_and_write_nothing(files, doc_text, what):
    doc, data = files
    doc.write_text(doc_text)
    before = data.read_text()
    message = one_line_error(run("--table-only", "--doc", doc, "--json", data))
    assert str(doc) in message and what in message
    assert doc.read_text() == doc_text and data.read_text() == before


def test_bad_json_names_its_line(files):
    doc, data = files
    data.write_text('{"rows": {\n  "mesh": ,\n}}\n')
    message = one_line_error(run("--table-only", "--doc", doc, "--json", data))
    assert "%s line 2: not JSON" % data in message
    assert doc.read_text() == DOC


@pytest.mark.parametrize("args, env, what", [
    (["--only", "rendering,gpu"], {}, "--only gpu: unknown row"),
    (["--rounds", "0"], {}, "--rounds 0: needs >= 1"),
    (["--rounds", "two"], {}, "--rounds: invalid int value"),
    (["--build", "/nonexistent"], {}, "--build /nonexistent: no executable"),
    ([], {"SSSVAL_MCML": "/nonexistent/mcml"}, "SSSVAL_MCML=/nonexistent/mcml: not an executable"),
])
def test_bad_options_exit_2_before_measuring(files, tmp_path, args, env, what):
    doc, data = files
    build = tmp_path / "build"
    build.mkdir()
    cli = build / "sssval"
    cli.write_text("#!/bin/sh\nexit 3\n")  # never run: every check comes first
    cli.chmod(0o755)
    before = data.read_text()
    proc = run("--build", build, "--doc", doc, "--json", data, *args,
               env=dict(os.environ, **env))
    assert what in one_line_error(proc)
    assert doc.read_text() == DOC and data.read_text() == before


def test_read_rat(tmp_path):
    mco = tmp_path / "a.mco"
    mco.write_text("A1\n# User time: 1 sec\nRAT #x\n0.0438845 #Rsp\n0.562335 #Rd\n"
                   "0.390493 #A\n0.00328755 #Tt\n\nA_l\n")
    assert speed_table.read_rat(str(mco)) == {"Rsp": 0.0438845, "Rd": 0.562335, "A": 0.390493,
                                              "Tt": 0.00328755}
    mco.write_text("A1\nRAT\n0.04\n0.5\n")
    with pytest.raises(speed_table.RowFailed, match="line 2: RAT needs four numbers"):
        speed_table.read_rat(str(mco))
    mco.write_text("A1\n")
    with pytest.raises(speed_table.RowFailed, match="no RAT section"):
        speed_table.read_rat(str(mco))


def test_mci_text_has_one_block_per_run():
    text = speed_table.mci_text([("a.mco", 10, 0.01, 0.001, 1, 2000, 1),
                                 ("b.mco", 20, 0.01, 0.001, 1, 2000, 1)],
                                [speed_table.RENDERING_LAYER], 1.0, 1.0)
    lines = [l.split("#")[0].strip() for l in text.splitlines()]
    lines = [l for l in lines if l]
    assert lines[:2] == ["1.0", "2"]
    assert lines[2].split() == ["a.mco", "A"] and lines[3] == "10"
    assert lines[6] == "1" and lines[8].split() == ["1.3", "0.1", "9.9", "0.0", "10000.0"]
    assert lines[10].split() == ["b.mco", "A"] and lines[11] == "20"


def test_read_moments_and_their_pooled_variance():
    text = ("progress line\nMOMENTS photons=10 rd_s1=6 rd_s2=6 rd_s3=6 rd_s4=6\n"
            "MOMENTS photons=30 rd_s1=18 rd_s2=18 rd_s3=18 rd_s4=18\n")
    moments = speed_table.read_moments(text)
    assert [m["photons"] for m in moments] == [10, 30]
    var, se, n = speed_table.pooled_variance(moments)
    # 40 photons, 24 of weight 1: the unbiased sample variance and sqrt((c4 - var^2) / n)
    assert n == 40 and var == pytest.approx(0.24 * 40 / 39, rel=1e-12)
    assert se == pytest.approx(((0.0672 - var * var) / 40) ** 0.5, rel=1e-12)
    assert speed_table.read_moments("no moments here\n") == []
    with pytest.raises(speed_table.RowFailed, match="moment line needs photons=, rd_s1="):
        speed_table.read_moments("MOMENTS photons=10 rd_s1=6 rd_s2=x\n")


def fake_mcml(tmp_path, body=FAKE_MCML):
    path = tmp_path / "mcml"
    path.write_text(body)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


needs_build = pytest.mark.skipif(not os.access(os.path.join(BUILD, "sssval"), os.X_OK),
                                 reason="no built sssval (SSSVAL_BUILD)")


@needs_build
def test_quick_mcml_rows_against_a_fake_peer(files, tmp_path):
    doc, data = files
    env = dict(os.environ, SSSVAL_MCML=str(fake_mcml(tmp_path)))
    proc = run("--quick", "--only", "rendering,skin", "--build", BUILD, "--doc", doc, "--json",
               data, env=env)
    assert proc.returncode == 0, proc.stderr
    result = json.loads(data.read_text())
    rendering, skin = result["rows"]["rendering"], result["rows"]["skin"]
    # The rows measured replace theirs; the others are kept.
    assert result["rows"]["diffusion"] == canned()["rows"]["diffusion"]
    assert rendering["quick"] and rendering["rounds"] == 1
    sides = [r["side"] for r in rendering["runs"]]
    assert sorted(sides) == ["mcml", "sssval"]
    mcml = next(r for r in rendering["runs"] if r["side"] == "mcml")
    assert mcml["sub_runs"] == 8 and len(set(mcml["Rd_sub_runs"])) == 8
    ours = next(r for r in rendering["runs"] if r["side"] == "sssval")
    assert 0.6 < ours["Rd"] < 0.7 and 0.1 < ours["var_rd_per_photon"] < 0.15
    assert rendering["met"] is False and "photons per CPU s at" in rendering["figure"]
    # The skin file as sssval read it: its .mco has the 7-layer totals.
    ours = next(r for r in skin["runs"] if r["side"] == "sssval")
    assert 0.5 < ours["Rd"] < 0.65 and ours["Rsp"] == pytest.approx(0.0438845, abs=1e-6)
    text = doc.read_text()
    assert "(quick)" in text and "Text after." in text


@needs_build
def test_quick_mcml_rows_use_mcmls_moments(files, tmp_path):
    doc, data = files
    env = dict(os.environ, SSSVAL_MCML=str(fake_mcml(tmp_path, FAKE_MCML_MOMENTS)))
    proc = run("--quick", "--only", "rendering,skin", "--build", BUILD, "--doc", doc, "--json",
               data, env=env)
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(data.read_text())["rows"]
    skin = rows["skin"]
    n = next(r for r in skin["runs"] if r["side"] == "mcml")["photons"]
    assert "per-photon var(Rd) %.4f ± " % (0.24 * n / (n - 1)) in skin["peer"]
    rendering = rows["rendering"]
    mcml = next(r for r in rendering["runs"] if r["side"] == "mcml")
    assert len(mcml["rd_moments"]) == 8
    n = mcml["photons"]
    assert "per-photon var(Rd) %.4f ± " % (0.24 * n / (n - 1)) in rendering["peer"]
    assert "per-photon moments" in rendering["peer"] and "sub-runs" not in rendering["peer"]
    ours = next(r for r in rendering["runs"] if r["side"] == "sssval")
    assert "at %.2f× MCML's variance" % (ours["var_rd_per_photon"] / (0.24 * n / (n - 1))) \
        in rendering["figure"]


@needs_build
def test_without_mcml_and_with_a_failing_peer(files, tmp_path):
    doc, data = files
    env = {k: v for k, v in os.environ.items() if k != "SSSVAL_MCML"}
    proc = run("--quick", "--only", "skin", "--build", BUILD, "--doc", doc, "--json", data,
               env=env)
    assert proc.returncode == 0, proc.stderr
    skin = json.loads(data.read_text())["rows"]["skin"]
    assert skin["peer"] == "MCML not given (SSSVAL_MCML unset)" and skin["met"] is None
    assert [r["side"] for r in skin["runs"]] == ["sssval"]
    # A peer that fails: the row is not measured, the others are still written, exit 1.
    env["SSSVAL_MCML"] = str(fake_mcml(tmp_path, "#!/bin/sh\necho broken >&2\nexit 4\n"))
    proc = run("--quick", "--only", "skin", "--build", BUILD, "--doc", doc, "--json", data,
               env=env)
    assert proc.returncode == 1
    skin = json.loads(data.read_text())["rows"]["skin"]
    assert "exited 4: broken" in skin["skipped"]
    assert "not measured: failed:" in doc.read_text() and "| 5 |" in doc.read_text()


def test_cycles_repetition_line():
    line = ("rep 0: 1788 object pixels; sssval 13.623 s for 1024 spp, var/sample [18.3856  5.8812"
            "  1.003 ]; eff [ 4.0885 12.7813 74.9444]; Cycles 6.145 s for 256 spp, var/sample "
            "[1.2e-01 4.318   0.7207], eff [ 3.2387  9.6479 57.8041]")
    found = [m.groups() for m in speed_table.CYCLES_SIDE.finditer(line)]
    assert found == [("13.623", "1024", "18.3856  5.8812  1.003 "),
                     ("6.145", "256", "1.2e-01 4.318   0.7207")]


def test_rewritten_files_keep_their_mode(files):
    doc, data = files
    doc.chmod(0o644)
    data.chmod(0o640)
    assert run("--table-only", "--doc", doc, "--json", data).returncode == 0
    assert stat.S_IMODE(doc.stat().st_mode) == 0o644
    assert stat.S_IMODE(data.stat().st_mode) == 0o640
