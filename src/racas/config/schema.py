"""JSON Schemas of every file format, for editors and for validating records."""

from __future__ import annotations

from typing import Any

from racas.agent.records import RunSummary, StepRecord
from racas.config.profile import ActionsFile, ProfileFile
from racas.config.run import RunFile
from racas.config.task import TaskSpec

FORMATS = {
    "profile": ProfileFile,
    "actions": ActionsFile,
    "task": TaskSpec,
    "run": RunFile,
    "step": StepRecord,
    "summary": RunSummary,
}


def all_schemas() -> dict[str, dict[str, Any]]:
    out = {}
    for name, model in FORMATS.items():
        schema = model.model_json_schema()
        schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
        schema.setdefault("title", name)
        out[name] = schema
    return out
