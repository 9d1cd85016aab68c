"""``skidpc plan`` and :mod:`skidpc.plan` on synthetic terrain where the answer is known.

The DEMs are small GeoTIFFs in UTM zone 10N (EPSG:32610) written into ``tmp_path``; the
machine is the bundled cable skidder (``examples/cable_skidder.toml``) on one segment of
its first segment's soil. On that segment it climbs loaded up to about 36 % and returns
unloaded up to about 44 % adverse, and a cone index of 15 psi stops it (sinkage).
Rows run north to south: row 0 is the top of the raster.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

import skidpc
from skidpc.cli.plan import plan_command
from skidpc.plan import PlanError, plan, plan_units, write_outputs

from .conftest import EXAMPLES

UTM = "EPSG:32610"
X0, Y_TOP, CELL = 500_000.0, 4_500_000.0, 10.0
FOOT = 0.3048

runner = CliRunner()


def cli() -> typer.Typer:
    app = typer.Typer()
    app.callback()(lambda: None)  # a group, so that the command is called by its name
    app.command("plan")(plan_command)
    return app


def invoke(*args: Any) -> Any:
    return runner.invoke(cli(), [str(a) for a in args])


# --- inputs -------------------------------------------------------------------------------
def write_tif(
    path: Path, values: Any, crs: str | None = UTM, nodata: float | None = None, cell: float = CELL
) -> Path:
    import rasterio
    from affine import Affine

    values = np.asarray(values, dtype="float64")
    rows, cols = values.shape
    profile: dict[str, Any] = {"driver": "GTiff", "height": rows, "width": cols, "count": 1}
    profile.update(dtype="float64", crs=crs, nodata=nodata)
    profile["transform"] = Affine(cell, 0.0, X0, 0.0, -cell, Y_TOP)
    with rasterio.open(path, "w", **profile) as ds:
        ds.write(values, 1)
    return path


def centre(row: float, col: float) -> tuple[float, float]:
    return X0 + (col + 0.5) * CELL, Y_TOP - (row + 0.5) * CELL


def rising(rows: int, cols: int, grade: float) -> Any:
    """A plane rising southward (toward a landing on the last row) at ``grade`` %."""
    return np.repeat((100.0 + grade / 100.0 * CELL * np.arange(rows))[:, None], cols, axis=1)


def raw_scenario(**segment: Any) -> dict[str, Any]:
    with (EXAMPLES / "cable_skidder.toml").open("rb") as f:
        raw = tomllib.load(f)
    raw["segment"] = [{**raw["segment"][0], **segment}]
    return raw


def scenario(**segment: Any) -> skidpc.Scenario:
    return skidpc.load(raw_scenario(**segment))


def geojson(path: Path, geometry: dict[str, Any], crs: str | None = UTM, **props: Any) -> Path:
    data: dict[str, Any] = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "properties": props, "geometry": geometry}],
    }
    if crs is not None:
        data["crs"] = {"type": "name", "properties": {"name": crs}}
    path.write_text(json.dumps(data))
    return path


def cells_polygon(cells: list[tuple[int, int]]) -> dict[str, Any]:
    """A MultiPolygon of whole cells (row, col)."""
    polys = []
    for r, c in cells:
        x, y = X0 + c * CELL, Y_TOP - r * CELL
        polys.append([[[x, y], [x + CELL, y], [x + CELL, y - CELL], [x, y - CELL], [x, y]]])
    return {"type": "MultiPolygon", "coordinates": polys}


def route(result: Any, row: int, col: int) -> list[tuple[int, int]]:
    """The cells of a cell's route to its landing, from the cell."""
    cols = result.shape[1]
    parent = _parents(result)
    out = [(row, col)]
    k = row * cols + col
    while parent[k] >= 0:
        k = int(parent[k])
        out.append(divmod(k, cols))
    return out


def _parents(result: Any) -> Any:
    parent = np.full(result.z.size, -1)
    t = result.trails
    parent[t.start] = t.end
    return parent


