"""Time and peak memory of the commands on a 10,000-segment trail (not a test).

For every bundled example (the wheeled kinds, the tracked skidder, and the SI file), its
segments repeated to ``--segments``, each measurement runs in a fresh process: load the
file and run ``skidpc run`` or ``skidpc rut`` in-process, with its table or JSON output
written to a file, in both unit systems (``--units us`` and ``--units si``); then ``skidpc
maxload`` of the same trails. It prints the wall time from load to written output
(interpreter start excluded), the first time in the process and, for run and rut, again
(the imports done), and the process's peak resident memory after the first
(``ru_maxrss``).

    python benchmarks/bench_scale.py [--segments 10000] [--maxload-only] [--no-maxload]
        [--distinct] [--part-c] [--repeat N]

``--repeat N``: each row the median of N fresh processes (the machine's noise moves a
single figure by a tenth or more). With 10,000 segments, a last line gives the time of a
reference workload (Python's ``tomllib`` reading the cable skidder's file) before and
after the rows, so that runs on a busy and a quiet day can be told apart, and the time a
fresh process takes to touch 100 MiB of new memory (:data:`FRESH_MEMORY`).

Targets (issue 24): under 1 s for load + run/rut with their outputs; maxload under 10 s
and 2 GB.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path
from typing import Any

import tomli_w

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
KINDS = (
    "cable_skidder",
    "clambunk_skidder",
    "forwarder",
    "tracked_skidder",
    "cable_skidder_si",
)


#: ``--part-c``: the extensions turned on, by the file's units (the tracked skidder takes
#: none of these; its Part C is the maximum-load search).
PART_C: dict[str, dict[str, dict[str, Any]]] = {
    "us": {
        "wheeled": {  # Brixius traction (C-1), braking with a 15 ft stopping distance (C-2)
            "model": {"traction": "brixius"},
            "operation": {"stopping_distance": 15},
            "vehicle": {"brakes": {"brake_power": 50}},
        },
        "bogie": {"vehicle": {"bogie_tracks": {"width": 30, "contact_length": 70}}},  # C-5
        "rigid": {"model": {"log": "rigid"}, "operation": {"hold_distance": 1.5}},  # C-4
    },
    "si": {
        "wheeled": {
            "model": {"traction": "brixius"},
            "operation": {"stopping_distance": 4.5},
            "vehicle": {"brakes": {"brake_power": 37}},
        },
        "bogie": {"vehicle": {"bogie_tracks": {"width": 76, "contact_length": 178}}},
        "rigid": {"model": {"log": "rigid"}, "operation": {"hold_distance": 0.45}},
    },
}
PART_C_OF = {
    "cable_skidder": ("wheeled", "rigid"),
    "cable_skidder_si": ("wheeled", "rigid"),
    "clambunk_skidder": ("wheeled", "bogie"),
    "forwarder": ("wheeled", "bogie"),
    "tracked_skidder": (),
}


def _merge(data: dict[str, Any], more: dict[str, Any]) -> None:
    for key, value in more.items():
        if isinstance(value, dict):
            _merge(data.setdefault(key, {}), value)
        else:
            data[key] = value


def long_trail(
    kind: str, segments: int, folder: Path, distinct: bool = False, part_c: bool = False
) -> Path:
    """The example ``kind`` with its segments repeated to ``segments``; ``distinct``: each
    slope nudged by a different amount under 0.5 % so that no two segments are alike (as
    in a profile cut from a GPS track; ``maxload`` searches each distinct segment once);
    ``part_c``: with the extensions of :data:`PART_C` on."""
    data: dict[str, Any] = tomllib.loads((EXAMPLES / f"{kind}.toml").read_text())
    if part_c:
        for part in PART_C_OF[kind]:
            _merge(data, PART_C[data.get("units", "us")][part])
    first = data["segment"]
    data["segment"] = [dict(first[i % len(first)]) for i in range(segments)]
    if distinct:
        for i, seg in enumerate(data["segment"]):
            seg["slope"] = seg["slope"] + i / segments / 2
    path = folder / f"{kind}_{segments}.toml"
    path.write_bytes(tomli_w.dumps(data).encode())
    return path


def child(args: list[str]) -> None:
    """Run one command in-process, set up as the ``skidpc`` console script sets it up
    (``skidpc._console.main``, ``skidpc.cli.main``: the collector's young threshold,
    malloc's thresholds for a long search, no pydantic plugin discovery, only the command
    run built), and print its time and peak memory as JSON."""
    import gc
    import os

    from typer.testing import CliRunner

    from skidpc import _memory
    from skidpc._console import young_threshold
    from skidpc.cli import build_app, skip_plugin_discovery

    threshold = young_threshold(args)
    if threshold is not None:
        gc.set_threshold(threshold, *gc.get_threshold()[1:])
        _memory.allow()
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    skip_plugin_discovery()
    app = build_app([args[0]])
    runner = CliRunner()
    start = time.perf_counter()
    result = runner.invoke(app, args)
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    out = {"seconds": seconds, "warm": None, "peak_mb": peak / 2**20, "exit": result.exit_code}
    if args[0] != "maxload":  # again: the libraries imported, the validators built
        start = time.perf_counter()
        again = runner.invoke(app, args)
        out["warm"] = time.perf_counter() - start
        out["exit"] = result.exit_code if again.exit_code == result.exit_code else -1
    print(json.dumps(out))


def measure(args: list[str]) -> dict[str, Any]:
    line = (
        subprocess.run(
            [sys.executable, __file__, "--child", *args], capture_output=True, text=True, check=True
        )
        .stdout.strip()
        .splitlines()[-1]
    )
    return dict(json.loads(line))


def _median(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Each figure's median over ``runs`` (the exit status of the first)."""
    import statistics

    out = dict(runs[0])
    for key in ("seconds", "warm", "peak_mb"):
        values = [r[key] for r in runs if r[key] is not None]
        out[key] = statistics.median(values) if values else None
    return out


