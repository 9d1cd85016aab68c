"""Vector inputs: GeoJSON boundaries, exclusions and units, and landing coordinates.

GeoJSON coordinates are WGS 84 longitudes and latitudes (RFC 7946) unless the file has the
2008 format's ``crs`` member, which is honoured (as :mod:`skidpc.terrain` does for lines).
Everything is transformed to the DEM's CRS with pyproj; shapely holds the geometries.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import PlanError

WGS84 = "EPSG:4326"


@dataclass(frozen=True)
class Feature:
    """One GeoJSON feature: its properties, its geometry (a GeoJSON mapping) and the CRS
    its coordinates are in."""

    properties: dict[str, Any]
    geometry: dict[str, Any]
    crs: str


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip() or type(exc).__name__
    return text.splitlines()[0]


def read_features(path: Path) -> list[Feature]:
    """The features of a GeoJSON file (a geometry, a Feature or a FeatureCollection);
    :class:`PlanError` naming the file when it is missing, not JSON or holds no geometry."""
    if not path.is_file():
        raise PlanError(f"{path}: file not found")
    try:
        data = json.loads(path.read_text(encoding="utf-8-sig"))  # a byte-order mark passed over
    except (OSError, UnicodeDecodeError) as exc:
        raise PlanError(f"{path}: cannot read ({_first_line(exc)})") from None
    except json.JSONDecodeError as exc:
        raise PlanError(f"{path}: not valid GeoJSON ({exc.msg}, line {exc.lineno})") from None
    return features_of(data, str(path))


def features_of(data: Any, source: str) -> list[Feature]:
    """The features of parsed GeoJSON (see :func:`read_features`)."""
    if not isinstance(data, Mapping):
        raise PlanError(f"{source}: not a GeoJSON object")
    crs = _crs_member(data, source)
    kind = data.get("type")
    if kind == "FeatureCollection":
        items = data.get("features")
        if not isinstance(items, list):
            raise PlanError(f"{source}: a FeatureCollection without a features list")
    elif kind == "Feature":
        items = [data]
    else:
        items = [{"type": "Feature", "properties": {}, "geometry": data}]
    out = []
    for item in items:
        geometry = item.get("geometry") if isinstance(item, Mapping) else None
        if not isinstance(geometry, Mapping) or "type" not in geometry:
            raise PlanError(f"{source}: a feature without a geometry")
        props = item.get("properties") or {}
        out.append(Feature(dict(props), dict(geometry), crs))
    if not out:
        raise PlanError(f"{source}: has no features")
    return out


def _crs_member(data: Mapping[str, Any], source: str) -> str:
    """The GeoJSON's CRS, as :func:`skidpc.terrain.sources.geojson_crs` reads it."""
    from ..terrain import TerrainError
    from ..terrain.sources import geojson_crs

    try:
        return str(geojson_crs(data, source))
    except TerrainError as exc:
        raise PlanError(str(exc)) from None


def transformer(source_crs: Any, target_crs: Any, source: str) -> Any:
    """A pyproj transformer (x, y order) or :class:`PlanError` naming ``source``."""
    from pyproj import CRS, Transformer
    from pyproj.exceptions import CRSError, ProjError

    try:
        return Transformer.from_crs(
            CRS.from_user_input(source_crs), CRS.from_user_input(target_crs), always_xy=True
        )
    except (CRSError, ProjError) as exc:
        raise PlanError(
            f"{source}: cannot transform from {source_crs} to the DEM's CRS ({_first_line(exc)})"
        ) from None


def geometry_in(feature: Feature, target_crs: Any, source: str) -> Any:
    """The feature's shapely geometry in ``target_crs``."""
    import shapely
    from shapely.geometry import shape

    try:
        geom = shape(feature.geometry)
    except (ValueError, TypeError, AttributeError, KeyError, shapely.errors.GEOSException) as exc:
        raise PlanError(f"{source}: not a valid geometry ({_first_line(exc)})") from None
    if geom.is_empty:
        raise PlanError(f"{source}: an empty geometry")
    t = transformer(feature.crs, target_crs, source)
    if t.source_crs == t.target_crs:
        return geom
    return shapely.transform(geom, lambda xy: _transform_xy(t, xy))


def _transform_xy(t: Any, xy: Any) -> Any:
    import numpy as np

    x, y = t.transform(xy[:, 0], xy[:, 1])
    return np.column_stack([x, y])


def read_geometry(source: Path | Mapping[str, Any], target_crs: Any) -> Any:
    """The union of every feature of a GeoJSON file (or parsed GeoJSON mapping) in
    ``target_crs``, as one shapely geometry."""
    import shapely

    name = str(source) if isinstance(source, Path) else "boundary"
    features = read_features(source) if isinstance(source, Path) else features_of(source, name)
    return shapely.union_all([geometry_in(f, target_crs, name) for f in features])


def parse_landing(text: str) -> tuple[float, float]:
    """``"X,Y"`` as two floats; :class:`PlanError` quoting the option otherwise."""
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        x, y = float(parts[0]), float(parts[1])
    except ValueError:
        raise PlanError(f"--landing {text}: give X,Y (two numbers)") from None
    if not all(map(_finite, (x, y))):
        raise PlanError(f"--landing {text}: give X,Y (two finite numbers)")
    return x, y


def _finite(v: float) -> bool:
    return v == v and abs(v) != float("inf")


def landings_in(
    points: Sequence[tuple[float, float]], landing_crs: Any, dem_crs: Any
) -> list[tuple[float, float]]:
    """The landings' coordinates in the DEM's CRS (``landing_crs`` None: already there)."""
    if landing_crs is None:
        return [(float(x), float(y)) for x, y in points]
    t = transformer(landing_crs, dem_crs, f"--landing-crs {landing_crs}")
    out = []
    for x, y in points:
        tx, ty = t.transform(x, y)
        if not (_finite(tx) and _finite(ty)):
            raise PlanError(f"--landing {x},{y}: cannot be placed in the DEM's CRS")
        out.append((float(tx), float(ty)))
    return out
