"""``skidpc profile`` and :mod:`skidpc.terrain` on inputs the tests make in ``tmp_path``.

The DEMs are planes and ridges in UTM zone 10N (EPSG:32610), so every slope is known in
closed form; the lines are GeoJSON in WGS 84 (EPSG:4326), so the reprojection is used.
Horizontal distances are geodesic (WGS 84 ellipsoid), and a UTM grid distance is the
ground distance times the point scale factor k (0.9996 on the central meridian), so a
grid gradient g is a ground slope g·k: the tests use k from pyproj where it matters.
"""

from __future__ import annotations

import json
import math
import tomllib
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from skidpc.cli import app
from skidpc.terrain import TerrainError, build_profile, profile_from_upload, profile_segments
from skidpc.terrain.geometry import densify, geodesic_distances, slope_distances, slopes_percent
from skidpc.terrain.raster import bilinear
from skidpc.terrain.segments import breaks_by_length, breaks_by_slope, segment_values

from .conftest import EXAMPLES

runner = CliRunner()

UTM = "EPSG:32610"  # UTM zone 10N, central meridian 123° W
X0, Y_TOP, CELL, N = 500_000.0, 4_500_000.0, 5.0, 200  # a 1 km square of 5 m cells
A, B = 0.08, 0.06  # the plane z = 100 + A·(x − X0) + B·(y − (Y_TOP − 1000)), per metre


# --- making the inputs ------------------------------------------------------------------


def write_raster(
    path: Path, z_of: Any, nodata: float | None = None, crs: str | None = UTM, grid: Any = None
) -> Path:
    """A GeoTIFF of N × N cells (5 m in UTM unless ``grid``, an affine transform, says
    otherwise) whose values are z_of(x, y) at the cell centres."""
    import rasterio
    from affine import Affine

    grid = grid or Affine(CELL, 0.0, X0, 0.0, -CELL, Y_TOP)
    cols, rows = np.meshgrid(np.arange(N) + 0.5, np.arange(N) + 0.5)
    values = np.asarray(z_of(grid.c + cols * grid.a, grid.f + rows * grid.e), dtype="float64")
    profile: dict[str, Any] = {"driver": "GTiff", "height": N, "width": N, "count": 1}
    profile.update(dtype="float64", transform=grid, crs=crs, nodata=nodata)
    with rasterio.open(path, "w", **profile) as ds:
        ds.write(values, 1)
    return path


def plane(x: Any, y: Any) -> Any:
    return 100.0 + A * (x - X0) + B * (y - (Y_TOP - 1000.0))


def lonlat(x: float, y: float) -> tuple[float, float]:
    from pyproj import Transformer

    lon, lat = Transformer.from_crs(UTM, "EPSG:4326", always_xy=True).transform(x, y)
    return float(lon), float(lat)


def write_line(path: Path, points_utm: list[tuple[float, float]], crs: str | None = None) -> Path:
    """A GeoJSON Feature with a LineString through the UTM points, written in WGS 84."""
    coords = [list(lonlat(x, y)) for x, y in points_utm]
    data: dict[str, Any] = {
        "type": "Feature",
        "properties": {},
        "geometry": {"type": "LineString", "coordinates": coords},
    }
    if crs is not None:  # the 2008 format's crs member
        data = {**data, "crs": {"type": "name", "properties": {"name": crs}}}
        data["geometry"]["coordinates"] = [list(p) for p in points_utm]
    path.write_text(json.dumps(data))
    return path


def write_gpx(path: Path, points: list[tuple[float, float, float | None]]) -> Path:
    """A GPX 1.1 track of (lon, lat, elevation or None) points."""
    tag = '<trkpt lat="{1}" lon="{0}">{2}</trkpt>'
    pts = "".join(tag.format(x, y, "" if e is None else f"<ele>{e}</ele>") for x, y, e in points)
    path.write_text(
        '<?xml version="1.0"?><gpx version="1.1" creator="test" '
        'xmlns="http://www.topografix.com/GPX/1/1">'
        f"<trk><name>t</name><trkseg>{pts}</trkseg></trk></gpx>"
    )
    return path


def scale_factor(x: float, y: float) -> float:
    """UTM point scale factor k at (x, y), from pyproj."""
    from pyproj import Proj

    lon, lat = lonlat(x, y)
    return float(Proj(UTM).get_factors(lon, lat).meridional_scale)


def invoke(*args: str | Path) -> Any:
    return runner.invoke(app, [str(a) for a in args])


