"""The latency study script: every ordering is measured, and faster orderings are faster."""

from __future__ import annotations

import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "latency_study.py"


def _load():
    spec = importlib.util.spec_from_file_location("latency_study", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_orderings_rank_as_expected():
    study = _load()
    rows = study.study(latency=0.15, execute=0.15, steps=2, cameras=[3])
    measured = {r["ordering"]: r["measured_s"] for r in rows}
    assert measured["sequential"] > measured["concurrent monitors"] > measured["overlapped curator"]
    assert measured["sequential"] >= 0.9 * study.expected("sequential", 3, 0.15, 0.15)
    if study.fused_available():
        assert measured["fused"] < measured["overlapped curator"]
    else:
        assert measured["fused"] is None and study.NOT_IMPLEMENTED in study.markdown(rows, 0.15, 0.15)