def one_segment_run(sc_raw: dict[str, Any], distance_ft: float, slope: float) -> Any:
    raw = json.loads(json.dumps(sc_raw))
    raw["segment"][0].update(distance=distance_ft, slope=slope)
    return skidpc.run(skidpc.load(raw))


# --- routes on known terrain --------------------------------------------------------------
def test_plane_rising_toward_the_landing_routes_are_straight_and_timed_as_one_segment(
    tmp_path: Path,
) -> None:
    rows, cols, grade = 21, 21, 10.0
    dem = write_tif(tmp_path / "dem.tif", rising(rows, cols, grade))
    raw = raw_scenario()
    land = (rows - 1, 10)
    r = plan(skidpc.load(raw), dem, [centre(*land)], trail_area=0)
    assert r.summary["unreachable_area_ha"] == 0
    for k in (1, 5, 12, 20):  # straight up the fall line: distance and grade of the plane
        cell = (rows - 1 - k, 10)
        assert route(r, *cell) == [(rows - 1 - j, 10) for j in range(k, -1, -1)]
        h = k * CELL
        distance = math.hypot(h, grade / 100 * h) / FOOT
        run = one_segment_run(raw, distance, grade)
        assert r.turn_time[cell] == pytest.approx(run.summary.turn_time, rel=1e-9)
        assert r.skid_distance[cell] == pytest.approx(distance, rel=1e-9)
    for k in (3, 10):  # on the diagonal: the plane's grade over √2
        cell = (rows - 1 - k, 10 - k)
        assert route(r, *cell) == [(rows - 1 - j, 10 - j) for j in range(k, -1, -1)]
        h = k * CELL * math.sqrt(2)
        g = grade / math.sqrt(2)
        run = one_segment_run(raw, math.hypot(h, g / 100 * h) / FOOT, g)
        assert r.turn_time[cell] == pytest.approx(run.summary.turn_time, rel=1e-9)
    # every cell's turn time is that of the trail of its route's pieces
    for cell in ((0, 0), (3, 17), (12, 2)):
        path = route(r, *cell)
        segs = []
        for (r0, c0), (r1, c1) in zip(path, path[1:], strict=False):
            h = math.hypot((r1 - r0) * CELL, (c1 - c0) * CELL)
            dz = r.z[r1, c1] - r.z[r0, c0]
            segs.append(
                {**raw["segment"][0], "distance": math.hypot(h, dz) / FOOT, "slope": dz / h * 100}
            )
        trail = skidpc.run(skidpc.load({**raw, "segment": segs}))
        assert r.turn_time[cell] == pytest.approx(trail.summary.turn_time, rel=1e-9)
        assert r.cost["mbf"][cell] == pytest.approx(trail.summary.cost_per_mbf, rel=1e-9)


def test_plane_too_steep_to_climb_loaded_is_climbed_across_the_slope(tmp_path: Path) -> None:
    rows, cols, grade = 16, 31, 45.0  # loaded straight up fails; a diagonal is 31.8 %
    dem = write_tif(tmp_path / "dem.tif", rising(rows, cols, grade))
    sc = scenario()
    r = plan(sc, dem, [centre(rows - 1, 15)], trail_area=0)
    assert r.summary["reachable_area_ha"] > 0.9 * r.summary["planned_area_ha"]
    parent = _parents(r)
    start = r.trails.start
    dr, dc = np.divmod(parent[start], cols)[0] - start // cols, parent[start] % cols - start % cols
    assert np.all(~((dc == 0) & (dr == 1)))  # never straight up the fall line
    assert np.any((dc != 0) & (dr == 1))  # diagonals climb
    assert np.all(r.trails.grade <= 36.0)
    # the same plane with a straight edge only (one column) cannot be climbed
    strip = write_tif(tmp_path / "strip.tif", rising(rows, 1, grade))
    s = plan(sc, strip, [centre(rows - 1, 0)])
    codes = {s.reasons[k] for k in np.unique(s.reason) if 0 < k < 255}
    assert s.summary["reachable_area_ha"] == pytest.approx(CELL * CELL / 1e4)  # the landing
    assert codes <= {"load_exceeds_capacity", "insufficient_power_lowest_gear"} and codes


