"""A trail's profile from a GPX track or a line on a DEM, and its ``[[segment]]`` tables.

The pipeline (``docs/terrain.md``): read the line → (on a DEM) reproject it to the
raster's CRS, densify it at the cell size and sample the elevations bilinearly →
horizontal distances on the WGS 84 ellipsoid (pyproj.Geod) → cut into segments → each
segment's slope distance, grade and soil. Internally metres; the tables are in the
requested units (US: ft, SI: m). The line runs from the loading point to the landing, so
a positive slope is adverse loaded (uphill towards the landing), as the contract's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from . import raster
from .errors import TerrainError
from .geometry import (
    FOOT,
    WGS84,
    FloatArray,
    cumulative,
    densify,
    drop_repeats,
    geodesic_distances,
    slope_distances,
    transform_xy,
)
from .options import check_numbers, field_range
from .segments import breaks_by_length, breaks_by_slope, segment_values
from .sources import Line, read_line

UnitSystem = Literal["us", "si"]

#: In length mode, a last piece shorter than this share of the segment length is joined
#: to the one before it (unless ``min_length`` says otherwise).
DEFAULT_REMAINDER_SHARE = 0.1


@dataclass(frozen=True)
class Profile:
    """Points along the trail from the loading point to the landing: ``lon``, ``lat``
    (WGS 84 degrees), ``h`` cumulative horizontal distance (m), ``z`` elevation (m) and
    ``along`` cumulative slope distance (m); ``source`` names the inputs."""

    lon: FloatArray
    lat: FloatArray
    h: FloatArray
    z: FloatArray
    source: str

    @property
    def along(self) -> FloatArray:
        return cumulative(slope_distances(np.diff(self.h), np.diff(self.z)))


def reversed_line(line: Line) -> Line:
    """The same line walked the other way (``--reverse``)."""
    return Line(line.x[::-1], line.y[::-1], line.z[::-1], line.crs, line.source)


def _profile(lon: FloatArray, lat: FloatArray, z: FloatArray, source: str) -> Profile:
    steps = geodesic_distances(lon, lat)
    lon, lat, z = drop_repeats(lon, lat, z, lengths=steps)
    if lon.size < 2:
        raise TerrainError(f"{source}: all points are at one place; a trail needs two or more")
    return Profile(lon, lat, cumulative(geodesic_distances(lon, lat)), z, source)


def profile_from_track(line: Line) -> Profile:
    """The profile of a track that carries its elevations (a GPX track, in metres):
    horizontal distances are geodesic between the track's own points."""
    if not line.has_elevations:
        missing = int(np.sum(~np.isfinite(line.z)))
        raise TerrainError(
            f"{line.source}: {missing} of {line.z.size} points have no elevation; "
            "give a DEM with --dem DEM.tif"
        )
    lon, lat = transform_xy(line.x, line.y, line.crs, WGS84, line.source)
    return _profile(lon, lat, line.z, line.source)


def profile_from_dem(line: Line, dem: Path, elevation_unit: str | None = None) -> Profile:
    """The profile of a line on a DEM: the line is reprojected to the DEM's CRS, densified
    at its cell size, and the elevations are sampled bilinearly (converted to metres by
    :func:`raster.elevation_factor`)."""
    with raster.open_raster(dem) as ds:
        x, y = transform_xy(line.x, line.y, line.crs, ds.crs, line.source)
        x, y = _densified(x, y, raster.cell_size(ds), f"{line.source} on {dem}")
        lon, lat = transform_xy(x, y, ds.crs, WGS84, str(dem))
        steps = geodesic_distances(lon, lat)
        lon, lat, x, y = drop_repeats(lon, lat, x, y, lengths=steps)
        if lon.size < 2:
            raise TerrainError(f"{line.source}: all points are at one place; a trail needs two")
        h = cumulative(geodesic_distances(lon, lat))
        z = raster.sample(ds, x, y, dem, along=h) * raster.elevation_factor(ds, elevation_unit)
    return Profile(lon, lat, h, z, f"{line.source} on {dem}")


#: Points of a line densified at a DEM's cell size, at most (a 100 km trail on 0.1 m cells).
MAX_DENSE_POINTS = 1_000_000


