"""The examples a newcomer copies (examples/): run as they are and checked against Table 4."""

import os
import pathlib
import re
import subprocess
import sys

import pytest

import loop

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMPY_EXAMPLE = ROOT / "examples" / "fmpy_closed_loop.py"


def test_fmpy_closed_loop_example_prints_table4_igwo_row(plant_fmu, controller_fmu, tmp_path):
    """examples/fmpy_closed_loop.py, run as a user runs it, prints the IGWO row of Table 4, and the
    same loop as the project's own fmpy master (tests/python/loop.py) measured at the samples;
    it leaves nothing in the temporary folder (the two unpacked FMUs were 3 MB a run)."""
    fmu_dir = pathlib.Path(plant_fmu).parent
    assert pathlib.Path(controller_fmu).parent == fmu_dir
    own_tmp = tmp_path / "tmp"
    own_tmp.mkdir()
    run = subprocess.run([sys.executable, str(FMPY_EXAMPLE), str(fmu_dir)], capture_output=True, text=True,
                         timeout=600, env={**os.environ, "TMPDIR": str(own_tmp)})
    assert run.returncode == 0, run.stderr
    assert list(own_tmp.iterdir()) == [], "the example left these in the temporary folder"
    printed = re.fullmatch(
        r"tr = (\S+) s, Mp = (\S+) %, ts = (\S+) s, rotor_y\(5 s\) = (\S+) um\n", run.stdout)
    assert printed, f"unexpected output: {run.stdout!r}"
    tr, mp, ts, y_end = map(float, printed.groups())
    # The README quotes the line: it must be what the example prints today.
    assert f"prints `{run.stdout.strip()}`" in (ROOT / "README.md").read_text()

    # Table 4, IGWO row: the acceptance figures of docs/REFERENCE.md section 1, with the
    # tolerances of test_fmus.py (the paper's figures are 0.32 s, 3.8 %, 0.87 s).
    name, kp, ki, kd, _, _, _, ref_tr, ref_mp, ref_ts = loop.TABLE4[3]
    assert name == "IGWO-PID"
    assert tr == pytest.approx(ref_tr, rel=0.02)
    assert ts == pytest.approx(ref_ts, rel=0.02)
    assert mp == pytest.approx(ref_mp, abs=0.3)
    assert y_end == pytest.approx(loop.SETPOINT, abs=0.02 * loop.SETPOINT)

    # The project's master gives the same trajectory; the example measures at the samples
    # (1e-4 s), loop.metrics interpolates between them.
    t, y, _ = loop.fmpy_closed_loop(plant_fmu, controller_fmu, kp, ki, kd)
    master_tr, master_mp, master_ts, _ = loop.metrics(t, y, loop.SETPOINT)
    assert tr == pytest.approx(master_tr, abs=2 * loop.STEP)
    assert ts == pytest.approx(master_ts, abs=2 * loop.STEP)
    assert mp == pytest.approx(master_mp, abs=0.005)
    assert y_end == pytest.approx(y[-1], abs=1e-4)
