"""The request handling of ``POST /api/profile``, without the web framework.

The web app receives a multipart form: a GPX track, or a GeoJSON (or GPX) line with a
GeoTIFF DEM, optionally a cone index raster, and the options of ``skidpc profile``. It
passes the files' names and bytes and the form's other fields to
:func:`profile_from_upload`, which returns the JSON answer (segments for the profile
table and the elevation profile for the page's chart) or raises :class:`TerrainError`
with a one-line message naming the uploaded file (the endpoint's 422).
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import TerrainError, shown
from .geometry import FOOT
from .options import check_numbers
from .profile import Profile, build_profile, segments_of

#: The upload fields that are files, as the command's options name them.
FILE_FIELDS = ("gpx", "line", "dem", "cone_index_raster")
#: Default names of the uploaded files (the parser follows the suffix: .gpx or GeoJSON).
DEFAULT_NAMES = {
    "gpx": "trail.gpx",
    "line": "trail.geojson",
    "dem": "dem.tif",
    "cone_index_raster": "cone_index.tif",
}
NUMBERS = ("segment_length", "slope_break", "min_length", "cone_index", "slash", "max_rut_depth")
CHOICES: dict[str, tuple[str, ...]] = {
    "units": ("us", "si"),
    "soil": ("fine", "coarse"),
    "traffic": ("single", "multiple"),
    "elevation_unit": ("m", "ft"),
}
#: Points of the elevation profile returned for the chart, at most.
MAX_PROFILE_POINTS = 2000


def _number(name: str, value: Any) -> float | None:
    if value is None or value == "":
        return None
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise TerrainError(f"{name} = {shown(value)}: not a number") from None
    except OverflowError:  # an int of more digits than a float holds
        number = math.inf
    if not math.isfinite(number):
        raise TerrainError(f"{name} = {shown(value)}: not a finite number")
    return number


def _choice(name: str, value: Any) -> str | None:
    if value is None or value == "":
        return None
    if value not in CHOICES[name]:
        raise TerrainError(f"{name} = {shown(value)}: allowed: {', '.join(CHOICES[name])}")
    return str(value)


def _flag(value: Any) -> bool:
    if isinstance(value, str):
        return value.strip().lower() in ("1", "true", "on", "yes")
    return bool(value)


def parse_options(form: Mapping[str, Any]) -> dict[str, Any]:
    """The form's fields as :func:`segments_of`'s keyword arguments (plus ``reverse`` and
    ``elevation_unit``): numbers from numbers or numeric text, choices checked; an
    unknown field is refused, naming it."""
    known = {*NUMBERS, *CHOICES, "reverse"}
    unknown = sorted(set(form) - known)
    if unknown:
        raise TerrainError(
            f"unknown field {shown(unknown[0])}; allowed: {', '.join(sorted(known))}"
        )
    options: dict[str, Any] = {n: _number(n, form.get(n)) for n in NUMBERS}
    options.update({n: _choice(n, form.get(n)) for n in CHOICES})
    options["units"] = options["units"] or "us"
    numbers = {n: options[n] for n in NUMBERS}
    check_numbers(numbers, options["units"], lambda n, v: f"{n} = {shown(v)}", form)
    options["reverse"] = _flag(form.get("reverse", False))
    return options


def _save(folder: Path, files: Mapping[str, tuple[str | None, bytes]]) -> dict[str, Path]:
    unknown = sorted(set(files) - set(FILE_FIELDS))
    if unknown:
        raise TerrainError(
            f"unknown file field {shown(unknown[0])}; allowed: {', '.join(FILE_FIELDS)}"
        )
    paths: dict[str, Path] = {}
    for field, (name, content) in files.items():
        sub = folder / field  # one folder per field: two uploads may share a name
        sub.mkdir()
        paths[field] = sub / stored_name(field, name)
        paths[field].write_bytes(content)
    return paths


#: Characters of an uploaded file's name kept as the stored file's name, at most.
MAX_NAME_CHARS = 100


def stored_name(field: str, name: str | None) -> str:
    """The uploaded file's own name (its last part) when it can name a file here: not
    empty, ``.`` or ``..``, without a NUL or a backslash, at most :data:`MAX_NAME_CHARS`
    characters; else the field's default name with the upload's suffix (the parser
    follows the suffix)."""
    base = Path(name or "").name
    usable = base not in ("", ".", "..") and len(base) <= MAX_NAME_CHARS
    if usable and "\x00" not in base and "\\" not in base:
        return base
    default = Path(DEFAULT_NAMES[field])
    suffix = Path(base[-20:]).suffix if base and "\x00" not in base else ""
    return default.stem + (suffix if suffix.isascii() and suffix[1:].isalnum() else default.suffix)


def elevation_profile(
    profile: Profile, units: str, max_points: int = MAX_PROFILE_POINTS
) -> dict[str, list[float]]:
    """Horizontal distance and elevation (ft or m) of the profile's points for a chart,
    thinned evenly to at most ``max_points`` (the first and last are always kept)."""
    scale = FOOT if units == "us" else 1.0
    n = profile.h.size
    idx = np.unique(np.linspace(0, n - 1, min(n, max_points)).round().astype(int))
    return {
        "horizontal": [round(float(v) / scale, 2) for v in profile.h[idx]],
        "elevation": [round(float(v) / scale, 2) for v in profile.z[idx]],
    }


def profile_from_upload(
    files: Mapping[str, tuple[str | None, bytes]], form: Mapping[str, Any]
) -> dict[str, Any]:
    """The answer of ``POST /api/profile``.

    ``files``: field → (the uploaded file's name, its bytes), fields ``gpx``, or ``line``
    and ``dem``, and optionally ``cone_index_raster``; ``form``: the other fields, named as
    the command's options with underscores (``units``, ``segment_length`` or
    ``slope_break`` with ``min_length``, ``cone_index``, ``soil``, ``traffic``, ``slash``,
    ``max_rut_depth``, ``reverse``, ``elevation_unit``). Returns ``{"units", "segments"
    (the [[segment]] tables), "total_distance", "profile": {"horizontal", "elevation"}}``
    in ft (US) or m (SI). Raises :class:`TerrainError` with messages that name the
    uploaded files by their own names (never a temporary path).
    """
    options = parse_options(form)
    with tempfile.TemporaryDirectory(prefix="skidpc-profile-") as tmp:
        try:
            paths = _save(Path(tmp), files)
            profile = build_profile(
                gpx=paths.get("gpx"),
                line=paths.get("line"),
                dem=paths.get("dem"),
                reverse=options.pop("reverse"),
                elevation_unit=options.pop("elevation_unit"),
            )
            segments = segments_of(
                profile, cone_index_raster=paths.get("cone_index_raster"), **options
            )
        except TerrainError as exc:
            raise TerrainError(_without_folder(str(exc), Path(tmp))) from None
    return {
        "units": options["units"],
        "segments": segments,
        "total_distance": round(sum(s["distance"] for s in segments), 2),
        "profile": elevation_profile(profile, options["units"]),
    }


def _without_folder(message: str, folder: Path) -> str:
    for field in FILE_FIELDS:
        message = message.replace(f"{folder / field}{os.sep}", "")
    return message.replace(f"{folder}{os.sep}", "")
