# remora.run against `remora run` (the CLI's CSV and JSON) for the same scenario and seed, with
# a file and with a dict; bad scenarios raise ValueError naming the field.
import json
import os

import numpy as np
import pytest

import remora
from conftest import run_cli


def read_csv(path):
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: values[:, i] for i, name in enumerate(header)}


def comparable(summary):
    # Where the files went differs; everything else is the run's.
    return {k: v for k, v in summary.items() if k not in ("csv",)}


def test_run_equals_the_cli(tmp_path, remora_exe, scenarios_dir):
    scenario = os.path.join(scenarios_dir, "S2.yaml")
    done = run_cli(remora_exe, "run", scenario, "--controller", "smc", "--seed", "5", "--quiet",
                   "--out", str(tmp_path))
    assert done.returncode in (0, 3), done.stderr
    cli = read_csv(tmp_path / "S2_smc.csv")
    with open(tmp_path / "S2_smc.json", encoding="utf-8") as f:
        cli_summary = json.load(f)
    series, summary = remora.run(scenario, controller="smc", seed=5)
    assert list(series) == list(cli)
    for name, column in cli.items():
        assert series[name].dtype == np.float64
        np.testing.assert_array_equal(series[name], column, err_msg=name)
    assert comparable(summary) == comparable(cli_summary)
    assert summary["seed"] == 5 and summary["controller"] == "smc"


