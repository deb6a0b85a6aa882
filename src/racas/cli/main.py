"""The ``racas`` command line: run, demo, validate, report, schema, init."""

from __future__ import annotations

import sys
from importlib.resources import files
from pathlib import Path

import click
from rich.console import Console

from racas.errors import ConfigError, RacasError

EXIT_ACHIEVED, EXIT_NOT_ACHIEVED, EXIT_BAD_INPUT, EXIT_FAULT = 0, 1, 2, 3
console = Console(stderr=False)
err_console = Console(stderr=True)


def fail_config(exc: ConfigError) -> None:
    err_console.print(f"[bold red]error[/] in {exc.path}")
    for problem in exc.problems:
        err_console.print(f"  - {problem}", markup=False, highlight=False)
    sys.exit(EXIT_BAD_INPUT)


class RacasGroup(click.Group):
    """Turns ConfigError into a clear message and exit code 2, never a traceback."""

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except ConfigError as exc:
            fail_config(exc)
        except RacasError as exc:  # e.g. a model endpoint or the robot link failed at start
            err_console.print(f"[bold red]error[/]: {exc}", highlight=False)
            sys.exit(EXIT_FAULT)


@click.group(cls=RacasGroup)
@click.version_option(package_name="racas")
def cli() -> None:
    """Control any robot through the API it already exposes."""


def builtin_profile_dir(name: str) -> Path:
    return Path(str(files("racas").joinpath("profiles", name)))


from racas.cli import bench, commands, doctor  # noqa: E402,F401  (each registers its subcommands)


def main() -> None:
    cli(prog_name="racas")
