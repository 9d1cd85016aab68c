"""The repository keeps its promises: the README's commands, CI, no machine paths."""

from __future__ import annotations

import re
import subprocess

from .conftest import ROOT


def quick_start_commands() -> list[str]:
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```sh\n(.+?)\n```", section)


def test_readme_has_exactly_two_quick_start_commands() -> None:
    commands = quick_start_commands()
    assert len(commands) == 2
    assert commands[0].startswith("python3 -m venv .venv")
    assert "skidpc " in commands[0]
    assert "pytest" in commands[1] and "mypy" in commands[1] and "ruff check" in commands[1]


def test_ci_runs_the_readme_test_command_exactly() -> None:
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()
    assert ci[-1] == quick_start_commands()[1]


def test_no_path_of_this_machine_in_tracked_files() -> None:
    files = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    # Built from parts so that this file does not match itself.
    pattern = re.compile(
        "|".join(["/" + "work/", "/" + "root/", "/" + r"home/\w+", "/tmp/" + "pytest"])
    )
    offenders = []
    for name in files:
        path = ROOT / name
        if path.suffix in {".xlsx", ".png", ".pdf"} or not path.is_file():
            continue
        text = path.read_text(encoding="utf-8", errors="ignore")
        if pattern.search(text):
            offenders.append(name)
    assert offenders == []


def test_user_guide_lists_every_catalogue_machine() -> None:
    from skidpc.catalogue import load_catalogue

    text = (ROOT / "docs" / "catalogue.md").read_text()
    missing = [name for name in load_catalogue() if f"`{name}`" not in text]
    assert missing == []


def test_user_guide_explains_every_diagnostic_code() -> None:
    from skidpc.analysis import tracked, wheeled

    codes = (
        {c.code for c in wheeled.CHECKS}
        | {c.code for c in tracked.CHECKS}
        | {"rut_exceeds_clearance", "rut_cone_index_out_of_range", "rut_slash_out_of_range"}
    )
    text = (ROOT / "docs" / "diagnostics.md").read_text()
    assert sorted(c for c in codes if f"`{c}`" not in text) == []


def test_every_python_name_in_the_guide_exists() -> None:
    """Names like ``skidpc.models.tires.rated_tire_load`` in docs/ must resolve."""
    import importlib

    missing = []
    for page in sorted((ROOT / "docs").glob("*.md")):
        for name in sorted(
            set(re.findall(r"skidpc(?:\.[A-Za-z_][A-Za-z_0-9]*)+", page.read_text()))
        ):
            parts = name.split(".")
            for cut in range(len(parts), 0, -1):
                try:
                    obj: object = importlib.import_module(".".join(parts[:cut]))
                except ImportError:
                    continue
                try:
                    for attr in parts[cut:]:
                        obj = getattr(obj, attr)
                except AttributeError:
                    missing.append(f"{page.name}: {name}")
                break
            else:
                missing.append(f"{page.name}: {name}")
    assert missing == []


def test_modules_and_functions_stay_small() -> None:
    # The project's size rules for src/skidpc: no module over 600 lines, no function over
    # 80 lines (definition line to the end of its body, docstring included).
    import ast

    too_big = []
    for path in sorted((ROOT / "src" / "skidpc").rglob("*.py")):
        text = path.read_text()
        name = path.relative_to(ROOT)
        if len(text.splitlines()) > 600:
            too_big.append(f"{name}: {len(text.splitlines())} lines")
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > 80:
                    too_big.append(f"{name}:{node.lineno} {node.name}: {length} lines")
    assert too_big == []


def test_page_scripts_stay_small_and_are_all_loaded() -> None:
    # The same rule for the page's JavaScript (issue 22): no file over 600 lines, and every
    # file is loaded: index.html names its scripts (app.js as the entry ES module), each
    # module is imported by a script the page loads, and the server serves each one.
    from skidpc.web.app import ASSETS

    static = ROOT / "src" / "skidpc" / "web" / "static"
    too_big = [
        f"{path.relative_to(static)}: {n} lines"
        for path in sorted(static.rglob("*.js"))
        if (n := len(path.read_text(encoding="utf-8").splitlines())) > 600
    ]
    assert too_big == []
    scripts = {path.name: path.read_text(encoding="utf-8") for path in static.glob("*.js")}
    html = (static / "index.html").read_text(encoding="utf-8")
    tags = re.findall(r"<script\b([^>]*)>", html)
    assert any('type="module"' in t and 'src="/static/app.js"' in t for t in tags)
    loaded = {m for t in tags for m in re.findall(r'src="/static/([\w.-]+\.js)"', t)}
    todo = list(loaded)
    while todo:
        text = scripts[todo.pop()]
        for name in re.findall(r'^(?:import|export)\b[^;]*?\bfrom "\./([\w.-]+\.js)";', text, re.M):
            assert name in scripts, name
            if name not in loaded:
                loaded.add(name)
                todo.append(name)
    assert sorted(set(scripts) - loaded) == []
    assert sorted(n for n in scripts if ASSETS.get(n) != "text/javascript") == []