def test_a_wall_with_one_gap_sends_every_route_beyond_it_through_the_gap(tmp_path: Path) -> None:
    rows, cols, wall, gap = 21, 21, 10, 4
    dem = write_tif(tmp_path / "dem.tif", np.full((rows, cols), 200.0))
    ci = np.full((rows, cols), 150.0)
    ci[wall, :] = 10.0
    ci[wall, gap] = 150.0
    cone = write_tif(tmp_path / "ci.tif", ci)
    r = plan(scenario(), dem, [centre(rows - 1, 15)], cone_index=cone, trail_area=0)
    beyond = [(i, j) for i in range(wall) for j in range(cols)]
    for cell in beyond:
        assert (wall, gap) in route(r, *cell)
    assert r.traffic[wall, gap] == pytest.approx(len(beyond) + 1)
    blocked = [j for j in range(cols) if j != gap]
    assert np.all(np.isnan(r.turn_time[wall, blocked]))
    names = {r.reasons[k] for k in r.reason[wall, blocked]}
    assert names == {"excessive_sinkage"}
    assert r.summary["unreachable_by_reason"] == {"excessive_sinkage": cols - 1}


def test_a_soft_patch_is_avoided_and_its_cells_are_refused_with_their_reason(
    tmp_path: Path,
) -> None:
    rows, cols = 25, 25
    dem = write_tif(tmp_path / "dem.tif", np.full((rows, cols), 50.0))
    ci = np.full((rows, cols), 150.0)
    ci[8:16, 6:19] = 15.0
    cone = write_tif(tmp_path / "ci.tif", ci)
    r = plan(scenario(), dem, [centre(rows - 1, 12)], cone_index=cone, trail_area=0)
    soft = np.zeros((rows, cols), bool)
    soft[8:16, 6:19] = True
    assert np.all(np.isnan(r.turn_time[soft]))
    assert {r.reasons[k] for k in r.reason[soft]} == {"excessive_sinkage"}
    assert np.all(np.isfinite(r.turn_time[~soft]))
    for cell in ((2, 12), (5, 8)):
        assert not any(soft[c] for c in route(r, *cell))
    # behind the patch the route goes round it: longer than the straight line
    straight = (rows - 1 - 2) * CELL / FOOT
    assert r.skid_distance[2, 12] > straight * 1.05


def test_traffic_accumulates_over_a_tree_of_known_shape(tmp_path: Path) -> None:
    # a T: an arm of 4 cells either side of the junction at (2, 6); the stem down to the
    # landing at (9, 6)
    arm, stem = 4, 7
    cells = [(2, c) for c in range(6 - arm, 6 + arm + 1)] + [(2 + j, 6) for j in range(1, stem + 1)]
    dem = write_tif(tmp_path / "dem.tif", np.full((12, 13), 10.0))
    unit = geojson(tmp_path / "t.geojson", cells_polygon(cells))
    volume = 1500.0  # m³/ha: 15 m³ per 10 m cell, four turns
    sc = scenario(max_rut_depth=2.0, cone_index=60.0)
    r = plan(sc, dem, [centre(2 + stem, 6)], boundary=unit, volume=volume, trail_area=0)
    payload = sc.operation.turn_weight / sc.operation.weight_per_ccf * 100 * FOOT**3
    per_cell = volume * CELL * CELL / 1e4 / payload
    for i in range(1, arm + 1):  # i cells upstream, counting itself
        assert r.traffic[2, 6 - arm - 1 + i] == pytest.approx(i * per_cell)
        assert r.traffic[2, 6 + arm + 1 - i] == pytest.approx(i * per_cell)
    for j in range(0, stem + 1):
        assert r.traffic[2 + j, 6] == pytest.approx((2 * arm + 1 + j) * per_cell)
    assert r.summary["trail_pieces"] == len(cells) - 1
    # rut depth: sqrt(turns · Σ r²) on equal edges, and the rut limit where skidpc.run says
    stem_rut = r.rut_depth[3 : 2 + stem, 6]
    stem_turns = r.traffic[3 : 2 + stem, 6]
    q = stem_rut**2 / stem_turns
    assert np.allclose(q, q[0])
    trips = skidpc.run(sc.replace({"segment[1].slope": 0.0, "segment[1].distance": CELL / FOOT}))
    p = trips.rut[0].passes  # round trips before the 2-in limit
    assert math.sqrt(p * q[0]) < 2.0 <= math.sqrt((p + 1) * q[0])
    assert np.array_equal(r.over_rut_limit[3 : 2 + stem, 6], stem_rut >= 2.0)
    assert r.over_rut_limit[3 : 2 + stem, 6].any() and not r.over_rut_limit[2, 6 - arm]