def test_a_reading_override_equals_the_cli_flag(tmp_path, remora_exe):
    # The built-in S1b by name, its reading replaced as `remora run --uncertainty` does: the
    # file's sign goes with its mode.
    done = run_cli(remora_exe, "run", "S1b", "--uncertainty", "per_parameter", "--seed", "1",
                   "--quiet", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert "scenario S1b: the built-in" in done.stdout
    with open(tmp_path / "S1b_asmc.json", encoding="utf-8") as f:
        cli_summary = json.load(f)
    assert cli_summary["parameter_draw"]["mode"] == "per_parameter"
    series, summary = remora.run("S1b", seed=1, uncertainty={"mode": "per_parameter"})
    assert summary["scenario_file"] == cli_summary["scenario_file"] + " (with overrides)"
    assert {k: v for k, v in comparable(summary).items() if k != "scenario_file"} == \
        {k: v for k, v in comparable(cli_summary).items() if k != "scenario_file"}
    np.testing.assert_array_equal(series["t"], read_csv(tmp_path / "S1b_asmc.csv")["t"])


def test_run_a_dict_and_overrides(tmp_path, remora_exe, scenarios_dir):
    # The same short scenario as a dict, and as a file on the CLI.
    scenario = {
        "schema": "remora-scenario/1", "name": "quick", "vehicle": "micro_auv",
        "duration": 0.5, "step": 0.001, "sample_period": 0.01, "seed": 11,
        "controller": {"kind": "asmc"}, "current": {"enabled": False},
        "uncertainty": {"enabled": False}, "command": {"velocity": [0.5, 0, 0, 0, 0, 0]},
    }
    path = tmp_path / "quick.json"  # JSON is YAML
    path.write_text(json.dumps(scenario))
    done = run_cli(remora_exe, "run", str(path), "--quiet", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    cli = read_csv(tmp_path / "quick_asmc.csv")
    series, summary = remora.run(scenario)
    for name, column in cli.items():
        np.testing.assert_array_equal(series[name], column, err_msg=name)
    assert len(series["t"]) == 50 and summary["completed"] is True
    # Overrides: top-level fields replaced, mappings merged; on a file and on a built-in name.
    longer, s = remora.run(scenario, duration=1.0,
                           command={"velocity": np.array([0.2, 0, 0, 0, 0, 0])})
    assert len(longer["t"]) == 100 and s["duration"] == 1.0
    s1a, s = remora.run("S1a", duration=0.2)
    assert len(s1a["t"]) == 20 and s["scenario"] == "S1a"
    _, s = remora.run(str(path), out_dir=tmp_path / "kept", mat=True)
    assert (tmp_path / "kept" / "quick_asmc.csv").is_file()
    assert (tmp_path / "kept" / "quick_asmc.mat").is_file()


BAD = [
    ("duration", lambda: remora.run("S1a", duration=-1)),
    ("duration", lambda: remora.run("S1a", duration="long")),
    ("controller", lambda: remora.run("S1a", controller="lqr")),
    ("controller", lambda: remora.run("S1a", controller=3)),
    ("seed", lambda: remora.run("S1a", seed=-2)),
    ("seed", lambda: remora.run("S1a", seed=1.5)),
    ("seed", lambda: remora.run("S1a", seed=2**64)),
    ("schema", lambda: remora.run({"name": "x"})),
    ("nonsense", lambda: remora.run("S1a", nonsense=1)),
    ("vehicle", lambda: remora.run("S1a", vehicle="submarine")),
    ("scenario", lambda: remora.run("no_such_scenario")),
    ("scenario", lambda: remora.run("/no/such/file.yaml")),
    ("scenario", lambda: remora.run(42)),
    ("scenario", lambda: remora.run({"name": float("nan")})),
]


@pytest.mark.parametrize("field,call", BAD, ids=[f"{i}-{f}" for i, (f, _) in enumerate(BAD)])
def test_bad_scenarios_raise_value_error(field, call):
    with pytest.raises(ValueError, match=field):
        call()


def test_campaign_equals_the_cli(tmp_path, remora_exe, scenarios_dir):
    scenario = os.path.join(scenarios_dir, "S1b.yaml")
    done = run_cli(remora_exe, "campaign", scenario, "--runs", "4", "--controllers", "asmc,pd",
                   "--seed", "9", "--quiet", "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    rows, summary = remora.campaign(scenario, runs=4, controllers="asmc,pd", seed=9,
                                    out_dir=tmp_path / "py")
    with open(tmp_path / "cli" / "runs.csv", encoding="utf-8") as a, \
            open(tmp_path / "py" / "runs.csv", encoding="utf-8") as b:
        assert a.read() == b.read()
    with open(tmp_path / "cli" / "summary.json", encoding="utf-8") as f:
        assert json.load(f) == summary
    assert len(rows["run"]) == 8 and rows["run"].dtype == np.float64
    assert set(rows["controller"]) == {"asmc", "pd"}
    assert set(rows["outcome"]) <= {"completed", "diverged", "singular", "too_stiff"}
    with pytest.raises(ValueError, match="runs"):
        remora.campaign(scenario, runs=0)
    with pytest.raises(ValueError, match="uncertainty"):
        remora.campaign(scenario, runs=1, uncertainty="sometimes")


def test_campaign_with_and_without_simd_lanes_and_the_cli_give_the_same_rows(
        tmp_path, remora_exe, scenarios_dir):
    scenario = os.path.join(scenarios_dir, "S3.yaml")
    done = run_cli(remora_exe, "campaign", scenario, "--runs", "5", "--simd", "off",
                   "--uncertainty", "per_parameter", "--quiet", "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    for simd in (True, False):
        remora.campaign(scenario, runs=5, uncertainty="per_parameter", simd=simd,
                        out_dir=tmp_path / str(simd))
        with open(tmp_path / "cli" / "runs.csv", encoding="utf-8") as a, \
                open(tmp_path / str(simd) / "runs.csv", encoding="utf-8") as b:
            assert a.read() == b.read()
    with pytest.raises(ValueError, match="simd"):
        remora.campaign(scenario, runs=1, simd="on")
    bad = run_cli(remora_exe, "campaign", scenario, "--runs", "1", "--simd", "sometimes",
                  "--quiet", "--out", str(tmp_path / "bad"))
    assert bad.returncode != 0 and "--simd" in bad.stderr


def test_integers_have_the_cli_bounds_and_seeds_all_64_bits(tmp_path, remora_exe, scenarios_dir):
    scenario = os.path.join(scenarios_dir, "S1b.yaml")
    for bad in ({"runs": 10**8 + 1}, {"jobs": 2**40}, {"jobs": -1}, {"seed": 2**64},
                {"seed": -1}, {"shard": (1, 2**32 + 1)}, {"shard": (2**32 + 1, 4)},
                {"shard": (0, 4)}, {"shard": (5, 4)}):
        name = next(iter(bad))
        with pytest.raises(ValueError, match=name):
            remora.campaign(scenario, **{"runs": 1, **bad})
    # The CLI's parser and bounds, so the CLI's words after the option's name.
    cli = run_cli(remora_exe, "campaign", scenario, "--runs", "0", "--out",
                  str(tmp_path / "refused"))
    assert cli.returncode == 2
    with pytest.raises(ValueError) as e:
        remora.campaign(scenario, runs=0)
    assert str(e.value) == "runs: must be an integer in [1, 100000000], got '0'"
    assert "--" + str(e.value) in cli.stderr
    with pytest.raises(ValueError, match=r"jobs: must be an integer in \[0, 1024\]"):
        remora.campaign(scenario, runs=1, jobs=2**40)  # 0: every core, as the CLI's default
    # A seed above 2**63 runs, as `remora run --seed` does, with the same numbers.
    seed = 2**63 + 5
    series, summary = remora.run("S1a", seed=seed, out_dir=tmp_path / "py")
    assert summary["seed"] == seed
    done = run_cli(remora_exe, "run", "S1a", "--seed", str(seed), "--quiet", "--out",
                   str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    with open(tmp_path / "cli" / "S1a_asmc.json", encoding="utf-8") as f:
        assert comparable(json.load(f)) == comparable(summary)
    remora.campaign(scenario, runs=1, controllers="asmc", seed=2**64 - 1,
                    out_dir=tmp_path / "campaign")
    with open(tmp_path / "campaign" / "campaign.json", encoding="utf-8") as f:
        assert json.load(f)["seed"] == 2**64 - 1


def test_version_names_each_model_and_the_hash_of_its_vehicle_file(remora_exe):
    import hashlib
    from conftest import SOURCE
    done = run_cli(remora_exe, "--version")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("remora ") and len(lines[0].split()) == 2, lines
    for vehicle in ("micro_auv", "bluerov2_heavy"):
        with open(os.path.join(SOURCE, "generator", "vehicles", vehicle + ".yaml"), "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()
        assert any(l.startswith(vehicle + ": ") and l.endswith(" sha256 " + digest)
                   for l in lines), (vehicle, lines)


def test_built_in_scenario_names_and_a_missing_file(tmp_path, remora_exe):
    # `remora run S3.yaml` from a folder without such a file: the built-in S3, said so.
    done = run_cli(remora_exe, "run", "S1a.yaml", "--quiet", "--out", str(tmp_path / "a"))
    assert done.returncode == 0, done.stderr
    assert "scenario S1a.yaml: the built-in " in done.stdout
    assert (tmp_path / "a" / "S1a_asmc.json").is_file()
    # An unknown name lists the built-in ones; a missing path is named without a line.
    done = run_cli(remora_exe, "run", "S9", "--out", str(tmp_path / "b"))
    assert done.returncode == 2
    assert "S9: no such file, and no built-in scenario of that name (built in: S1a, S1b, S2, " \
        "S3" in done.stderr, done.stderr
    missing = str(tmp_path / "no_such.yaml")
    done = run_cli(remora_exe, "campaign", missing, "--runs", "1", "--out", str(tmp_path / "c"))
    assert done.returncode == 2
    assert f"{missing}: cannot open the file" in done.stderr, done.stderr
    assert ":0" not in done.stderr
    # --sign needs the uniform reading.
    done = run_cli(remora_exe, "run", "S1b", "--uncertainty", "per_parameter", "--sign", "1",
                   "--out", str(tmp_path / "d"))
    assert done.returncode == 2 and "--sign applies only to the uniform reading" in done.stderr


def test_scenario_files_are_read_with_the_cli_checks(tmp_path, remora_exe):
    """run() and campaign() read a scenario file through the CLI's reader: a file over the size
    limit, a device, a folder and a document that is not a map are refused with the CLI's own
    message, with or without overrides, before anything runs."""
    big = tmp_path / "big.yaml"
    big.write_text("# padding\n" * 210000)  # 2.1 MB, over the 1 MiB limit
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    not_a_map = tmp_path / "list.yaml"
    not_a_map.write_text("- 1\n- 2\n")
    second = tmp_path / "two.yaml"
    second.write_text(open(remora.scenario_path("S1a")).read() + "---\nname: other\n")
    cases = [(big, "more than the limit of 1048576"), ("/dev/zero", "it is not a regular file"),
             (folder, "it is a directory"), (not_a_map, ""), (second, "expected one YAML document")]
    for path, message in cases:
        cli = run_cli(remora_exe, "run", str(path), "--out", str(tmp_path / "cli"))
        assert cli.returncode == 2, (path, cli.stderr)
        expected = cli.stderr.strip().removeprefix("remora: error: ")
        assert message in expected, (path, expected)
        for call in (lambda: remora.run(str(path)), lambda: remora.run(str(path), duration=1),
                     lambda: remora.campaign(str(path), runs=1)):
            with pytest.raises(ValueError) as e:
                call()
            assert str(e.value) == expected, (path, str(e.value), expected)
    assert not (tmp_path / "cli").exists() or not any((tmp_path / "cli").iterdir())


def test_run_and_campaign_take_the_folder_lock(tmp_path):
    """A folder another remora process holds (here: this test, holding its lock file as a
    remora process does) is refused by run() and campaign(), and its files are left alone."""
    import fcntl
    folder = tmp_path / "held"
    folder.mkdir()
    (folder / "S1a_asmc.csv").write_text("kept\n")
    with open(folder / ".remora.lock", "w") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(RuntimeError, match="is in use by another remora process"):
            remora.run("S1a", duration=0.2, out_dir=folder)
        with pytest.raises(RuntimeError, match="is in use by another remora process"):
            remora.campaign("S1b", runs=1, out_dir=folder)
    assert (folder / "S1a_asmc.csv").read_text() == "kept\n"
    _, summary = remora.run("S1a", duration=0.2, out_dir=folder)  # released: it runs
    assert summary["completed"]