def profile(words: str, **files: Path) -> Any:
    """``skidpc profile WORDS --NAME FILE ...``: keyword ``o`` is ``-o``, and the others
    are options with dashes (``cone_index_raster=`` → ``--cone-index-raster``)."""
    named = [
        [f"-{k}" if len(k) == 1 else f"--{k.replace('_', '-')}", str(v)] for k, v in files.items()
    ]
    return invoke("profile", *words.split(), *[a for pair in named for a in pair])


def si(**kw: Any) -> list[dict[str, Any]]:
    """``profile_segments`` in SI, unrounded, cone index 700 kPa unless told."""
    return profile_segments(**{"units": "si", "cone_index": 700.0, "digits": None, **kw})


def toml_segments(text: str) -> list[dict[str, Any]]:
    segments: list[dict[str, Any]] = tomllib.loads(text)["segment"]
    return segments


# --- pure functions ---------------------------------------------------------------------


def test_slopes_and_slope_distances() -> None:
    # 3-4-5: 40 m horizontal, 30 m rise → 75 %, 50 m along the ground; falling → −75 %
    assert slopes_percent([40.0, 40.0], [30.0, -30.0]).tolist() == [75.0, -75.0]
    assert slope_distances([40.0], [30.0]).tolist() == [50.0]


def test_geodesic_distance_of_one_degree_of_the_equator() -> None:
    # on the equator the geodesic is the equator: a·π/180 = 6378137·π/180 = 111319.49 m
    assert geodesic_distances([0.0, 1.0], [0.0, 0.0])[0] == pytest.approx(111_319.4908, abs=1e-3)


def test_densify_keeps_the_vertices_and_steps_no_longer_than_asked() -> None:
    x, y = densify([0.0, 10.0, 10.0], [0.0, 0.0, 3.0], 4.0)
    # 10 m in 3 equal steps of 3.33 m, then 3 m in one step
    assert x.tolist() == pytest.approx([0.0, 10 / 3, 20 / 3, 10.0, 10.0])
    assert y.tolist() == pytest.approx([0.0, 0.0, 0.0, 0.0, 3.0])


def test_bilinear_is_exact_on_a_plane_and_flags_nodata() -> None:
    rows, cols = np.mgrid[0:4, 0:5].astype(float)
    grid = 2.0 * rows + 3.0 * cols  # a plane in (row, col)
    valid = np.ones(grid.shape, dtype=bool)
    values, ok = bilinear(grid, valid, [0.25, 2.5, 3.0], [0.5, 3.75, 4.0])
    # 2·0.25 + 3·0.5 = 2.0; 2·2.5 + 3·3.75 = 16.25; the corner cell 2·3 + 3·4 = 18
    assert values.tolist() == pytest.approx([2.0, 16.25, 18.0]) and ok.all()
    valid[1, 1] = False
    _, ok = bilinear(grid, valid, [0.5, 1.0, 2.0], [0.5, 2.0, 2.0])
    # (0.5, 0.5) weighs cell (1, 1) by 1/4; (1, 2) and (2, 2) give it no weight
    assert ok.tolist() == [False, True, True]


def test_breaks_by_length() -> None:
    assert breaks_by_length(250.0, 100.0).tolist() == [0.0, 100.0, 200.0, 250.0]
    assert breaks_by_length(205.0, 100.0, 10.0).tolist() == [0.0, 100.0, 205.0]
    assert breaks_by_length(80.0, 100.0).tolist() == [0.0, 80.0]


def test_breaks_by_slope_finds_the_vertex_of_a_v() -> None:
    h = np.arange(0.0, 101.0)  # 1 m steps; up 10 % to h = 37, then down 20 %
    z = np.where(h <= 37, 0.1 * h, 3.7 - 0.2 * (h - 37))
    along = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(h), np.diff(z)))))
    br = breaks_by_slope(along, h, z, slope_break=5.0, min_length=10.0)
    # the vertex is 37 m horizontal at 10 %: 37·√(1 + 0.01) = 37.18468 m along the ground
    assert br.tolist() == pytest.approx([0.0, 37 * math.sqrt(1.01), along[-1]])
    distance, slope, _ = segment_values(along, h, z, br)
    assert slope.tolist() == pytest.approx([10.0, -20.0])
    # 63 m at −20 %: 63·√1.04 = 64.24796 m
    assert distance.tolist() == pytest.approx([37 * math.sqrt(1.01), 63 * math.sqrt(1.04)])
    # min_length longer than either leg: no admissible break, one segment
    assert breaks_by_slope(along, h, z, 5.0, 70.0).tolist() == pytest.approx([0.0, along[-1]])