def test_a_landing_in_wgs84_on_a_utm_dem_gives_the_same_plan(tmp_path: Path) -> None:
    from pyproj import Transformer

    dem = write_tif(tmp_path / "dem.tif", rising(15, 15, 8.0))
    x, y = centre(14, 7)
    lon, lat = Transformer.from_crs(UTM, "EPSG:4326", always_xy=True).transform(x, y)
    a = plan(scenario(), dem, [(x, y)])
    b = plan(scenario(), dem, [(lon, lat)], landing_crs="EPSG:4326")
    np.testing.assert_array_equal(a.turn_time, b.turn_time)
    # a boundary in WGS 84 (RFC 7946: no crs member) is reprojected to the DEM's CRS
    to_ll = Transformer.from_crs(UTM, "EPSG:4326", always_xy=True)
    ring = [to_ll.transform(*centre(r, c)) for r, c in ((2, 2), (2, 12), (14, 12), (14, 2), (2, 2))]
    unit = geojson(tmp_path / "u.geojson", {"type": "Polygon", "coordinates": [ring]}, crs=None)
    c = plan(scenario(), dem, [(lon, lat)], landing_crs="EPSG:4326", boundary=unit)
    assert c.summary["unit_area_ha"] == pytest.approx(12 * 10 * CELL * CELL / 1e4, rel=0.1)


def test_several_landings_each_cell_to_its_cheapest_and_the_table(tmp_path: Path) -> None:
    dem = write_tif(tmp_path / "dem.tif", np.full((5, 30), 10.0))
    r = plan(scenario(), dem, [centre(2, 0), centre(2, 29)], volume=100.0)
    assert np.all(r.landing[:, :14] == 0) and np.all(r.landing[:, 16:] == 1)
    table = {row["landing"]: row for row in r.landing_table}
    assert table["best"]["cost"] < min(table[1]["cost"], table[2]["cost"])
    assert table[1]["reachable_area_ha"] == table["best"]["reachable_area_ha"]
    assert sum(table["best"]["cells_per_landing"]) == 150