def _densified(
    x: FloatArray, y: FloatArray, cell: float, source: str
) -> tuple[FloatArray, FloatArray]:
    """:func:`densify` at the DEM's cell size, refused before any array is made when the
    cells are so small (or the line so long) that it would hold more than
    :data:`MAX_DENSE_POINTS` points."""
    length = float(np.sum(np.hypot(np.diff(x), np.diff(y))))
    points = length / cell if cell > 0 else math.inf
    if not math.isfinite(points) or points > MAX_DENSE_POINTS:
        raise TerrainError(
            f"{source}: the line is {length:.6g} and the DEM's cells {cell:.3g} in its CRS's "
            f"units: more than {MAX_DENSE_POINTS:,} points to sample; use a coarser DEM"
        )
    return densify(x, y, cell)


def sample_along(profile: Profile, path: Path) -> FloatArray:
    """A raster (band 1) sampled bilinearly at the profile's points, e.g. cone index."""
    with raster.open_raster(path) as ds:
        x, y = transform_xy(profile.lon, profile.lat, WGS84, ds.crs, str(path))
        return raster.sample(ds, x, y, path, along=profile.h)


def build_profile(
    *,
    gpx: Path | None = None,
    line: Path | None = None,
    dem: Path | None = None,
    reverse: bool = False,
    elevation_unit: str | None = None,
) -> Profile:
    """The profile from ``gpx`` (its own elevations, or the DEM's when ``dem`` is given)
    or from ``line`` (GeoJSON or GPX) on ``dem``; ``reverse`` walks it the other way."""
    if (gpx is None) == (line is None):
        raise TerrainError("give the trail as --gpx TRACK.gpx or as --dem DEM.tif --line LINE")
    path = gpx if gpx is not None else line
    assert path is not None
    trail = read_line(path, gpx=gpx is not None)
    if reverse:
        trail = reversed_line(trail)
    if dem is not None:
        return profile_from_dem(trail, dem, elevation_unit)
    if line is not None:
        raise TerrainError(f"{line}: --line needs the elevations of a DEM: add --dem DEM.tif")
    return profile_from_track(trail)


def segment_breaks(
    profile: Profile,
    scale: float,
    segment_length: float | None,
    slope_break: float | None,
    min_length: float | None,
) -> FloatArray:
    """Break positions (m along the ground) by length or by slope breaks; ``scale`` is
    metres per unit of the lengths given (0.3048 for feet)."""
    along = profile.along
    if (segment_length is None) == (slope_break is None):
        raise TerrainError(
            "choose how to cut the trail: --segment-length L, or --slope-break P --min-length L"
        )
    if min_length is not None and min_length < 0:
        raise TerrainError(f"--min-length {min_length}: must be >= 0")
    if segment_length is not None:
        if not (segment_length > 0 and segment_length * scale > 0):  # 5e-324 ft is 0 m
            raise TerrainError(f"--segment-length {segment_length}: must be > 0")
        least = DEFAULT_REMAINDER_SHARE * segment_length if min_length is None else min_length
        total = float(along[-1])
        _check_count(total / (segment_length * scale), profile.source)  # before any array
        return breaks_by_length(total, segment_length * scale, least * scale)
    assert slope_break is not None
    if not slope_break > 0:
        raise TerrainError(f"--slope-break {slope_break}: must be > 0 (percentage points)")
    if min_length is None or not min_length > 0:
        raise TerrainError("--slope-break needs --min-length L > 0, the shortest segment")
    return breaks_by_slope(along, profile.h, profile.z, slope_break, min_length * scale)


