"""Every ``skidpc`` command starts at once: heavy libraries load only where used.

Each check runs in a fresh interpreter (a subprocess), because this test session has
long since imported everything. Times are measured by ``benchmarks/bench_startup.py``,
not here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import EXAMPLES, ROOT

#: Libraries that no command needs just to start, and that take long to import.
HEAVY = (
    "matplotlib",
    "openpyxl",
    "fastapi",
    "uvicorn",
    "starlette",
    "plotly",
    "pandas",
    "pint",
    "dask",
    "distributed",
    "pyarrow",
    "rasterio",
    "pyproj",
    "shapely",
    "gpxpy",
)


def python(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        check=False,
    )


def modules_after(command: list[str]) -> tuple[set[str], str]:
    """The modules in ``sys.modules`` after running ``skidpc COMMAND`` in-process, through
    the console script's entry point, in a fresh interpreter without
    ``PYDANTIC_DISABLE_PLUGINS`` set (the exit status is not checked here), and what the
    command printed."""
    code = (
        "import os, sys, json\n"
        "os.environ.pop('PYDANTIC_DISABLE_PLUGINS', None)\n"
        "from skidpc.cli import main\n"
        "try:\n"
        f"    main({command!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "sys.stdout.flush()\n"
        "sys.stderr.write('\\nMODULES ' + json.dumps(sorted(sys.modules)) + '\\n')\n"
    )
    done = python(code)
    assert done.returncode == 0, done.stderr
    line = [s for s in done.stderr.splitlines() if s.startswith("MODULES ")][-1]
    return set(json.loads(line.removeprefix("MODULES "))), done.stdout


def loaded_after(command: list[str]) -> set[str]:
    """Top-level packages in ``sys.modules`` after running ``skidpc COMMAND``
    (:func:`modules_after`)."""
    return {m.split(".")[0] for m in modules_after(command)[0]}


def test_importing_the_cli_loads_no_heavy_library() -> None:
    done = python(
        "import skidpc.cli, sys\n"
        f"print(','.join(m for m in {HEAVY!r} if m in sys.modules or any("
        "k.startswith(m + '.') for k in sys.modules)))"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "", f"loaded by 'import skidpc.cli': {done.stdout.strip()}"


def test_importing_the_cli_loads_neither_the_schema_nor_the_models() -> None:
    done = python(
        "import skidpc.cli, sys\n"
        "print(','.join(sorted(m for m in sys.modules if m.split('.')[0] in "
        "('numpy', 'pydantic', 'rich') or m.startswith(('skidpc.scenario', 'skidpc.models', "
        "'skidpc.analysis')))))"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == ""


@pytest.mark.parametrize(
    "command",
    [
        ["validate", str(EXAMPLES / "cable_skidder.toml")],
        ["run", str(EXAMPLES / "cable_skidder.toml")],
        ["run", str(EXAMPLES / "forwarder.toml"), "--format", "json"],
        ["rut", str(EXAMPLES / "forwarder.toml")],
        ["vehicles"],
        ["new", "--kind", "forwarder"],
        ["schema"],
    ],
    ids=lambda c: " ".join(Path(a).name for a in c),
)
def test_us_commands_load_no_heavy_library(command: list[str]) -> None:
    assert loaded_after(command) & set(HEAVY) == set()


def test_validate_needs_no_rich_console() -> None:
    # its lines are typer's echo; rich (about 20 ms to import) is for tables
    loaded = loaded_after(["validate", str(EXAMPLES / "cable_skidder.toml")])
    assert "rich" not in loaded and "pydantic" in loaded


def test_run_to_json_needs_no_rich_console() -> None:
    # the JSON is pydantic-core's; rich and the table code load only for a table
    loaded = loaded_after(["run", str(EXAMPLES / "forwarder.toml"), "--format", "json"])
    assert "rich" not in loaded and "numpy" in loaded


def test_rut_to_json_needs_no_rich_console() -> None:
    # the rut curves are written by orjson; the table code (skidpc.report) is not loaded
    loaded = loaded_after(["rut", str(EXAMPLES / "forwarder.toml"), "--format", "json"])
    assert "rich" not in loaded and "skidpc.report" not in loaded and "orjson" in loaded


def test_the_console_script_builds_only_the_command_asked_for() -> None:
    done = python(
        "import skidpc.cli as c\n"
        "print(sorted(i.name for i in c.build_app(['validate']).registered_commands))\n"
        "print(len(c.build_app().registered_commands), len(c.build_app().registered_groups))"
    )
    assert done.returncode == 0, done.stderr
    from skidpc.cli import COMMANDS, GROUPS

    assert done.stdout.splitlines() == ["['validate']", f"{len(COMMANDS)} {len(GROUPS)}"]
    assert len(COMMANDS) >= 16 and len(GROUPS) == 1


def test_the_console_script_imports_only_the_module_of_its_command() -> None:
    code = (
        "import sys\n"
        "from skidpc.cli import main\n"
        "try:\n"
        f"    main(['validate', {str(EXAMPLES / 'cable_skidder.toml')!r}])\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(sorted(m for m in sys.modules if m.startswith('skidpc.cli.')))\n"
        "print(sorted(m for m in ('skidpc.scenario.paths', 'skidpc.scenario.variants', "
        "'skidpc.results') if m in sys.modules))\n"
    )
    done = python(code)
    assert done.returncode == 0, done.stderr
    # validate lives in cli/run.py (with its file checks); the other command modules are not imported, nor are
    # the field paths, the variant checks and the result models a valid file needs not
    assert done.stdout.splitlines()[-2:] == [
        "['skidpc.cli.common', 'skidpc.cli.files', 'skidpc.cli.run']",
        "[]",
    ]


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--help"], "sensitivity"),  # every command listed
        (["valdate", "x.toml"], "Did you mean 'validate'"),
        (["vehicles", "--help"], "catalogue"),
    ],
)
def test_the_console_script_keeps_help_and_suggestions(args: list[str], expected: str) -> None:
    done = subprocess.run(
        [*_skidpc(), *args], capture_output=True, text=True, timeout=120, check=False
    )
    assert expected in done.stdout + done.stderr


def test_the_console_script_collects_less_and_still_runs_exit_handlers() -> None:
    # skidpc._console raises the youngest generation's threshold before it imports the
    # command line (fewer collections while a command starts), and skidpc.cli.main freezes
    # the collector's objects before the interpreter exits (its last collection took about
    # 50 ms); exit handlers and output flushing must still happen
    done = python(
        "import atexit, gc\n"
        "print('before', gc.get_threshold()[0])\n"
        "from skidpc._console import YOUNG_THRESHOLD, main\n"
        "atexit.register(lambda: print('handler ran', gc.get_freeze_count() > 0, "
        "gc.get_threshold()[0] == YOUNG_THRESHOLD))\n"
        f"main(['validate', {str(EXAMPLES / 'cable_skidder.toml')!r}])\n"
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "before 700"
    assert lines[1].endswith("valid rubber_tired_skidder scenario, 3 segments, US units")
    assert lines[-1] == "handler ran True True"
    # a script that imports the command line keeps CPython's collector
    plain = python("import gc, skidpc.cli\nprint(gc.get_threshold()[0])")
    assert plain.stdout.strip() == "700", plain.stderr


def test_serve_keeps_the_default_collector() -> None:
    from skidpc._console import YOUNG_THRESHOLD, young_threshold

    assert young_threshold(["serve", "--port", "8765"]) is None  # short pauses in a server
    assert young_threshold(["run", "x.toml"]) == YOUNG_THRESHOLD
    assert young_threshold([]) == YOUNG_THRESHOLD  # --help


def test_si_scenario_loads_neither_pint_nor_the_rest() -> None:
    # the conversions are pint's factors, kept in skidpc.units.PINT_FACTORS (checked
    # against pint by tests/test_units.py): an SI run does not build pint's registry
    loaded = loaded_after(["run", str(EXAMPLES / "cable_skidder_si.toml")])
    assert loaded & {"pint", "matplotlib", "openpyxl", "fastapi", "uvicorn", "pandas"} == set()


def test_workbook_loads_openpyxl_not_matplotlib(tmp_path: Path) -> None:
    book = tmp_path / "book.xlsx"
    loaded = loaded_after(["run", str(EXAMPLES / "cable_skidder.toml"), "-o", str(book)])
    assert book.is_file()
    assert "openpyxl" in loaded
    assert loaded & {"matplotlib", "fastapi", "pint"} == set()


def _skidpc() -> list[str]:
    """The installed console script next to this interpreter, as users run it."""
    script = Path(sys.executable).parent / ("skidpc.exe" if os.name == "nt" else "skidpc")
    return [str(script)] if script.exists() else [sys.executable, "-m", "skidpc.cli"]


def test_version_from_the_console_script() -> None:
    from skidpc import __version__

    done = subprocess.run(
        [*_skidpc(), "--version"], capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == f"skidpc {__version__}\n"


def test_python_dash_m_runs_the_cli() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "skidpc.cli", "--version"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("skidpc ")


def test_catalog_env_var_matches_the_catalogue() -> None:
    from skidpc.catalogue import ENV_VAR
    from skidpc.cli.common import CATALOG_ENV_VAR

    assert CATALOG_ENV_VAR == ENV_VAR


def test_units_registry_is_lazy_and_shared() -> None:
    done = python(
        "import sys\n"
        "import skidpc.units as u\n"
        "assert 'pint' not in sys.modules\n"
        "assert u.input_to_us(5.0, 'weight', 'us') == 5.0 and 'pint' not in sys.modules\n"
        "f = u.input_to_us(1.0, 'weight', 'si')\n"
        "assert 'pint' not in sys.modules  # pint's factor, from the table\n"
        "assert u.pint_factor('kg', 'g') == 1000.0 and 'pint' in sys.modules\n"
        "assert u.ureg is u.registry() and u.Q_ is u.registry().Quantity\n"
        "assert f == float(u.Q_(1.0, 'kg').to('lb').magnitude)\n"
        "print('ok')\n"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"


def test_with_plugins_disabled_no_command_imports_the_package_metadata() -> None:
    # pydantic's plugin loader imports importlib.metadata (and the email package) only to
    # look up entry points; with PYDANTIC_DISABLE_PLUGINS=__all__ (the console script's
    # default) skidpc.cli.skip_plugin_discovery stands in for it, so neither is imported.
    modules, printed = modules_after(["validate", str(EXAMPLES / "cable_skidder.toml")])
    assert "valid rubber_tired_skidder scenario" in printed
    assert "importlib.metadata" not in modules
    assert "email" not in modules


def test_the_plugin_loader_stand_in_answers_like_the_loader() -> None:
    # get_plugins() is empty, as pydantic's is with plugins disabled; any other name is
    # the real loader's (its entry point group is "pydantic"); a model still validates.
    done = python(
        "import os, sys\n"
        "os.environ['PYDANTIC_DISABLE_PLUGINS'] = '__all__'\n"
        "from skidpc.cli import skip_plugin_discovery\n"
        "skip_plugin_discovery()\n"
        "from pydantic import TypeAdapter\n"
        "assert TypeAdapter(int).validate_python('7') == 7\n"
        "from pydantic.plugin._loader import get_plugins\n"
        "print(list(get_plugins()), 'importlib.metadata' in sys.modules)\n"
        "from pydantic.plugin._loader import PYDANTIC_ENTRY_POINT_GROUP\n"
        "print(PYDANTIC_ENTRY_POINT_GROUP, 'importlib.metadata' in sys.modules)\n"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split("\n")[:2] == ["[] False", "pydantic True"]


@pytest.mark.parametrize("setting", [None, "some_plugin"])
def test_with_plugins_enabled_the_real_loader_is_used(setting: str | None) -> None:
    # The variable unset, or naming one plugin to leave out (the others load): pydantic
    # discovers plugins, so its own loader stays.
    env = f"os.environ['PYDANTIC_DISABLE_PLUGINS'] = {setting!r}\n" if setting else ""
    done = python(
        "import os, sys\n"
        "os.environ.pop('PYDANTIC_DISABLE_PLUGINS', None)\n"
        f"{env}"
        "from skidpc.cli import skip_plugin_discovery\n"
        "skip_plugin_discovery()\n"
        "from pydantic.plugin import _loader\n"
        "print(hasattr(_loader, 'entry_points'))\n"
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "True"


def test_skidpc_load_reads_the_catalogue_only_for_a_preset() -> None:
    # skidpc.load's default resolver imports the catalogue (its vehicle validator: some
    # 0.07 s) on the first vehicle.preset, as the command line does
    code = (
        "import sys, tomllib, skidpc\n"
        f"path = {str(EXAMPLES / 'cable_skidder.toml')!r}\n"
        "skidpc.load(path)\n"
        "print('skidpc.catalogue' in sys.modules)\n"
        "data = tomllib.load(open(path, 'rb'))\n"
        "data['vehicle'] = {'preset': 'cable-skidder-jd-640-class'}\n"
        "print(skidpc.load(data).vehicle.kind, 'skidpc.catalogue' in sys.modules)\n"
    )
    done = python(code)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "rubber_tired_skidder", "True"]
