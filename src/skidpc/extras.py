"""The optional extras of the package, and the one-line message when one is missing.

``pip install skidpc`` installs the core (the library and the command line); each extra
adds the libraries of one group of commands (``pyproject.toml``). A command that needs
a library of a missing extra stops with :func:`missing_extra_message`'s line and exit
status 2 (:func:`skidpc.cli.main`).
"""

from __future__ import annotations

#: Top-level module → the extra that installs it.
EXTRAS: dict[str, str] = {
    "fastapi": "web",
    "starlette": "web",
    "anyio": "web",  # starlette's, imported by the app for its worker threads
    "uvicorn": "web",
    "httptools": "web",
    "uvloop": "web",
    "plotly": "web",
    "multipart": "web",
    "python_multipart": "web",
    "gpxpy": "geo",
    "pyproj": "geo",
    "shapely": "geo",
    "rasterio": "geo",
    "affine": "geo",  # rasterio's
    "SALib": "uncertainty",
    "dask": "dask",
    "distributed": "dask",
    "pyarrow": "dask",
    "openpyxl": "excel",
    "matplotlib": "plot",
}


def require(module: str) -> None:
    """Raise the ImportError of a missing ``module`` (an extra's) before any work that
    needs it is done, without importing it (:func:`importlib.util.find_spec`)."""
    from importlib.util import find_spec

    if find_spec(module) is None:
        raise ImportError(f"No module named {module!r}", name=module)


def extra_for(error: ImportError) -> str | None:
    """The extra that installs the module ``error`` could not import (None: not one of
    an extra's modules)."""
    name = getattr(error, "name", None) or ""
    return EXTRAS.get(name.split(".")[0])


def missing_extra_message(error: ImportError, command: str = "") -> str | None:
    """One line naming the extra to install, or None when ``error`` is not an extra's."""
    extra = extra_for(error)
    if extra is None:
        return None
    module = (error.name or "").split(".")[0]
    what = f"skidpc {command}" if command else "this command"
    return (
        f"{what} needs the [{extra}] extra ({module} is not installed): "
        f"pip install 'skidpc[{extra}]'"
    )
