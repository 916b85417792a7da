# examples/python/paper_s1a.py writes its PNG.
import os
import subprocess
import sys

from conftest import SOURCE


def test_paper_s1a_example_writes_a_png(tmp_path):
    out = tmp_path / "s1a.png"
    script = os.path.join(SOURCE, "examples", "python", "paper_s1a.py")
    done = subprocess.run([sys.executable, script, "--out", str(out)], capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 10_000