def test_segment_means_are_length_weighted() -> None:
    s = np.array([0.0, 10.0, 30.0])
    ci = np.array([100.0, 120.0, 80.0])
    _, _, mean = segment_values(s, s, np.zeros(3), [0.0, 20.0, 30.0], ci)
    assert mean is not None
    # 0–10: mean 110 over 10; 10–20: from 120 to 100, mean 110 → 110. 20–30: 100 → 80, 90
    assert mean.tolist() == pytest.approx([110.0, 90.0])


# --- a plane DEM and a GeoJSON line in WGS 84 -------------------------------------------

P1, P2 = (500_100.0, 4_499_100.0), (500_900.0, 4_499_900.0)
#: the grid gradient of the plane along P1 → P2, direction (1, 1)/√2: (A + B)/√2 = 9.89949 %
GRID_SLOPE = 100 * (A + B) / math.sqrt(2)


@cache
def k_mid() -> float:
    """The scale factor at the middle of P1 → P2 (≈ 0.99960)."""
    return scale_factor(500_500.0, 4_499_500.0)


@pytest.fixture
def dem(tmp_path: Path) -> Path:
    return write_raster(tmp_path / "dem.tif", plane)


@pytest.fixture
def diagonal(tmp_path: Path) -> Path:
    # from (500100, 4499100) to (500900, 4499900): 800 m east, 800 m north on the grid
    return write_line(tmp_path / "trail.geojson", [P1, P2])


def test_plane_slopes_are_the_gradient_along_the_line(dem: Path, diagonal: Path) -> None:
    segments = si(line=diagonal, dem=dem, segment_length=100.0, cone_index=800.0)
    # grid gradient along (1, 1)/√2: (A + B)/√2 = 0.14/√2 = 0.0989949 → 9.89949 %; on the
    # ground the horizontal is the grid's divided by k, so the slope is 9.89949·k % (k ≈
    # 0.99960 here: 9.8955 %), within 0.1 point of the grid gradient as the issue asks
    k, grid = k_mid(), GRID_SLOPE
    for seg in segments:
        assert seg["slope"] == pytest.approx(grid * k, abs=1e-4)
        assert abs(seg["slope"] - grid) < 0.1
    # the length: horizontal (geodesic between the ends, pyproj) and the rise
    # 0.14·800 = 112 m; along the ground √(H² + 112²) ≈ 1137.4 m: 11 × 100 m and 37.4 m
    lon1, lat1 = lonlat(*P1)
    lon2, lat2 = lonlat(*P2)
    horizontal = float(geodesic_distances([lon1, lon2], [lat1, lat2])[0])
    assert horizontal == pytest.approx(800 * math.sqrt(2) / k, abs=0.01)
    total = math.hypot(horizontal, 112.0)
    assert sum(s["distance"] for s in segments) == pytest.approx(total, abs=1e-3)
    assert [s["distance"] for s in segments[:-1]] == pytest.approx([100.0] * 11)
    assert len(segments) == 12 and segments[-1]["distance"] == pytest.approx(total - 1100)


def test_cli_profile_in_us_units(dem: Path, diagonal: Path, tmp_path: Path) -> None:
    out = tmp_path / "profile.toml"
    r = profile(
        "--segment-length 500 --cone-index 120 --soil coarse --max-rut-depth 6",
        dem=dem,
        line=diagonal,
        o=out,
    )
    assert r.exit_code == 0, r.output
    text = out.read_text()
    assert text.startswith("# skidpc profile: ") and "\n[[segment]]\ndistance = 500.0\n" in text
    segments = toml_segments(text)
    # 1137.4 m = 3731.5 ft: 500, 500, ..., 231.5 ft (7 × 500 + 231.5; 231.5 > 50, kept)
    total_ft = math.hypot(800 * math.sqrt(2) / k_mid(), 112) / 0.3048
    assert [s["distance"] for s in segments[:-1]] == [500.0] * 7
    assert segments[-1]["distance"] == pytest.approx(total_ft - 3500, abs=0.01)
    assert {s["slope"] for s in segments} == {9.9}  # 9.8955 rounded to 2 digits
    assert segments[0] == {
        "distance": 500.0,
        "slope": 9.9,
        "cone_index": 120.0,
        "soil": "coarse",
        "max_rut_depth": 6.0,
    }


