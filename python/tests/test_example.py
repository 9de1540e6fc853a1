"""The example script runs as written, with the plotting turned off."""
import os
import subprocess
import sys

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "examples", "glare_image.py")


def test_example_script_runs_without_plotting():
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, EXAMPLE, "--no-plot"], capture_output=True, text=True,
                       env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].startswith("x = 9944.451")
    # the paper's Fig. 10d: p = 0 near w = 0.45 and the two p = 3 points near 0.9 and 0.99
    assert any(l.split()[0] == "0.44675" and l.endswith("p = 0") for l in lines[2:]), p.stdout
    assert sum(l.endswith("p = 3") for l in lines[2:]) == 2, p.stdout