# --- files and the command ----------------------------------------------------------------
def test_the_command_writes_georeferenced_outputs(tmp_path: Path) -> None:
    import rasterio

    dem = write_tif(tmp_path / "dem.tif", rising(20, 20, 12.0))
    out = tmp_path / "out"
    x, y = centre(19, 10)
    res = invoke(
        "plan", EXAMPLES / "cable_skidder.toml", "--dem", dem, "--landing", f"{x},{y}",
        "--volume", 250, "--trail-area", 0.05, "-o", out,
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    assert "reachable 4.0 of 4.0 ha" in res.output
    assert res.output.count(f"wrote {out}") == 1  # the one line of -o, as everywhere
    for name in ("turn_time", "cost_per_m3", "reason", "traffic", "rut_depth"):
        with rasterio.open(out / f"{name}.tif") as ds, rasterio.open(dem) as src:
            assert ds.crs == src.crs and ds.transform == src.transform
    summary = json.loads((out / "summary.json").read_text())
    assert summary["summary"]["reachable_volume_m3"] == pytest.approx(250 * 4)
    trails = json.loads((out / "trails.geojson").read_text())
    assert trails["features"] and trails["crs"]["properties"]["name"] == UTM
    assert {"turns", "grade", "rut_depth"} <= set(trails["features"][0]["properties"])
    assert (out / "plan.png").stat().st_size > 10_000


def _bad_inputs(tmp_path: Path) -> list[tuple[list[Any], str]]:
    dem = write_tif(tmp_path / "dem.tif", rising(10, 10, 5.0))
    no_crs = write_tif(tmp_path / "nocrs.tif", rising(10, 10, 5.0), crs=None)
    holes = rising(10, 10, 5.0)
    holes[4, 4] = -9999
    holey = write_tif(tmp_path / "holey.tif", holes, nodata=-9999)
    far = geojson(tmp_path / "far.geojson", cells_polygon([(500, 500)]))
    near = geojson(
        tmp_path / "near.geojson", cells_polygon([(r, c) for r in range(10) for c in range(10)])
    )
    import rasterio
    from affine import Affine

    elsewhere = tmp_path / "ci_far.tif"
    with rasterio.open(
        elsewhere, "w", driver="GTiff", height=4, width=4, count=1, dtype="float64", crs=UTM,
        transform=Affine(CELL, 0, X0 + 1e5, 0, -CELL, Y_TOP),
    ) as ds:  # fmt: skip
        ds.write(np.full((4, 4), 100.0), 1)
    good = f"{centre(9, 5)[0]},{centre(9, 5)[1]}"
    return [
        (["--dem", dem, "--landing", f"{X0 - 500},{Y_TOP}"], "outside the DEM"),
        (["--dem", dem, "--landing", good, "--boundary", far], "the boundary lies outside the DEM"),
        (["--dem", no_crs, "--landing", good], "has no coordinate reference system"),
        (["--dem", holey, "--landing", good, "--boundary", near], "nodata under the unit"),
        (["--dem", dem, "--landing", good, "--cone-index-raster", elsewhere], "does not overlap"),
        (["--dem", dem, "--landing", good, "--volume-raster", elsewhere], "does not overlap"),
        (["--dem", dem, "--landing", "1,2,3"], "give X,Y"),
        (["--dem", dem, "--landing", good, "--volume", 1, "--volume-raster", dem], "give one"),
    ]


def test_each_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path: Path) -> None:
    for args, message in _bad_inputs(tmp_path):
        out = tmp_path / "out"
        res = invoke("plan", EXAMPLES / "cable_skidder.toml", *args, "-o", out)
        assert res.exit_code == 2, (args, res.output)
        lines = res.output.strip().splitlines()
        assert len(lines) == 1 and message in lines[0], (args, res.output)
        assert not out.exists()


def test_the_api_raises_plan_error(tmp_path: Path) -> None:
    dem = write_tif(tmp_path / "dem.tif", rising(10, 10, 5.0))
    with pytest.raises(PlanError, match="at least one --landing"):
        plan(scenario(), dem, [])
    raw = raw_scenario()
    del raw["operation"]["weight_per_ccf"]
    with pytest.raises(PlanError, match="weight_per_m3 or weight_per_ccf"):
        plan(skidpc.load(raw), dem, [centre(9, 5)], volume=100)


def test_exclusions_are_not_entered(tmp_path: Path) -> None:
    rows, cols = 15, 15
    dem = write_tif(tmp_path / "dem.tif", np.full((rows, cols), 10.0))
    x0, y = centre(7, 0)
    x1 = centre(7, 11)[0]
    stream = geojson(
        tmp_path / "s.geojson", {"type": "LineString", "coordinates": [[x0 - 5, y], [x1, y]]}
    )
    r = plan(scenario(), dem, [centre(14, 7)], exclude=stream, trail_area=0)
    assert np.all(r.reason[7, :12] == 255)
    for cell in ((0, 0), (3, 5)):
        assert (
            (7, 12) in route(r, *cell) or (7, 13) in route(r, *cell) or (7, 14) in route(r, *cell)
        )


