"""examples/python/quickstart.py runs as written and draws its figure."""

import os
import subprocess
import sys

from conftest import source


def test_quickstart_runs(workdir):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, source("examples", "python", "quickstart.py"), workdir], env=env,
                       capture_output=True, text=True, timeout=300, cwd=source())
    assert p.returncode == 0, p.stderr
    png = os.path.join(workdir, "quickstart.png")
    assert os.path.getsize(png) > 10000
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert "efficiency" in p.stdout
