"""A worker that dies is retried once on a fresh worker; a second death is reported, not hidden."""

from __future__ import annotations

import pytest

from racas.bench.episode import run_one
from racas.bench.plan import Selection
from racas.bench.runner import BenchOptions, prepare, run_bench
from racas.bench.store import BenchError, ResultsDir


class Handle:
    def __init__(self, spec, results_dir, memory_before):
        self.spec, self.results_dir, self.memory_before = spec, results_dir, memory_before


class FlakyExecutor:
    """Runs episodes in this process; the named episodes 'crash' the given number of times."""

    slots = 2

    def __init__(self, crashes: dict[str, int]):
        self.crashes, self.recovered = dict(crashes), 0

    def submit(self, spec, results_dir, memory_before):
        return Handle(spec, results_dir, memory_before)

    def wait(self, handles, timeout=None):
        return handles[:1]

    def result(self, handle):
        spec, results_dir, memory_before = handle.spec, handle.results_dir, handle.memory_before
        if self.crashes.get(spec.key, 0) > 0:
            self.crashes[spec.key] -= 1
            raise RuntimeError("A process in the process pool was terminated abruptly")
        return run_one(spec.model_dump(mode="json"), results_dir, memory_before)

    def recover(self):
        self.recovered += 1

    def close(self, cancel=False, handles=None):
        pass


def _bench(suite_file, tmp_path, executor, monkeypatch):
    monkeypatch.setattr("racas.bench.runner.make_executor", lambda *a: executor)
    results, _ = prepare(str(suite_file), tmp_path / "r", Selection(settings=["blackjack42"], policies=["append"]))
    return results


def test_one_crash_is_retried(suite_file, tmp_path, monkeypatch):
    executor = FlakyExecutor({"blackjack42/append/s1": 1})
    results = _bench(suite_file, tmp_path, executor, monkeypatch)
    data = run_bench(results, BenchOptions())
    assert data["complete"] and executor.recovered == 1
    assert [line.count('"key"') for line in (results.path / "episodes.jsonl").read_text().splitlines()] == [1, 1, 1]


def test_two_crashes_stop_that_chain_and_are_reported(suite_file, tmp_path, monkeypatch):
    executor = FlakyExecutor({"blackjack42/append/s1": 2})
    results = _bench(suite_file, tmp_path, executor, monkeypatch)
    with pytest.raises(BenchError, match=r"1 episode\(s\) crashed .*blackjack42/append/s1"):
        run_bench(results, BenchOptions())
    assert list(ResultsDir(results.path).done()) == ["blackjack42/append/s0"]  # s2 needs s1's memory
    assert (results.path / "table.md").read_text().startswith("# racas bench: fast (PARTIAL: 1 of 3")