def test_cone_index_raster_gives_segment_means(dem: Path, diagonal: Path, tmp_path: Path) -> None:
    ci = write_raster(tmp_path / "ci.tif", lambda x, y: 80.0 + 0.05 * (x - X0))
    segments = si(
        line=diagonal, dem=dem, segment_length=5000.0, cone_index=None, cone_index_raster=ci
    )
    # one segment; CI runs linearly from 80 + 0.05·100 = 85 to 80 + 0.05·900 = 125 along
    # the straight line, so its mean is the midpoint's, 105
    assert len(segments) == 1
    assert segments[0]["cone_index"] == pytest.approx(105.0, abs=1e-6)


# --- a ridge: adverse then favourable, the break at the crest ---------------------------


def test_ridge_gives_adverse_then_favourable_and_reverse_mirrors(tmp_path: Path) -> None:
    crest = X0 + 502.5  # a cell centre, so the bilinear surface has its kink there
    dem = write_raster(tmp_path / "ridge.tif", lambda x, y: 200.0 - 0.12 * np.abs(x - crest))
    y = Y_TOP - 502.5
    line = write_line(tmp_path / "across.geojson", [(X0 + 102.5, y), (crest, y), (X0 + 902.5, y)])
    forward = si(line=line, dem=dem, slope_break=5.0, min_length=30.0)
    backward = si(line=line, dem=dem, slope_break=5.0, min_length=30.0, reverse=True)
    # 400 m up at 12 % (grid), then 400 m down: on the ground ±12·k %, each leg
    # √((400/k)² + 48²) m long, the break at the crest
    k = scale_factor(crest, y)
    leg = math.hypot(400 / k, 48.0)
    assert [s["slope"] for s in forward] == pytest.approx([12 * k, -12 * k], abs=1e-4)
    assert [s["distance"] for s in forward] == pytest.approx([leg, leg], abs=0.01)
    assert [s["slope"] for s in backward] == pytest.approx([-s["slope"] for s in forward][::-1])
    assert [s["distance"] for s in backward] == pytest.approx([leg, leg], abs=0.01)


# --- a GPX track with elevations along a meridian ---------------------------------------


def meridian_arc(lat1: float, lat2: float) -> float:
    """Length (m) of a short meridian arc on WGS 84: M·Δφ with the meridional radius of
    curvature M = a(1 − e²)/(1 − e² sin²φ)^1.5 at the mid-latitude (error ~1e-9 here)."""
    a, f = 6_378_137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    phi = math.radians((lat1 + lat2) / 2)
    m = a * (1 - e2) / (1 - e2 * math.sin(phi) ** 2) ** 1.5
    return m * math.radians(lat2 - lat1)


def v_track(tmp_path: Path, name: str = "v.gpx") -> Path:
    # 11 points 0.001° apart on the meridian 123° W from 45° N; up 5 m a step for five
    # steps, then down 3 m a step: a V (inverted) with its vertex at the sixth point
    ele = [100 + 5 * i if i <= 5 else 125 - 3 * (i - 5) for i in range(11)]
    return write_gpx(tmp_path / name, [(-123.0, 45.0 + 0.001 * i, ele[i]) for i in range(11)])


def test_gpx_distances_are_the_geodesic_ones(tmp_path: Path) -> None:
    profile = build_profile(gpx=v_track(tmp_path))
    # one step of 0.001° at 45° N: M ≈ 6367382 m, × 0.001·π/180 ≈ 111.1318 m
    steps = [meridian_arc(45.0 + 0.001 * i, 45.001 + 0.001 * i) for i in range(10)]
    assert np.diff(profile.h).tolist() == pytest.approx(steps, abs=1e-4)
    assert steps[0] == pytest.approx(111.1318, abs=1e-3)


def test_gpx_slope_breaks_at_the_vertex_and_reverse(tmp_path: Path) -> None:
    gpx = v_track(tmp_path)
    arc = meridian_arc(45.0, 45.005)  # 5 steps ≈ 555.67 m
    forward = si(gpx=gpx, slope_break=2.0, min_length=50.0)
    # up 25 m over 555.67 m: 4.499 %; down 15 m: −2.699 %
    assert [s["slope"] for s in forward] == pytest.approx([2500 / arc, -1500 / arc], rel=1e-6)
    assert [s["distance"] for s in forward] == pytest.approx(
        [math.hypot(arc, 25.0), math.hypot(arc, 15.0)], abs=1e-3
    )
    backward = si(gpx=gpx, slope_break=2.0, min_length=50.0, reverse=True)
    assert [s["slope"] for s in backward] == pytest.approx([1500 / arc, -2500 / arc], rel=1e-6)
    r = profile("--reverse --slope-break 2 --min-length 164 --cone-index 100 --units us", gpx=gpx)
    assert r.exit_code == 0, r.output
    # in feet: √(555.67² + 15²)/0.3048 = 1823.6 ft at +2.7 %, then √(555.67² + 25²)/0.3048
    us = toml_segments(r.output)
    assert [s["slope"] for s in us] == [2.70, -4.50]
    assert us[0]["distance"] == pytest.approx(math.hypot(arc, 15.0) / 0.3048, abs=0.01)