#: The reference workload: Python's own ``tomllib`` reading the 10,000-segment cable
#: skidder file, in a fresh process (pure-Python work, as most of a command is).
REFERENCE = "import sys, time, tomllib; t = time.perf_counter(); tomllib.loads(open(sys.argv[1]).read()); print(time.perf_counter() - t)"

#: The fresh-memory reference: a fresh process writing one byte to each 4 KiB page of
#: 100 MiB it has just mapped. On this virtual machine memory that the host took back
#: while it was idle costs about 1 ms a MiB to touch again, and ten times less when it
#: was touched just before; a command's process touches 0.1-0.2 GiB.
FRESH_MEMORY = (
    "import mmap, time; n = 100 * 2**20; t = time.perf_counter(); m = mmap.mmap(-1, n)\n"
    "for i in range(0, n, 4096): m[i] = 1\n"
    "print(time.perf_counter() - t)"
)


def reference_seconds(
    path: Path, runs: int = 5, code: str = REFERENCE, pause: float = 0.0
) -> float:
    """The median time of ``code`` (:data:`REFERENCE` on ``path``) in ``runs`` fresh
    processes, each after ``pause`` seconds idle: how fast the machine is during this run
    of the benchmark (a busy spell slows it and every row alike)."""
    import statistics

    times = []
    for _ in range(runs):
        time.sleep(pause)
        done = subprocess.run(
            [sys.executable, "-c", code, str(path)], capture_output=True, text=True, check=True
        )
        times.append(float(done.stdout))
    return statistics.median(times)


def _references(path: Path) -> tuple[float, float]:
    """:data:`REFERENCE`, and :data:`FRESH_MEMORY` each after 3 s idle (as a row's
    process may start after a while: memory freed by the process before is then back
    with the host)."""
    return reference_seconds(path), reference_seconds(path, code=FRESH_MEMORY, pause=3.0)


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        child(sys.argv[2:])
        return
    parser = argparse.ArgumentParser()
    parser.add_argument("--segments", type=int, default=10_000)
    parser.add_argument("--maxload-only", action="store_true")
    parser.add_argument("--no-maxload", action="store_true")
    parser.add_argument(
        "--distinct", action="store_true", help="no two segments alike (slopes nudged)"
    )
    parser.add_argument("--repeat", type=int, default=1, help="median of N processes a row")
    parser.add_argument(
        "--part-c",
        action="store_true",
        help="the extensions on: Brixius traction, braking, bogie tracks, the rigid log",
    )
    opts = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        files = {k: long_trail(k, opts.segments, folder, opts.distinct, opts.part_c) for k in KINDS}
        alike = "distinct" if opts.distinct else "the example's repeated"
        alike += ", Part C on" if opts.part_c else ""
        print(f"{opts.segments:,} segments ({alike}); time from load to written output, peak RSS")
        print("s: the first command in a fresh process (the lazy imports and the validators")
        print("built included); again: the same command a second time in that process")
        head = f"{'file':<18} {'command':<7} {'format':<6} {'units':<5} {'s':>7} {'again':>7}"
        print(f"{head} {'MB':>7} exit")
        reference = files["cable_skidder"] if opts.segments == 10_000 else None
        before = None if reference is None else _references(reference)
        jobs = (
            []
            if opts.maxload_only
            else [
                (kind, command, fmt, units)
                for kind in KINDS
                for command in ("run", "rut")
                for fmt in ("table", "json")
                for units in ("us", "si")
            ]
        )
        if not opts.no_maxload:
            jobs += [(kind, "maxload", "table", "us") for kind in KINDS]
        for kind, command, fmt, units in jobs:
            out = folder / f"out.{'txt' if fmt == 'table' else 'json'}"
            args = [command, str(files[kind]), "--units", units, "-o", str(out)]
            args += ["--format", fmt]
            m = _median([measure(args) for _ in range(max(1, opts.repeat))])
            print(
                f"{kind:<18} {command:<7} {fmt:<6} {units:<5} {m['seconds']:7.2f} "
                f"{'' if m['warm'] is None else format(m['warm'], '.2f'):>7} "
                f"{m['peak_mb']:7.0f} {m['exit']}",
                flush=True,
            )
        if reference is not None and before is not None:
            after = _references(reference)
            print(
                f"reference (tomllib reading the cable skidder's file, median of 5): "
                f"{before[0]:.3f} s before the rows, {after[0]:.3f} s after; fresh memory "
                f"(100 MiB touched in a new process, median of 5): {before[1]:.3f} s before, "
                f"{after[1]:.3f} s after"
            )


if __name__ == "__main__":
    main()
