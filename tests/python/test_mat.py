# `remora run --mat`: the .mat file beside the CSV, read with scipy.io.loadmat, equals the CSV.
import json

import numpy as np
import scipy.io

from conftest import run_cli
from test_run import read_csv


def test_mat_file_equals_the_csv(tmp_path, remora_exe, scenarios_dir):
    done = run_cli(remora_exe, "run", f"{scenarios_dir}/S1b.yaml", "--seed", "1", "--quiet",
                   "--mat", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    csv = read_csv(tmp_path / "S1b_asmc.csv")
    mat = scipy.io.loadmat(tmp_path / "S1b_asmc.mat", squeeze_me=True, struct_as_record=False)
    run = mat["S1b_asmc"]  # one struct per run, named after it
    for name, column in csv.items():
        np.testing.assert_array_equal(getattr(run, name), column, err_msg=name)
    units = run.units
    assert units.t == "s" and units.x == "m" and units.psi == "rad" and units.u == "m/s"
    assert units.r == "rad/s" and units.tau_s1 == "N" and units.sigma_4 == "rad/s"
    assert set(units._fieldnames) == set(csv)
    assert run.scenario == "S1b" and run.controller == "asmc" and run.vehicle == "micro_auv"
    assert run.seed == 1 and run.completed == 1
    with open(tmp_path / "S1b_asmc.json", encoding="utf-8") as f:
        assert json.loads(run.summary_json) == json.load(f)


def test_seed_beyond_53_bits_is_stored_exactly(tmp_path, remora_exe, scenarios_dir):
    seed = 9007199254740993  # 2**53 + 1: a double would store 2**53
    done = run_cli(remora_exe, "run", f"{scenarios_dir}/S1a.yaml", "--seed", str(seed), "--quiet",
                   "--mat", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    stored = scipy.io.loadmat(tmp_path / "S1a_asmc.mat")["S1a_asmc"]["seed"][0, 0]
    assert stored.dtype == np.uint64 and stored.shape == (1, 1)
    assert int(stored[0, 0]) == seed
    with open(tmp_path / "S1a_asmc.json", encoding="utf-8") as f:
        assert json.load(f)["seed"] == seed


def test_csv_stays_the_default(tmp_path, remora_exe, scenarios_dir):
    done = run_cli(remora_exe, "run", f"{scenarios_dir}/S1a.yaml", "--quiet", "--out",
                   str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["S1a_asmc.csv", "S1a_asmc.json"]


def test_paper_writes_a_mat_file_per_run(tmp_path, remora_exe):
    done = run_cli(remora_exe, "paper", "--out", str(tmp_path), "--quiet", "--draws", "0",
                   "--no-figures", "--mat")
    assert done.returncode == 0, done.stderr
    csvs = sorted(p.stem for p in tmp_path.glob("*.csv"))
    # S1a, S1b, S2, S3 x ASMC, SMC, CTC-PD in the files' reading; S1b, S2, S3 x 3 per_parameter
    assert len(csvs) == 12 + 9
    assert sum(stem.endswith("_per_parameter") for stem in csvs) == 9
    assert sorted(p.stem for p in tmp_path.glob("*.mat")) == csvs
    for stem in csvs:
        run = scipy.io.loadmat(tmp_path / f"{stem}.mat", squeeze_me=True,
                               struct_as_record=False)[stem]
        csv = read_csv(tmp_path / f"{stem}.csv")
        np.testing.assert_array_equal(np.atleast_1d(run.t), csv["t"], err_msg=stem)
        np.testing.assert_array_equal(np.atleast_1d(run.K_1), csv["K_1"], err_msg=stem)