# --- into a scenario --------------------------------------------------------------------


def test_into_a_scenario_validates_and_runs(dem: Path, diagonal: Path, tmp_path: Path) -> None:
    out, into = tmp_path / "new.toml", EXAMPLES / "cable_skidder.toml"
    words = "--reverse --segment-length 1000 --cone-index 150 --max-rut-depth 6"
    r = profile(words, dem=dem, line=diagonal, into=into, o=out)
    assert r.exit_code == 0, r.output
    data = tomllib.loads(out.read_text())
    assert data["vehicle"] == tomllib.loads(into.read_text())["vehicle"]
    # -o NEW.json writes the same scenario as JSON
    assert profile(words, dem=dem, line=diagonal, into=into, o=tmp_path / "n.json").exit_code == 0
    assert json.loads((tmp_path / "n.json").read_text()) == data
    # reversed: downhill loaded, −9.9 %, 1000 ft and the rest (3731.5 − 3000 = 731.5 ft)
    assert [s["slope"] for s in data["segment"]] == [-9.9] * 4
    assert invoke("validate", out).exit_code == 0
    run = invoke("run", out)
    assert run.exit_code == 0, run.output


def test_into_refuses_other_units(dem: Path, diagonal: Path) -> None:
    r = profile(
        "--segment-length 100 --cone-index 150 --units si",
        dem=dem,
        line=diagonal,
        into=EXAMPLES / "cable_skidder.toml",
    )
    assert_refused(r, "--units si", "cable_skidder.toml is in us units")


# --- every bad input: one line naming the file, exit 2 ----------------------------------


def assert_refused(result: Any, *fragments: str) -> None:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    text = result.output.strip()
    assert len(text.splitlines()) == 1, text
    for fragment in fragments:
        assert fragment in text, text


CUT = "--segment-length 50 --cone-index 100"


def test_gpx_without_elevations_and_no_dem(tmp_path: Path) -> None:
    gpx = write_gpx(tmp_path / "flat.gpx", [(-123.0, 45.0, None), (-123.0, 45.001, None)])
    r = profile(CUT, gpx=gpx)
    assert_refused(r, "flat.gpx: 2 of 2 points have no elevation; give a DEM with --dem")


def test_gpx_line_without_elevations_on_a_dem(dem: Path, tmp_path: Path) -> None:
    # the same GPX, without elevations, as the line on the DEM: fine
    pts = [(*lonlat(*P1), None), (*lonlat(*P2), None)]
    gpx = write_gpx(tmp_path / "line.gpx", pts)
    r = profile(CUT, dem=dem, line=gpx)
    assert r.exit_code == 0, r.output


def test_line_outside_the_raster(dem: Path, tmp_path: Path) -> None:
    far = write_line(tmp_path / "far.geojson", [(600_000.0, 4_400_000.0), (600_500, 4_400_000)])
    assert_refused(profile(CUT, dem=dem, line=far), "dem.tif: the line lies outside the raster")
    out = write_line(tmp_path / "out.geojson", [P1, (501_500.0, 4_499_500.0)])
    assert_refused(profile(CUT, dem=dem, line=out), "dem.tif: the line leaves the raster at")


def test_nodata_under_the_line(tmp_path: Path, diagonal: Path) -> None:
    holes = write_raster(
        tmp_path / "holes.tif",
        lambda x, y: np.where(
            (abs(x - 500_500) < 20) & (abs(y - 4_499_500) < 20), -9999, plane(x, y)
        ),
        nodata=-9999.0,
    )
    assert_refused(profile(CUT, dem=holes, line=diagonal), "holes.tif: nodata under the line at")


def test_one_point_only(dem: Path, tmp_path: Path) -> None:
    one = tmp_path / "one.geojson"
    one.write_text(json.dumps({"type": "LineString", "coordinates": [list(lonlat(*P1))]}))
    r = profile(CUT, dem=dem, line=one)
    assert_refused(r, "one.geojson: has 1 point; a trail needs at least two")
    same = write_gpx(tmp_path / "same.gpx", [(-123.0, 45.0, 10.0), (-123.0, 45.0, 10.0)])
    assert_refused(profile(CUT, gpx=same), "same.gpx: all points are at one place")


