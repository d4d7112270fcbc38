"""The single-car example runs."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_example_runs(tmp_path):
    out = tmp_path / "ex"
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""), MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "source_single_car.py"), str(out)],
                       capture_output=True, text=True, timeout=600, cwd=tmp_path, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "wheelset 4" in p.stdout
    assert (out / "source_result.npz").is_file() and (out / "force_spectra.png").is_file()
    assert (out / "exudyn_solution.sol").is_file()
