"""Start-up time of the ``skidpc`` command against a bare ``import numpy, pydantic``.

Every command should start at once (issue 10): ``skidpc --version`` and ``skidpc validate``
within 0.1 s of a Python that only imports numpy and pydantic, ``skidpc run`` within
0.2 s of it. Each command runs in a fresh subprocess, the runs interleaved, after one
warm-up run each; the table shows the median wall time of ``--runs`` runs (default 10).
The package is byte-compiled first (see :func:`precompile`).

Two "floor" rows show what the libraries alone cost: the least a ``validate`` (a typer
command validating a pydantic model) and a ``run`` (... printing a rich table) can
take; the last column is skidpc's own share above them.

    python benchmarks/bench_startup.py [--runs 10]

Uses the installed ``skidpc`` console script (the one beside this interpreter, else the
one on PATH), falling back to ``python -m skidpc.cli``. Exit status 1 when a target is
missed or a command fails.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from skidpc._console import YOUNG_THRESHOLD

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = "examples/cable_skidder.toml"

#: The least a ``validate`` built on typer and pydantic can cost: a one-command typer
#: app that reads a TOML file into a one-field pydantic model and echoes a line. The
#: libraries' first use (pydantic's schema machinery and plugin loader, which imports
#: importlib.metadata; typer, which coerces its parameters with pydantic) is all it does,
#: with the console script's economies (fewer young-generation collections, no plugin
#: discovery, no collection at exit: ``skidpc._console``, ``skidpc.cli.main``).
FLOOR_VALIDATE = """
import gc, os
gc.set_threshold(YOUNG_THRESHOLD, *gc.get_threshold()[1:])
os.environ["PYDANTIC_DISABLE_PLUGINS"] = "__all__"
import tomllib, numpy, typer
from pydantic import BaseModel
class Scenario(BaseModel):
    units: str = "us"
app = typer.Typer(add_completion=False)
@app.command()
def validate(files: list[str]) -> None:
    for f in files:
        with open(f, "rb") as fh:
            sc = Scenario.model_validate({"units": tomllib.load(fh).get("units", "us")})
        typer.echo(f"{f}: valid, {sc.units}")
try:
    app()
finally:
    gc.freeze()
"""
FLOOR_VALIDATE = FLOOR_VALIDATE.replace("YOUNG_THRESHOLD", str(YOUNG_THRESHOLD))
#: ... and for ``run``: the same, printing a rich table of one row.
FLOOR_RUN = FLOOR_VALIDATE.replace(
    'typer.echo(f"{f}: valid, {sc.units}")',
    "from rich.console import Console\n        from rich.table import Table\n"
    "        t = Table('file', 'units')\n        t.add_row(f, sc.units)\n"
    "        Console().print(t)",
)


def skidpc_command() -> list[str]:
    """The console script users run: beside this interpreter, else on PATH."""
    name = "skidpc.exe" if os.name == "nt" else "skidpc"
    beside = Path(sys.executable).parent / name
    if beside.exists():
        return [str(beside)]
    found = shutil.which("skidpc")
    return [found] if found else [sys.executable, "-m", "skidpc.cli"]


def wall_time(command: list[str]) -> float:
    start = time.perf_counter()
    done = subprocess.run(
        command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, check=False
    )
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(
            f"{' '.join(command)} exited {done.returncode}:\n{done.stderr.decode(errors='replace')}"
        )
    return elapsed


def precompile() -> str:
    """Byte-compile the skidpc package, as ``pip install`` does for a regular install and
    the first run does for an editable one. Without it, where PYTHONDONTWRITEBYTECODE is
    set (as on some CI and sandbox machines), every run compiles skidpc's sources again
    (about 60 ms), which is not what a user's machine does."""
    import compileall
    import importlib.util

    spec = importlib.util.find_spec("skidpc")
    if spec is None or not spec.submodule_search_locations:
        return "skidpc not found to precompile"
    folder = next(iter(spec.submodule_search_locations))
    ok = compileall.compile_dir(folder, quiet=1)
    flag = " (PYTHONDONTWRITEBYTECODE set)" if os.environ.get("PYTHONDONTWRITEBYTECODE") else ""
    return f"skidpc byte-compiled{flag}" if ok else "byte-compiling skidpc failed"


def load_average() -> str:
    """The 1-minute load average (other work on the machine inflates every figure)."""
    return f"{os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else "?"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10, help="runs per command (median)")
    args = parser.parse_args()
    skidpc = skidpc_command()
    base_name = "python -c 'import numpy, pydantic'"
    # ``import pydantic`` defers pydantic's model machinery until a model is built; the
    # second row loads it, as any validation does (for information: no target).
    commands: dict[str, tuple[list[str], float | None]] = {
        base_name: ([sys.executable, "-c", "import numpy, pydantic"], None),
        "python -c 'import numpy, pydantic.main'": (
            [sys.executable, "-c", "import numpy, pydantic.main"],
            None,
        ),
        "floor of validate (typer + one pydantic model)": (
            [sys.executable, "-c", FLOOR_VALIDATE, EXAMPLE],
            None,
        ),
        "floor of run (... + a rich table)": ([sys.executable, "-c", FLOOR_RUN, EXAMPLE], None),
        "skidpc --version": ([*skidpc, "--version"], 0.1),
        f"skidpc validate {EXAMPLE}": ([*skidpc, "validate", EXAMPLE], 0.1),
        f"skidpc run {EXAMPLE}": ([*skidpc, "run", EXAMPLE], 0.2),
    }
    floors = {
        f"skidpc validate {EXAMPLE}": "floor of validate (typer + one pydantic model)",
        f"skidpc run {EXAMPLE}": "floor of run (... + a rich table)",
    }
    compiled = precompile()
    load_before = load_average()
    times: dict[str, list[float]] = {name: [] for name in commands}
    for command, _ in commands.values():  # warm-up: bytecode caches, file system
        wall_time(command)
    for _ in range(args.runs):  # interleaved, so that a busy spell hits every command
        for name, (command, _) in commands.items():
            times[name].append(wall_time(command))
    medians = {name: statistics.median(t) for name, t in times.items()}
    base = medians[base_name]

    print(f"skidpc start-up: median of {args.runs} runs each ({' '.join(skidpc)})")
    print(f"load average {load_before} before, {load_average()} after; {compiled}")
    width = max(len(name) for name in commands)
    print(
        f"{'command':<{width}}  {'median s':>8}  {'- base s':>8}  {'target':>7}  result"
        f"  {'- floor s':>9}"
    )
    failed = False
    for name, (_, target) in commands.items():
        median = medians[name]
        if target is None:
            diff, note = (
                ("", "baseline") if name == base_name else (f"{median - base:+.3f}", "info")
            )
            print(f"{name:<{width}}  {median:8.3f}  {diff:>8}  {'':>7}  {note}")
            continue
        ok = median - base <= target
        failed |= not ok
        floor = f"{median - medians[floors[name]]:+9.3f}" if name in floors else ""
        print(
            f"{name:<{width}}  {median:8.3f}  {median - base:+8.3f}  "
            f"{'≤ ' + format(target, '.1f'):>7}  {'pass' if ok else 'FAIL':<6}  {floor}"
        )
    print("all targets met" if not failed else "some targets missed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