@pytest.mark.parametrize(
    ("option", "name", "content", "message"),
    [
        ("--dem", "bad.tif", "not a tiff", "bad.tif: not a raster that can be read"),
        ("--dem", "missing.tif", None, "missing.tif: file not found"),
        ("--gpx", "bad.gpx", "<gpx><trk>", "bad.gpx: not a GPX file"),
        ("--line", "bad.geojson", "{", "bad.geojson: not valid GeoJSON"),
        ("--line", "point.geojson", '{"type": "Point", "coordinates": [0, 0]}', "a Point object"),
    ],
)
def test_unreadable_files(
    dem: Path,
    diagonal: Path,
    tmp_path: Path,
    option: str,
    name: str,
    content: str | None,
    message: str,
) -> None:
    path = tmp_path / name
    if content is not None:
        path.write_text(content)
    files = {"--dem": {"dem": path, "line": diagonal}, "--gpx": {"gpx": path}}
    assert_refused(profile(CUT, **files.get(option, {"dem": dem, "line": path})), message)


def test_crs_that_cannot_be_transformed(dem: Path, tmp_path: Path) -> None:
    bad = write_line(tmp_path / "crs.geojson", [P1, P2], crs="EPSG:999999")
    r = profile(CUT, dem=dem, line=bad)
    assert_refused(r, "crs.geojson: cannot transform from EPSG:999999")
    bare = write_raster(tmp_path / "nocrs.tif", plane, crs=None)
    line = write_line(tmp_path / "ok.geojson", [P1, P2])
    r = profile(CUT, dem=bare, line=line)
    assert_refused(r, "nocrs.tif: the raster has no coordinate reference system")


def test_line_given_in_the_raster_crs(dem: Path, tmp_path: Path) -> None:
    # a legacy crs member naming UTM: no reprojection needed, same answer
    utm = write_line(tmp_path / "utm.geojson", [P1, P2], crs=UTM)
    segments = si(line=utm, dem=dem, segment_length=2000.0)
    assert segments[0]["slope"] == pytest.approx(GRID_SLOPE * k_mid(), abs=1e-4)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ("--cone-index 100", "choose how to cut the trail"),
        ("--slope-break 5 --cone-index 100", "--slope-break needs --min-length"),
        ("--segment-length 50", "give the soil strength"),
        ("--segment-length 0 --cone-index 100", "--segment-length 0.0: must be from 1 to"),
        ("--segment-length 50 --cone-index -1", "--cone-index -1.0: must be > 0"),
    ],
)
def test_option_errors(tmp_path: Path, args: str, message: str) -> None:
    assert_refused(profile(args, gpx=v_track(tmp_path)), message)


SKID_TRAIL = EXAMPLES / "terrain" / "skid_trail.gpx"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        # a length that underflowed to 0 m was a ZeroDivisionError
        ("--segment-length 5e-324", "--segment-length 5e-324: must be from 1 to 100,000 ft"),
        ("--segment-length 0.5", "--segment-length 0.5: must be from 1 to 100,000 ft"),
        ("--segment-length inf", "--segment-length inf: not a finite number; must be from 1"),
        ("--segment-length nan", "--segment-length nan: not a finite number"),
        ("--segment-length 1e6", "--segment-length 1000000.0: must be from 1 to 100,000 ft"),
        ("--units si --segment-length 0.2", "--segment-length 0.2: must be from 0.3 to 30,480 m"),
        ("--segment-length 300 --slash inf", "--slash inf: not a finite number; must be from 0"),
        ("--segment-length 300 --slash -1", "--slash -1.0: must be from 0 to 1,000 tons/acre"),
        ("--segment-length 300 --slash 1001", "--slash 1001.0: must be from 0 to 1,000 tons/acre"),
        ("--segment-length 300 --max-rut-depth nan", "--max-rut-depth nan: not a finite number"),
        ("--segment-length 300 --max-rut-depth 0", "--max-rut-depth 0.0: must be > 0 and at most"),
        ("--segment-length 300 --max-rut-depth -inf", "--max-rut-depth -inf: not a finite"),
        ("--segment-length 300 --min-length inf", "--min-length inf: not a finite number"),
        ("--segment-length 300 --min-length -1", "--min-length -1.0: must be from 0 to"),
        ("--slope-break nan --min-length 50", "--slope-break nan: not a finite number"),
        ("--slope-break 250 --min-length 50", "--slope-break 250.0: must be > 0 and at most 200"),
        ("--slope-break 5 --min-length 0.5", "--min-length 0.5: must be from 1 to 100,000 ft"),
    ],
)
def test_every_numeric_option_refuses_non_finite_and_out_of_range_values(
    args: str, message: str
) -> None:
    assert_refused(profile(f"--cone-index 150 {args}", gpx=SKID_TRAIL), message)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("nan", "--cone-index nan: not a finite number; must be > 0 and at most 20,000 psi"),
        ("inf", "--cone-index inf: not a finite number"),
        ("20001", "--cone-index 20001.0: must be > 0 and at most 20,000 psi"),
    ],
)
def test_cone_index_out_of_the_scenarios_range(value: str, message: str) -> None:
    r = profile(f"--segment-length 300 --cone-index {value}", gpx=SKID_TRAIL)
    assert_refused(r, message)


