#!/usr/bin/env python3
"""The measurements page from canned benchmark output (the ctest
measurements_page_from_benchmark_output; no benchmark runs): tests/bench/measurements.py renders
tests/bench/fixtures/measurements/ (Google Benchmark JSON with mean, median, stddev and cv
aggregates, the console's ratio lines, a run's context) into a page whose rows, medians and
verdicts are checked here, and refuses to measure a Debug build."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "measurements.py")
FIXTURE = os.path.join(HERE, "fixtures", "measurements")


class MeasurementsPage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "measurements.md")
        subprocess.run([sys.executable, SCRIPT, "render", "--work", FIXTURE, "--out", cls.out],
                       check=True)
        with open(cls.out, encoding="utf-8") as f:
            cls.page = f.read()
        cls.lines = cls.page.splitlines()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def row(self, start):
        rows = [line for line in self.lines if line.startswith(start)]
        self.assertEqual(len(rows), 1, f"one row starting {start!r}: {rows}")
        return [cell.strip() for cell in rows[0].strip("|").split("|")]

    def test_says_it_is_generated_and_by_what(self):
        self.assertTrue(self.lines[0].startswith("<!-- GENERATED FILE: do not edit by hand."))
        self.assertIn("tests/bench/measurements.py", self.lines[0])
        self.assertIn("--target measurements", self.lines[1])
        self.assertFalse(os.path.exists(self.out + ".tmp"))

    def test_records_the_machine_and_the_run(self):
        self.assertEqual(self.row("| CPU |")[1], "Fixture CPU @ 2.10GHz")
        self.assertEqual(self.row("| load average (1, 5, 15 min) at the start |")[1],
                         "0.50 / 0.40 / 0.30")
        self.assertEqual(self.row("| build |")[1], "Release, GNU 12.2.0")
        self.assertEqual(self.row("| duration |")[1], "123 s of wall time")
        self.assertIn("./build/tests/bench/remora_bench_sympy $R", self.lines)

    def test_a_time_target_missed_takes_the_median_not_the_mean(self):
        cells = self.row("| closed-loop step")
        self.assertEqual(cells[1], "≤ 500 ns")
        self.assertEqual(cells[2:4], ["536 ns", "missed by 1.07×"])  # the mean is 1.6 × that
        self.assertEqual(cells[4:6], ["530 ns", "missed by 1.06×"])  # the CPU time

    def test_a_time_target_met_and_times_converted_to_the_target_unit(self):
        self.assertEqual(self.row("| S3, 60 s at 1 kHz")[2:6], ["38.2 ms", "met", "38.0 ms", "met"])
        # the fixture gives the CSV run in µs; the target is in ms; its CPU time does not apply
        self.assertEqual(self.row("| S3 with the CSV")[2:6], ["50.9 ms", "missed by 1.13×", "—", "—"])

    def test_a_ratio_target_takes_the_smallest_same_run_ratio(self):
        cells = self.row("| `dynamics`: the best SymPy variant")
        self.assertEqual(cells[2:6], ["1.39×", "missed by 1.44×", "1.40×", "missed by 1.43×"])
        self.assertIn("sympy_dynamics_basic / generated_dynamics", cells[6])
        cells = self.row("| `forward_dynamics`: the best SymPy variant")
        self.assertEqual(cells[2:6], ["3.59×", "met", "3.57×", "met"])
        self.assertEqual(self.row("| output ≤ 10 % of the run")[3], "missed by 1.21×")

    def test_a_counter_target_and_a_scaling_target(self):
        self.assertEqual(self.row("| campaign: S3 runs per CPU-second")[2:4],
                         ["62.7 runs/CPU-s", "missed by 1.59×"])
        self.assertEqual(self.row("| campaign: scaling")[2:4], ["1.94×", "met"])
        # a time target of a multiple of a benchmark: the whole campaign from its twentieth
        cells = self.row("| campaign: the 1000-draw S3 campaign")
        self.assertEqual(cells[2:4], ["24.6 s", "missed by 1.23×"])
        self.assertIn("`s3_campaign_2_threads`, median × 20", cells[6])

    def test_a_program_that_did_not_run_is_not_measured(self):
        self.assertEqual(self.row("| `remora-gen` on the seed vehicle")[3], "not measured")
        self.assertIn("## remora_bench\n\nWhat it measures:", self.page)

    def test_the_tables_of_a_program(self):
        # names without Google Benchmark's option suffixes (/iterations:1/real_time)
        cells = self.row("| `s3_campaign_2_threads` |")
        self.assertEqual(cells[1:4], ["1.23 s", "2.40 s", "2.1 %"])
        self.assertIn("`runs_per_cpu_s` 62.0", cells[4])
        self.assertEqual(self.row("| `sympy_dynamics_basic` / `generated_dynamics` |")[1:],
                         ["1.39", "1.40"])

    def test_refuses_to_measure_a_debug_build(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "page.md")
            r = subprocess.run([sys.executable, SCRIPT, "run", "--bench-dir", tmp, "--source-dir",
                                tmp, "--work", os.path.join(tmp, "w"), "--out", out,
                                "--build-type", "Debug"], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("unoptimized build", r.stderr)
            self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
