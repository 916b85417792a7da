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


def test_damping_feedforward_study_prints_both_tables(tmp_path):
    """The study docs/campaign.md quotes, on one draw: a completion cell per scenario, controller
    and form, and the nominal plant's int|sigma| dt with the paper's law (nominal) as the
    reference of each ratio."""
    script = os.path.join(SOURCE, "examples", "python", "damping_feedforward_study.py")
    done = subprocess.run([sys.executable, script, "--draws", "1", "--jobs", "1"],
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    rows = [line.split("|")[1:-1] for line in done.stdout.splitlines()
            if line.startswith("| S")]
    completion, nominal = rows[:9], rows[9:]
    assert len(completion) == 9 and len(nominal) == 9, done.stdout
    for cells in completion:
        assert all(c.strip() in ("0.0 %", "100.0 %") for c in cells[2:]), cells
    for cells in nominal:
        paper = float(cells[2])
        for cell in cells[3:]:
            value, ratio = cell.split()
            assert abs(float(value) / paper - float(ratio.strip("()"))) < 0.01, cells


def test_damping_feedforward_study_writes_its_page(tmp_path):
    """--out writes docs/damping-feedforward.md's page: the generated banner, the command that
    writes it again, both tables and the runs each form completed, which add up to the table's
    draws (one draw: 9 runs per form); no temporary file is left beside it."""
    out = tmp_path / "damping-feedforward.md"
    script = os.path.join(SOURCE, "examples", "python", "damping_feedforward_study.py")
    done = subprocess.run([sys.executable, script, "--draws", "1", "--jobs", "1", "--out",
                           str(out)], capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""
    text = out.read_text(encoding="utf-8")
    assert text.startswith("<!-- GENERATED FILE: do not edit by hand.")
    assert "damping_feedforward_study.py --draws 1 --seed 2019 --out" in text
    assert sum(1 for line in text.splitlines() if line.startswith("| S")) == 18
    forms = [line.split("|")[1:-1] for line in text.splitlines()
             if line.startswith("| ") and line.split("|")[1].strip() in (
                 "nominal", "guaranteed", "passive", "reference", "saturated")]
    assert len(forms) == 5, text
    for cells in forms:
        completed, runs, lost = (int(c) for c in cells[1:])
        assert runs == 9 and completed + lost == runs, cells
    assert sorted(p.name for p in tmp_path.iterdir()) == ["damping-feedforward.md"]