def test_numeric_options_at_their_bounds_are_taken() -> None:
    r = profile(
        "--segment-length 1 --cone-index 20000 --slash 1000 --max-rut-depth 2000 --min-length 0",
        gpx=SKID_TRAIL,
    )
    assert r.exit_code == 0, r.output
    segments = toml_segments(r.output)
    assert segments[0]["slash"] == 1000 and segments[0]["cone_index"] == 20000


def test_a_geojson_integer_of_5000_digits_is_one_line(tmp_path: Path) -> None:
    # int() refuses more than 4,300 digits (ValueError): read as a float, it is inf
    big = tmp_path / "big.geojson"
    big.write_text('{"type":"LineString","coordinates":[[1' + "0" * 5000 + ",2],[3,4]]}")
    r = profile(
        "--segment-length 100 --cone-index 150", dem=EXAMPLES / "plan" / "dem.tif", line=big
    )
    assert_refused(r, "big.geojson: a coordinate is not a finite number (point 1: inf, 2)")
    assert len(r.output) < 300


def test_a_cone_index_raster_over_the_scenarios_range_is_refused(
    dem: Path, diagonal: Path, tmp_path: Path
) -> None:
    hard = write_raster(tmp_path / "hard.tif", lambda x, y: np.full_like(x, 1e6))
    r = profile("--segment-length 500", dem=dem, line=diagonal, cone_index_raster=hard)
    assert_refused(r, "hard.tif: cone index 1000000.0 on segment 1; it must be > 0 and at most")


def test_line_needs_a_dem_and_one_trail(tmp_path: Path, diagonal: Path) -> None:
    assert_refused(profile(CUT, line=diagonal), "trail.geojson: --line needs")
    assert_refused(profile(CUT), "give the trail as --gpx")


def test_too_steep_for_a_scenario(tmp_path: Path) -> None:
    cliff = write_gpx(tmp_path / "cliff.gpx", [(-123.0, 45.0, 0.0), (-123.0, 45.0001, 50.0)])
    # 50 m up over 11.1 m: 450 %
    assert_refused(profile(CUT, gpx=cliff), "cliff.gpx: segment 1 has a slope")


def test_terrain_error_is_the_only_exception(tmp_path: Path) -> None:
    with pytest.raises(TerrainError, match="nowhere.gpx: file not found"):
        build_profile(gpx=tmp_path / "nowhere.gpx")


# --- the web upload's request handling (profile_from_upload) ----------------------------


def test_upload_of_a_gpx_track(tmp_path: Path) -> None:
    gpx = v_track(tmp_path)
    form = {"units": "si", "slope_break": "2", "min_length": "50", "cone_index": "700"}
    answer = profile_from_upload({"gpx": ("v.gpx", gpx.read_bytes())}, form)
    arc = meridian_arc(45.0, 45.005)
    # the same two segments as the command gives: +4.499 %, −2.699 % (rounded to 2 digits)
    assert [s["slope"] for s in answer["segments"]] == [round(2500 / arc, 2), round(-1500 / arc, 2)]
    assert answer["units"] == "si"
    assert answer["total_distance"] == pytest.approx(
        math.hypot(arc, 25.0) + math.hypot(arc, 15.0), abs=0.02
    )
    # the chart's profile: all 11 points, 0 to 1111.3 m, elevations 100 … 125 … 110
    assert len(answer["profile"]["horizontal"]) == 11
    assert answer["profile"]["elevation"][:6] == [100.0, 105.0, 110.0, 115.0, 120.0, 125.0]
    assert answer["profile"]["elevation"][-1] == 110.0


