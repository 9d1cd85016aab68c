"""The package as researchers install it: the wheel, the sdist, the light core, the extras.

The wheel is built from a copy of the checkout (``python -m build --no-isolation``, the
build tools of the ``test`` extra), checked with ``twine check``, installed with
``--no-deps`` into a fresh virtual environment that sees this one's libraries through a
``.pth`` file (no download), and run from a folder outside the checkout: ``skidpc run`` on
a bundled example, and ``skidpc serve``'s page, static files and catalogue.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import sysconfig
import time
import tomllib
import urllib.request
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from .conftest import EXAMPLES, ROOT, _free_port

#: The core's dependencies (``pip install skidpc``), by the name they are imported as.
CORE = {"numpy", "pydantic", "pint", "typer", "rich", "tomli_w", "orjson", "pandas", "scipy"}


def _blocking(code: str) -> str:
    """``code`` run with every module of every extra made unimportable, as on a machine
    with only the core installed."""
    from skidpc.extras import EXTRAS

    return f"import sys\nfor name in {sorted(EXTRAS)!r}:\n    sys.modules[name] = None\n" + code


def _cli(args: list[str], cwd: Path = ROOT, block: bool = True) -> subprocess.CompletedProcess[str]:
    code = f"from skidpc.cli import main\nmain({args!r})\n"
    return subprocess.run(
        [sys.executable, "-c", _blocking(code) if block else code],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=180,
        check=False,
    )


def test_pyproject_declares_the_core_and_the_extras() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    names = {d.split(">")[0].split("[")[0].split(";")[0].strip() for d in project["dependencies"]}
    assert {n.replace("-", "_") for n in names} == CORE
    extras = project["optional-dependencies"]
    assert {"web", "geo", "uncertainty", "dask", "excel", "plot", "all", "test"} <= set(extras)
    assert extras["all"] == ["skidpc[web,geo,uncertainty,dask,excel,plot]"]
    assert "skidpc[all]" in extras["test"]
    assert project["license"] == "BSD-3-Clause"
    assert (ROOT / "LICENSE").is_file() and (ROOT / "CITATION.cff").is_file()
    assert (ROOT / "CHANGELOG.md").is_file()


def test_the_version_is_written_once_and_cited_the_same() -> None:
    from skidpc._version import VERSION

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert project["project"]["dynamic"] == ["version"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {
        "attr": "skidpc._version.VERSION"
    }
    cited = [line for line in (ROOT / "CITATION.cff").read_text().splitlines()]
    assert f"version: {VERSION}" in cited


@pytest.mark.parametrize(
    ("args", "extra"),
    [
        (["serve", "--port", "1"], "web"),
        (
            [
                "batch",
                str(EXAMPLES / "batch" / "variants.csv"),
                "--scenario",
                str(EXAMPLES / "cable_skidder.toml"),
                "-o",
                "TABLE.parquet",
            ],
            "dask",
        ),
        (
            [
                "calibrate",
                str(EXAMPLES / "cable_skidder.toml"),
                str(EXAMPLES / "calibration" / "time_study_synthetic.csv"),
                "--plot",
                "PLOT.png",
            ],
            "plot",
        ),
        (["run", str(EXAMPLES / "forwarder.toml"), "--plot", "PLOT.png"], "plot"),
        (["run", str(EXAMPLES / "forwarder.toml"), "-o", "BOOK.xlsx"], "excel"),
        (
            [
                "profile",
                "--gpx",
                str(EXAMPLES / "terrain" / "skid_trail.gpx"),
                "--cone-index",
                "150",
            ],
            "geo",
        ),
        (
            [
                "sensitivity",
                str(EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml"),
                "--method",
                "sobol",
            ],
            "uncertainty",
        ),
    ],
    ids=lambda a: a if isinstance(a, str) else a[0],
)
def test_a_missing_extra_is_named_in_one_line(args: list[str], extra: str, tmp_path: Path) -> None:
    args = [a.replace("PLOT.png", str(tmp_path / "p.png")) for a in args]
    args = [a.replace("BOOK.xlsx", str(tmp_path / "b.xlsx")) for a in args]
    args = [a.replace("TABLE.parquet", str(tmp_path / "t.parquet")) for a in args]
    done = _cli(args, cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert f"needs the [{extra}] extra" in lines[0]
    assert f"pip install 'skidpc[{extra}]'" in lines[0]
    assert "Traceback" not in done.stderr
    assert done.stdout == ""  # said before any work: no table, no fit printed
    assert list(tmp_path.iterdir()) == []
    if args[0] == "serve":  # the line docs/getting-started.md shows
        assert "(uvicorn is not installed)" in lines[0]


#: Modules that the core's dependencies bring and that skidpc imports by name (pydantic's).
BROUGHT_BY_CORE = {"pydantic_core", "annotated_types"}


def test_every_library_imported_is_the_cores_or_an_extras() -> None:
    """Each third-party module that ``src/skidpc`` imports is a core dependency or one an
    extra installs (:data:`skidpc.extras.EXTRAS`), so that a missing one is named: a
    module missing from both (starlette's anyio was) would give a traceback on a core
    install, which the blocking of the extras' modules above cannot see."""
    import ast

    from skidpc.extras import EXTRAS

    imported: dict[str, str] = {}
    for path in sorted((ROOT / "src" / "skidpc").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                imported.setdefault(name.split(".")[0], path.name)
    third_party = {
        name: where
        for name, where in imported.items()
        if name not in sys.stdlib_module_names and name != "skidpc"
    }
    assert "anyio" in third_party and "numpy" in third_party  # the walk sees the imports
    unknown = {
        name: where
        for name, where in third_party.items()
        if name not in CORE | BROUGHT_BY_CORE | set(EXTRAS)
    }
    assert unknown == {}


@pytest.mark.parametrize(
    "args",
    [
        ["validate", str(EXAMPLES / "cable_skidder.toml")],
        ["run", str(EXAMPLES / "cable_skidder.toml")],
        ["run", str(EXAMPLES / "cable_skidder_si.toml"), "--format", "json"],
        ["rut", str(EXAMPLES / "forwarder.toml")],
        ["maxload", str(EXAMPLES / "cable_skidder.toml")],
        ["mc", str(EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml"), "--draws", "50"],
        [
            "sensitivity",
            str(EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml"),
            "--method",
            "oat",
        ],
        [
            "batch",
            str(EXAMPLES / "batch" / "variants.csv"),
            "--scenario",
            str(EXAMPLES / "cable_skidder.toml"),
        ],
        ["vehicles"],
        ["schema"],
    ],
    ids=lambda a: " ".join(Path(x).name for x in a[:2]),
)
def test_the_core_alone_runs_the_core_commands(args: list[str]) -> None:
    done = _cli(args)
    assert done.returncode == 0, done.stderr
    assert "extra" not in done.stderr


def test_python_dash_m_skidpc_runs_the_cli() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "skidpc", "validate", str(EXAMPLES / "cable_skidder.toml")],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith("valid rubber_tired_skidder scenario, 3 segments, US units")


# ------------------------------------------------------------------------- wheel and sdist
@pytest.fixture(scope="module")
def dist(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The wheel and the sdist, built from a copy of the checkout's files."""
    base = tmp_path_factory.mktemp("dist")
    source = base / "source"
    listed = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard", "-z"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.decode()
    for name in filter(None, listed.split("\0")):
        if (ROOT / name).is_file():
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, source / name)
    out = base / "out"
    done = subprocess.run(
        [sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out), str(source)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return out


def test_the_sdist_holds_what_its_tests_read(dist: Path) -> None:
    """The tests the sdist ships read the examples, the guide and the benchmarks: they
    are in it, with the citation and the changelog (MANIFEST.in)."""
    import tarfile

    (sdist,) = dist.glob("skidpc-*.tar.gz")
    with tarfile.open(sdist) as tar:
        names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
    for name in (
        "examples/cable_skidder.toml",
        "examples/uncertain/cable_skidder_uncertain.toml",
        "docs/model.md",
        "mkdocs.yml",
        "benchmarks/fuzz.py",
        "tests/conftest.py",
        "tests/cases/cable_skidder_us.toml",
        "CITATION.cff",
        "CHANGELOG.md",
    ):
        assert name in names, name
    assert not any("__pycache__" in n for n in names)


def test_wheel_and_sdist_pass_twine_check(dist: Path) -> None:
    files = sorted(dist.glob("skidpc-*"))
    assert sorted(f.suffix for f in files) == [".gz", ".whl"]
    done = subprocess.run(
        [sys.executable, "-m", "twine", "check", "--strict", *map(str, files)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_wheel_holds_the_data_files(dist: Path) -> None:
    (wheel,) = dist.glob("*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for data in ("tires.toml", "surfaces.toml", "terminal_times.toml"):
        assert f"skidpc/data/{data}" in names
    catalogue = {n for n in names if n.startswith("skidpc/data/catalogue/")}
    assert len(catalogue) == len(list((ROOT / "src/skidpc/data/catalogue").glob("*.toml")))
    for static in (ROOT / "src/skidpc/web/static").iterdir():
        assert f"skidpc/web/static/{static.name}" in names
    assert "skidpc/py.typed" in names
    assert any(n.endswith("licenses/LICENSE") for n in names)
    metadata = next(n for n in names if n.endswith("METADATA"))
    text = zipfile.ZipFile(wheel).read(metadata).decode()
    assert "License-Expression: BSD-3-Clause" in text
    # the version is written once, in skidpc/_version.py, and the metadata takes it
    from skidpc._version import VERSION

    assert f"\nVersion: {VERSION}\n" in text
    assert "Provides-Extra: web" in text and "Provides-Extra: all" in text
    assert 'Requires-Dist: fastapi>=0.110; extra == "web"' in text


@pytest.fixture(scope="module")
def venv(dist: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh virtual environment with the wheel installed (``--no-deps``); its
    libraries are this environment's, through a ``.pth`` file."""
    where = tmp_path_factory.mktemp("venv") / "env"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(where)], check=True)
    python = where / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    (wheel,) = dist.glob("*.whl")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(python),
            "install",
            "-q",
            "--no-deps",
            "--no-index",
            str(wheel),
        ],
        check=True,
        timeout=300,
    )
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    (Path(site) / "_this_environment.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return where


def _script(venv: Path) -> str:
    return str(venv / ("Scripts/skidpc.exe" if os.name == "nt" else "bin/skidpc"))


def test_the_installed_wheel_runs_a_bundled_example(venv: Path, tmp_path: Path) -> None:
    shutil.copy(EXAMPLES / "cable_skidder.toml", tmp_path / "trail.toml")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    where = subprocess.run(
        [str(venv / "bin" / "python"), "-c", "import skidpc; print(skidpc.__file__)"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        check=True,
    ).stdout
    assert where.startswith(str(venv)), where  # the wheel's copy, not the checkout's
    done = subprocess.run(
        [_script(venv), "run", "trail.toml", "--format", "json"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=120,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["summary"]["turn_weight"] == 8000.0
    listing = subprocess.run(
        [_script(venv), "vehicles"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=120,
        check=False,
    )
    assert listing.returncode == 0 and "cable-skidder-jd-640-class" in listing.stdout


@pytest.fixture
def served(venv: Path, tmp_path: Path) -> Iterator[str]:
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    server = subprocess.Popen(
        [_script(venv), "serve", "--port", str(port)],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                urllib.request.urlopen(url + "/", timeout=5).read()
                break
            except OSError:
                if server.poll() is not None or time.monotonic() > deadline:
                    raise AssertionError(
                        server.stderr.read().decode() if server.stderr else ""
                    ) from None
                time.sleep(0.2)
        yield url
    finally:
        server.send_signal(signal.SIGINT)
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()


def test_the_installed_wheel_serves_the_page(served: str) -> None:
    def get(path: str) -> bytes:
        with urllib.request.urlopen(served + path, timeout=30) as response:
            assert response.status == 200, path
            return response.read()

    page = get("/").decode()
    assert "<html" in page.lower()
    assets = set(re.findall(r"/static/([\w.-]+)", page))
    assert {"app.js", "app.css"} <= assets
    # the chart library is loaded by app.js once the page is ready (not linked in the page)
    assert "/static/plotly.min.js" in get("/static/app.js").decode()
    assets.add("plotly.min.js")
    for name in sorted(assets):
        body = get(f"/static/{name}")
        source = ROOT / "src/skidpc/web/static" / name
        assert body == source.read_bytes() if source.is_file() else len(body) > 1000
    vehicles = json.loads(get("/api/vehicles"))
    assert "cable-skidder-jd-640-class" in json.dumps(vehicles)