def segments_of(
    profile: Profile,
    *,
    units: UnitSystem = "us",
    segment_length: float | None = None,
    slope_break: float | None = None,
    min_length: float | None = None,
    cone_index: float | None = None,
    cone_index_raster: Path | None = None,
    soil: str | None = None,
    traffic: str | None = None,
    slash: float | None = None,
    max_rut_depth: float | None = None,
    digits: int | None = 2,
) -> list[dict[str, Any]]:
    """``[[segment]]`` tables of a profile. Lengths (``segment_length``, ``min_length``
    and the tables' ``distance``) are in ft (``units="us"``) or m (``"si"``); the cone
    index (given, or the raster's values) in psi or kPa, slash in tons/acre or t/ha and
    ``max_rut_depth`` in in or cm, as the scenario's units. ``digits`` rounds the numbers
    (None keeps them exact). A number that is not finite or outside its range
    (:mod:`.options`: the scenario's for its segment field; a segment length of at least
    1 ft or 0.3 m) is refused, naming the option."""
    scale = FOOT if units == "us" else 1.0
    if (cone_index is None) == (cone_index_raster is None):
        raise TerrainError("give the soil strength: --cone-index X or --cone-index-raster CI.tif")
    numbers = {
        "segment_length": segment_length,
        "slope_break": slope_break,
        "min_length": min_length,
        "cone_index": cone_index,
        "slash": slash,
        "max_rut_depth": max_rut_depth,
    }
    check_numbers(numbers, units)
    breaks = segment_breaks(profile, scale, segment_length, slope_break, min_length)
    _check_count(breaks.size - 1, profile.source)
    ci_values = sample_along(profile, cone_index_raster) if cone_index_raster else None
    distance, slope, ci = segment_values(profile.along, profile.h, profile.z, breaks, ci_values)
    _check_slopes(slope, profile.source)
    rnd = (lambda v: float(v)) if digits is None else (lambda v: round(float(v), digits))
    extra = {"soil": soil, "traffic": traffic, "slash": slash, "max_rut_depth": max_rut_depth}
    ci_range, longest = field_range("cone_index", units), field_range("distance", units)
    tables = []
    for i in range(distance.size):
        ci_i = cone_index if ci is None else rnd(ci[i])
        if ci_i is None or ci_i not in ci_range:
            raise TerrainError(
                f"{cone_index_raster}: cone index {ci_i} on segment {i + 1}; it "
                f"{ci_range.allowed()}"
            )
        if not rnd(distance[i] / scale) > 0:
            raise TerrainError(
                f"{profile.source}: segment {i + 1} is shorter than the numbers written "
                "can show; give a longer --segment-length or --min-length"
            )
        if rnd(distance[i] / scale) > longest.high:
            raise TerrainError(
                f"{profile.source}: segment {i + 1} is {rnd(distance[i] / scale):,} "
                f"{longest.unit} long; a scenario's segment is at most {longest.high:,.6g} "
                f"{longest.unit}: give a shorter --segment-length (or --min-length)"
            )
        row: dict[str, Any] = {
            "distance": rnd(distance[i] / scale),
            "slope": rnd(slope[i]) + 0.0,  # + 0.0: no -0.0 in the file
            "cone_index": ci_i,
        }
        row.update({k: v for k, v in extra.items() if v is not None})
        tables.append(row)
    return tables


def _check_count(count: float, source: str) -> None:
    """Refuse a cut into more segments than a scenario may hold (or a trail of no finite
    length), before the segments are made."""
    from ..scenario.schema import MAX_SEGMENTS

    if not math.isfinite(count):
        raise TerrainError(f"{source}: the trail's length is not a finite number")
    if count > MAX_SEGMENTS:
        shown = f"{math.ceil(count):,}" if count < 1e12 else f"{count:.3g}"
        raise TerrainError(
            f"{source}: the trail cuts into {shown} segments, more than a "
            f"scenario may hold ({MAX_SEGMENTS:,}); give a longer --segment-length or "
            "--min-length"
        )


def _check_slopes(slope: FloatArray, source: str) -> None:
    steep = np.flatnonzero(np.abs(slope) > 100.0)
    if steep.size:
        i = int(steep[0])
        raise TerrainError(
            f"{source}: segment {i + 1} has a slope of {slope[i]:.1f} %, outside the "
            "scenario's [-100, 100]; use longer segments (--segment-length or --min-length)"
        )


def profile_segments(
    *,
    gpx: Path | None = None,
    line: Path | None = None,
    dem: Path | None = None,
    reverse: bool = False,
    elevation_unit: str | None = None,
    **options: Any,
) -> list[dict[str, Any]]:
    """``[[segment]]`` tables of a trail: :func:`build_profile` then :func:`segments_of`
    (whose keyword arguments ``options`` are). Raises :class:`TerrainError` only."""
    profile = build_profile(
        gpx=gpx, line=line, dem=dem, reverse=reverse, elevation_unit=elevation_unit
    )
    return segments_of(profile, **options)