def test_upload_of_a_line_and_a_dem(dem: Path, diagonal: Path) -> None:
    files = {"line": ("trail.geojson", diagonal.read_bytes()), "dem": ("dem.tif", dem.read_bytes())}
    form = {"units": "us", "segment_length": 500, "cone_index": 120, "reverse": "true"}
    answer = profile_from_upload(files, form)
    # reversed: downhill loaded at 9.8955 %, 7 × 500 ft and 231.5 ft
    assert [s["slope"] for s in answer["segments"]] == [-9.9] * 8
    # √((800√2/k)² + 112²) = √(1131.82² + 112²) = 1137.35 m = 3731.5 ft
    total_ft = math.hypot(800 * math.sqrt(2) / k_mid(), 112) / 0.3048
    assert answer["total_distance"] == pytest.approx(total_ft, abs=0.02)
    # the chart's elevations in feet: from 100 + 0.08·900 + 0.06·900 = 226 m = 741.47 ft
    assert answer["profile"]["elevation"][0] == pytest.approx(226 / 0.3048, abs=0.01)


@pytest.mark.parametrize(
    ("files", "form", "message"),
    [
        ({"gpx": ("mine.gpx", b"<gpx")}, {"segment_length": 5}, "mine.gpx: not a GPX"),
        ({"gpx": ("a.gpx", b"")}, {"min_length": "ten"}, "min_length = 'ten': not a number"),
        ({"gpx": ("a.gpx", b"")}, {"colour": "red"}, "unknown field 'colour'"),
        ({"shp": ("a.shp", b"")}, {}, "unknown file field 'shp'"),
        ({"gpx": ("a.gpx", b"")}, {"units": "metric"}, "units = 'metric': allowed: us, si"),
    ],
)
def test_upload_errors_name_the_uploaded_file(
    files: dict[str, tuple[str, bytes]], form: dict[str, Any], message: str
) -> None:
    with pytest.raises(TerrainError) as info:
        profile_from_upload(files, form)
    assert str(info.value).startswith(message)
    assert "skidpc-profile-" not in str(info.value)  # no temporary folder in the message


# --- more ways in -----------------------------------------------------------------------


def test_gpx_with_a_dem_takes_the_dem_elevations(dem: Path, tmp_path: Path) -> None:
    # elevations in the track (0 m everywhere) are not used when a DEM is given
    gpx = write_gpx(tmp_path / "t.gpx", [(*lonlat(*P1), 0.0), (*lonlat(*P2), 0.0)])
    segments = si(gpx=gpx, dem=dem, segment_length=5000.0)
    assert segments[0]["slope"] == pytest.approx(GRID_SLOPE * k_mid(), abs=1e-4)


def test_elevation_units_in_feet(dem: Path, diagonal: Path) -> None:
    # the same numbers read as feet: every rise × 0.3048, so the slope 9.8955·0.3048 %
    metres = si(line=diagonal, dem=dem, segment_length=5000.0)[0]["slope"]
    feet = si(line=diagonal, dem=dem, segment_length=5000.0, elevation_unit="ft")[0]["slope"]
    assert feet == pytest.approx(metres * 0.3048, rel=1e-9)


def test_nodata_in_the_cone_index_raster(dem: Path, diagonal: Path, tmp_path: Path) -> None:
    ci = write_raster(
        tmp_path / "ci.tif", lambda x, y: np.where(x > 500_700, np.nan, 100.0), nodata=float("nan")
    )
    r = profile("--segment-length 100", dem=dem, line=diagonal, cone_index_raster=ci)
    assert_refused(r, "ci.tif: nodata under the line at")


def test_a_dem_in_geographic_coordinates(tmp_path: Path) -> None:
    from affine import Affine

    # 0.0001° cells from 123.01° W, 45.02° N; z rises 1 m per cell northwards, so due north
    # the slope is 1 m over one cell's meridian arc, 100/11.11318 = 8.9983 %
    step = 0.0001
    grid = Affine(step, 0.0, -123.01, 0.0, -step, 45.02)
    dem = write_raster(
        tmp_path / "geo.tif", lambda x, y: (y - 45.0) / step, crs="EPSG:4326", grid=grid
    )
    line = tmp_path / "north.geojson"
    line.write_text(
        json.dumps({"type": "LineString", "coordinates": [[-123.0, 45.005], [-123.0, 45.015]]})
    )
    segments = si(line=line, dem=dem, segment_length=5000.0)
    assert segments[0]["slope"] == pytest.approx(100 / meridian_arc(45.01, 45.01 + step), rel=1e-4)