def test_sixteen_neighbours_and_resampling(tmp_path: Path) -> None:
    dem = write_tif(tmp_path / "dem.tif", rising(20, 20, 45.0))
    r8 = plan(scenario(), dem, [centre(19, 10)])
    r16 = plan(scenario(), dem, [centre(19, 10)], neighbours=16)
    knight = 2 * 4 * 18 * 19  # both directions of 4 knight's moves on 20 x 20 cells
    assert r16.summary["edges_evaluated"] == r8.summary["edges_evaluated"] + knight
    assert np.nanmean(r16.turn_time) < np.nanmean(r8.turn_time)  # knight's moves help
    coarse = plan(scenario(), dem, [centre(19, 10)], resolution=20.0)
    assert coarse.shape == (10, 10)


def test_a_forest_on_dask_equals_its_units_one_by_one(tmp_path: Path) -> None:
    from distributed import Client, LocalCluster

    dem = write_tif(tmp_path / "dem.tif", rising(20, 30, 6.0))
    features = []
    for name, c0 in (("north", 0), ("east", 15)):
        cells = [(r, c) for r in range(20) for c in range(c0, c0 + 15)]
        features.append(
            {
                "type": "Feature",
                "properties": {"name": name, "landings": [list(centre(19, c0 + 7))]},
                "geometry": cells_polygon(cells),
            }
        )
    units = tmp_path / "units.geojson"
    crs = {"type": "name", "properties": {"name": UTM}}
    units.write_text(json.dumps({"type": "FeatureCollection", "crs": crs, "features": features}))
    here = plan_units(scenario(), dem, units, volume=150.0)
    with (
        LocalCluster(
            n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None
        ) as lc,
        Client(lc) as client,
    ):
        there = plan_units(scenario(), dem, units, volume=150.0, client=client)
    assert [n for n, _ in here] == [n for n, _ in there] == ["north", "east"]
    for (_, a), (_, b) in zip(here, there, strict=True):
        for name in ("turn_time", "traffic", "rut_depth", "skid_distance", "reason"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        assert a.summary["cost"] == b.summary["cost"]
    out = tmp_path / "forest"
    res = invoke(
        "plan", EXAMPLES / "cable_skidder.toml", "--dem", dem, "--units-file", units,
        "--volume", 150, "--no-picture", "-o", out,
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    assert res.output.count(f"wrote {out}") == 1
    forest = json.loads((out / "forest.json").read_text())
    assert set(forest["units"]) == {"north", "east"}
    assert (out / "east" / "turn_time.tif").exists()
    write_outputs(here[0][1], tmp_path / "again", picture=False)


def test_cells_behind_a_closed_wall_carry_the_wall_s_reason_and_shut_in_cells_no_path(
    tmp_path: Path,
) -> None:
    rows, cols = 15, 15
    dem = write_tif(tmp_path / "dem.tif", np.full((rows, cols), 30.0))
    ci = np.full((rows, cols), 150.0)
    ci[6, :] = 10.0  # a soft band right across: nothing north of it gets out
    cone = write_tif(tmp_path / "ci.tif", ci)
    ring = cells_polygon([(r, c) for r in range(9, 12) for c in range(1, 4) if (r, c) != (10, 2)])
    moat = geojson(tmp_path / "moat.geojson", ring)
    r = plan(scenario(), dem, [centre(14, 7)], cone_index=cone, exclude=moat)
    north = r.reason[:6, :]
    assert {r.reasons[k] for k in np.unique(north)} == {"excessive_sinkage"}
    assert r.reasons[r.reason[10, 2]] == "no_path"  # inside the excluded ring
    assert np.all(np.isfinite(r.turn_time[7:, 5:]))
