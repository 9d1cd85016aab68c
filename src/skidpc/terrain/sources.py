"""Reading trails: GPX tracks (gpxpy) and GeoJSON lines, as coordinate arrays.

Every problem is a :class:`TerrainError` naming the file. Coordinates come out as the
file gives them: GPX in WGS 84 degrees with elevations in metres (GPX 1.1), GeoJSON in
WGS 84 degrees (RFC 7946) unless the file carries a legacy ``crs`` member.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import TerrainError, clipped, first_line
from .geometry import WGS84, FloatArray


@dataclass(frozen=True)
class Line:
    """A trail as read: x (easting or longitude), y, z (elevation, m; NaN where the file
    has none) and the CRS of x, y. ``source`` names the file in messages."""

    x: FloatArray
    y: FloatArray
    z: FloatArray
    crs: Any
    source: str

    @property
    def has_elevations(self) -> bool:
        return bool(np.all(np.isfinite(self.z)))


def read_text(path: Path) -> str:
    if not path.exists():
        raise TerrainError(f"{path}: file not found")
    if path.is_dir():
        raise TerrainError(f"{path}: is a folder, not a file")
    try:
        return path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise TerrainError(f"{path}: cannot be read as UTF-8 text ({first_line(exc)})") from None


def read_line(path: Path, gpx: bool = False) -> Line:
    """A GPX (``gpx`` true, or a ``.gpx`` name) or GeoJSON (any other name) file as a
    :class:`Line`."""
    text = read_text(path)
    if gpx or path.suffix.lower() == ".gpx":
        return parse_gpx(text, str(path))
    return parse_geojson(text, str(path))


def parse_gpx(text: str, source: str) -> Line:
    """The points of the file's one track (its segments joined in order), or of its one
    route when it has no track. Several tracks are refused: say which by giving a file
    with one."""
    import gpxpy
    import gpxpy.gpx

    try:
        gpx = gpxpy.parse(text)
    except (gpxpy.gpx.GPXException, ValueError) as exc:
        raise TerrainError(f"{source}: not a GPX file ({first_line(exc)})") from None
    if len(gpx.tracks) > 1:
        raise TerrainError(f"{source}: has {len(gpx.tracks)} tracks; give a file with one")
    if gpx.tracks:
        points: list[Any] = [p for seg in gpx.tracks[0].segments for p in seg.points]
    elif len(gpx.routes) == 1:
        points = list(gpx.routes[0].points)
    else:
        raise TerrainError(f"{source}: has no track (or a single route) to follow")
    lon = np.array([p.longitude for p in points], dtype=float)
    lat = np.array([p.latitude for p in points], dtype=float)
    ele = np.array([np.nan if p.elevation is None else p.elevation for p in points], float)
    return _checked(Line(lon, lat, ele, WGS84, source))


def parse_geojson(text: str, source: str) -> Line:
    """One LineString (a geometry, a Feature, or a FeatureCollection with one line
    feature; a MultiLineString of one part). A z coordinate is kept as the elevation."""
    try:
        # integers read as floats: one of 5,000 digits is then inf (a coordinate refused
        # as not finite), not the ValueError of int's 4,300-digit limit
        data = json.loads(text, parse_int=float)
    except json.JSONDecodeError as exc:
        raise TerrainError(
            f"{source}: not valid GeoJSON ({clipped(exc.msg)}, line {exc.lineno})"
        ) from None
    except ValueError as exc:
        raise TerrainError(f"{source}: not valid GeoJSON ({first_line(exc)})") from None
    except RecursionError:
        raise TerrainError(
            f"{source}: not GeoJSON: its arrays or objects nest too deeply"
        ) from None
    geometry = _one_line(data, source)
    try:
        coords = np.array(geometry["coordinates"], dtype=float)
    except (KeyError, TypeError, ValueError):
        raise TerrainError(
            f"{source}: the line's coordinates are not a list of positions"
        ) from None
    if geometry.get("type") == "MultiLineString":
        if coords.ndim != 3 or coords.shape[0] != 1:
            raise TerrainError(f"{source}: a MultiLineString of one part only is taken")
        coords = coords[0]
    if coords.ndim != 2 or coords.shape[1] not in (2, 3):
        raise TerrainError(f"{source}: the line's coordinates are not [x, y] or [x, y, z]")
    z = coords[:, 2] if coords.shape[1] == 3 else np.full(len(coords), np.nan)
    return _checked(Line(coords[:, 0], coords[:, 1], z, geojson_crs(data, source), source))


def _one_line(data: Any, source: str) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise TerrainError(f"{source}: not a GeoJSON object")
    kind = data.get("type")
    if kind == "FeatureCollection":
        lines = [
            f["geometry"]
            for f in data.get("features") or []
            if isinstance(f, dict)
            and isinstance(f.get("geometry"), dict)
            and f["geometry"].get("type") in ("LineString", "MultiLineString")
        ]
        if len(lines) != 1:
            raise TerrainError(f"{source}: has {len(lines)} line features; give a file with one")
        return dict(lines[0])
    if kind == "Feature":
        return _one_line(data.get("geometry"), source)
    if kind in ("LineString", "MultiLineString"):
        return data
    raise TerrainError(
        f"{source}: a {clipped(str(kind)) if kind else 'untyped'} object, not a LineString"
    )


def geojson_crs(data: Mapping[str, Any], source: str) -> Any:
    """RFC 7946 says WGS 84; the 2008 format's ``crs`` member is honoured when present."""
    crs = data.get("crs")
    if crs is None:
        return WGS84
    try:
        return str(crs["properties"]["name"])
    except (KeyError, TypeError):
        raise TerrainError(f"{source}: a crs member without properties.name") from None


def _checked(line: Line) -> Line:
    bad = np.flatnonzero(~(np.isfinite(line.x) & np.isfinite(line.y)))
    if bad.size:
        i = int(bad[0])
        raise TerrainError(
            f"{line.source}: a coordinate is not a finite number (point {i + 1}: "
            f"{float(line.x[i]):.6g}, {float(line.y[i]):.6g}); coordinates are finite numbers "
            "(a number too large for a float, e.g. of over 308 digits, is not)"
        )
    if line.x.size < 2:
        raise TerrainError(
            f"{line.source}: has {line.x.size} point{'s' if line.x.size != 1 else ''}; "
            "a trail needs at least two"
        )
    return line
