"""The benchmarks' shared timing (benchmarks/rounds.py) and a smoke run of one script."""

import subprocess
import sys
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCHMARKS))

from rounds import interleave, interleave_steps  # noqa: E402


def test_sides_are_stepped_in_turn_until_both_are_done():
    order = []

    def side(name, steps):
        def generations():
            for k in range(steps):
                order.append(f"{name}{k}")
                yield
        return generations

    timings = interleave_steps(side("a", 3), side("b", 2), rounds=2)
    assert order == ["a0", "b0", "a1", "b1", "a2"] * 2
    assert len(timings.baseline) == len(timings.candidate) == 2
    assert all(seconds > 0 for seconds in timings.baseline + timings.candidate)


def test_whole_sides_alternate_round_by_round():
    order = []
    timings = interleave(lambda: order.append("a"), lambda: order.append("b"), rounds=3)
    assert order == ["a", "b"] * 3
    assert len(timings.ratios) == 3


def test_the_ga_benchmark_runs_and_prints_its_verdict():
    done = subprocess.run([sys.executable, str(BENCHMARKS / "ga_speed.py"), "--quick", "--frames", "600"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "of 2 rounds" in done.stdout
    assert "speed-up:" in done.stdout and "best E: plain" in done.stdout
