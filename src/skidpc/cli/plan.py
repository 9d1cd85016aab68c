"""``skidpc plan``: every cell of a harvest unit routed to its landing over a DEM, with the
scenario's machine (:mod:`skidpc.plan`; ``docs/plan.md``).

The command reads the inputs and writes the outputs; the work is :func:`skidpc.plan.plan`
(rasterio, pyproj, shapely, scipy, matplotlib and Dask load only when it runs). Every bad
input is one line and exit 2, with nothing written; exit 1 when no cell of the unit can
reach a landing.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import typer

from .common import EXIT_MODEL_ERROR, CatalogOption, fail_invalid, load_all, say, wrote

if TYPE_CHECKING:  # pragma: no cover
    from ..plan import PlanResult

ScenarioArgument = Annotated[Path, typer.Argument(help="Scenario file: the machine and operation.")]
DemOption = Annotated[Path, typer.Option("--dem", help="GeoTIFF DEM in a projected CRS.")]
LandingOption = Annotated[
    list[str] | None,
    typer.Option("--landing", help="A landing X,Y (the DEM's CRS or --landing-crs); repeatable."),
]
LandingCrsOption = Annotated[
    str | None, typer.Option("--landing-crs", help="CRS of the landings (EPSG:4326: lon,lat).")
]
BoundaryOption = Annotated[
    Path | None, typer.Option("--boundary", help="GeoJSON polygon of the unit.")
]
ConeRasterOption = Annotated[
    Path | None,
    typer.Option("--cone-index-raster", help="GeoTIFF of cone index (psi | kPa, the scenario's)."),
]
ConeOption = Annotated[
    float | None, typer.Option("--cone-index", help="One cone index (psi | kPa) everywhere.")
]
VolumeRasterOption = Annotated[
    Path | None, typer.Option("--volume-raster", help="GeoTIFF of volume [m³/ha].")
]
VolumeOption = Annotated[float | None, typer.Option("--volume", help="One volume [m³/ha].")]
ExcludeOption = Annotated[
    Path | None, typer.Option("--exclude", help="GeoJSON of ground not to enter (streams).")
]
ResolutionOption = Annotated[
    float | None, typer.Option("--resolution", help="Resample the DEM to this cell size.")
]
NeighboursOption = Annotated[
    Literal["8", "16"], typer.Option("--neighbours", help="Edges to 8 or 16 neighbours.")
]
ElevationOption = Annotated[
    Literal["m", "ft"] | None,
    typer.Option("--elevation-units", help="The DEM's z unit (default: the band's, else m)."),
]
TrailAreaOption = Annotated[
    float, typer.Option("--trail-area", min=0, help="Least area a drawn trail collects [ha].")
]
UnitsFileOption = Annotated[
    Path | None,
    typer.Option("--units-file", help="GeoJSON of many units: one plan (and Dask task) each."),
]
WorkersOption = Annotated[
    int | None, typer.Option("--workers", help="Units on a local Dask cluster of N processes.")
]
DaskOption = Annotated[
    str | None, typer.Option("--dask", help="Units on the Dask scheduler at ADDRESS.")
]
OutdirOption = Annotated[Path, typer.Option("-o", "--output", help="Folder for the outputs.")]
NoPictureOption = Annotated[bool, typer.Option("--no-picture", help="Do not draw plan.png.")]


def _choice(raster: Path | None, value: float | None, name: str) -> float | Path | None:
    if raster is not None and value is not None:
        raise fail_invalid(f"--{name}-raster and --{name}: give one of them")
    return raster if raster is not None else value


def _check(
    units_file: Path | None, boundary: Path | None, workers: int | None, dask: str | None
) -> None:
    if units_file is not None and boundary is not None:
        raise fail_invalid("--units-file and --boundary: give one of them")
    if (workers is not None or dask is not None) and units_file is None:
        raise fail_invalid("--workers and --dask run the units of --units-file; give one")
    if workers is not None and dask is not None:
        raise fail_invalid("--workers and --dask: give one of them")
    if workers is not None and workers < 1:
        raise fail_invalid(f"--workers {workers}: give at least 1")


def plan_command(
    scenario: ScenarioArgument,
    dem: DemOption,
    output: OutdirOption,
    landing: LandingOption = None,
    landing_crs: LandingCrsOption = None,
    boundary: BoundaryOption = None,
    cone_index_raster: ConeRasterOption = None,
    cone_index: ConeOption = None,
    volume_raster: VolumeRasterOption = None,
    volume: VolumeOption = None,
    exclude: ExcludeOption = None,
    resolution: ResolutionOption = None,
    neighbours: NeighboursOption = "8",
    elevation_units: ElevationOption = None,
    trail_area: TrailAreaOption = 0.25,
    units_file: UnitsFileOption = None,
    workers: WorkersOption = None,
    dask: DaskOption = None,
    no_picture: NoPictureOption = False,
    catalog: CatalogOption = None,
) -> None:
    """Route every cell of a harvest unit to its landing over a DEM with the scenario's
    machine: turn time, cost per unit, the trail network with its traffic and rut depth,
    and why the cells that cannot be reached are not. Writes GeoTIFFs, trails.geojson,
    summary.json and plan.png to the -o folder. Bad input: one line, exit 2."""
    from ..plan import PlanError
    from ..plan.inputs import parse_landing
    from ..plan.outputs import check_outdir

    _check(units_file, boundary, workers, dask)
    options: dict[str, Any] = {
        "landing_crs": landing_crs,
        "cone_index": _choice(cone_index_raster, cone_index, "cone-index"),
        "volume": _choice(volume_raster, volume, "volume"),
        "exclude": exclude,
        "resolution": resolution,
        "neighbours": int(neighbours),
        "elevation_units": elevation_units,
        "trail_area": trail_area,
    }
    named = [
        ("", scenario),
        ("--dem", dem),
        ("--boundary", boundary),
        ("--cone-index-raster", cone_index_raster),
        ("--volume-raster", volume_raster),
        ("--exclude", exclude),
        ("--units-file", units_file),
    ]
    _check_names(output, named)
    try:
        points = [parse_landing(text) for text in landing or []]
        check_outdir(output)
    except PlanError as exc:
        raise fail_invalid(str(exc)) from None
    _check_not_written(output, named, units_file is not None, catalog)
    sc = load_all([scenario], catalog)[0][1]
    if units_file is None:
        _one(sc, dem, points, boundary, options, output, not no_picture)
    else:
        _forest(sc, dem, points, units_file, options, output, not no_picture, (workers, dask))


#: The files plan writes in its -o folder (:func:`skidpc.plan.outputs.write_outputs`),
#: besides a cost raster per volume unit (``cost_per_m3.tif``, …); with --units-file,
#: these in a folder per unit, and ``forest.json``.
PLAN_FILES = frozenset(
    {
        "turn_time.tif",
        "reason.tif",
        "traffic.tif",
        "rut_depth.tif",
        "skid_distance.tif",
        "landing.tif",
        "trails.geojson",
        "plan.png",
        "summary.json",
    }
)
FOREST_FILE = "forest.json"
_COST_RASTER = re.compile(r"cost_per_[A-Za-z0-9]+\.tif")


def plan_writes(name: str) -> bool:
    """Whether plan writes a file of this name in its folder (of one unit)."""
    return name in PLAN_FILES or _COST_RASTER.fullmatch(name) is not None


def _written(output: Path, forest: bool) -> list[Path]:
    """The files in ``output`` (and, for a forest, in its folders) that plan would write
    over: those of :func:`plan_writes`' names, and ``forest.json``."""
    found: list[Path] = []
    try:
        if not output.is_dir():
            return []
        for path in output.iterdir():
            if plan_writes(path.name) or (forest and path.name == FOREST_FILE):
                found.append(path)
            elif forest and path.is_dir():
                found += [p for p in path.iterdir() if plan_writes(p.name)]
    except OSError:
        pass  # a folder that cannot be listed holds nothing plan can write over
    return found


def _label(option: str, path: Path) -> str:
    from .files import shown

    return f"{option} {shown(path)}" if option else shown(path)


def _check_names(output: Path, named: list[tuple[str, Path | None]]) -> None:
    """Exit 2 in one line when a file's name cannot be looked up (too long, a loop)."""
    from ..file_names import name_problem

    for option, path in [("-o", output), *named]:
        problem = None if path is None else name_problem(path)
        if problem is not None:
            assert path is not None
            raise fail_invalid(f"{_label(option, path)}: {problem}")


def _check_not_written(
    output: Path, named: list[tuple[str, Path | None]], forest: bool, catalog: list[Path] | None
) -> None:
    """Exit 2 in one line when plan would write one of its outputs over an input: the
    DEM, the boundary, a raster, the scenario named on the line (``--dem out/turn_time.tif
    -o out``), or one of the user's catalogue machines or tire tables."""
    from .files import same_file, shown, user_inputs

    targets = _written(output, forest)
    if not targets:
        return
    for option, path in named:
        for target in targets:
            if path is not None and same_file(target, path):
                raise fail_invalid(
                    f"{_label(option, path)}: is {target.relative_to(output)}, one of the files "
                    f"plan writes in -o {shown(output)}; refusing to overwrite it"
                )
    for path, words in user_inputs(catalog):
        for target in targets:
            if same_file(target, path):
                raise fail_invalid(
                    f"-o {shown(output)}: plan writes {target.relative_to(output)} there, "
                    f"which is {words}; refusing to overwrite it"
                )


def _one(
    sc: Any,
    dem: Path,
    points: list[tuple[float, float]],
    boundary: Path | None,
    options: dict[str, Any],
    output: Path,
    picture: bool,
) -> None:
    from ..plan import PlanError, plan, write_outputs

    try:
        result = plan(sc, dem, points, boundary=boundary, **options)
    except PlanError as exc:
        raise fail_invalid(str(exc)) from None
    write_outputs(result, output, picture=picture)
    _report(result)
    wrote(output)  # the one line of -o, as every command prints it
    if not result.summary.get("reachable_area_ha"):
        raise typer.Exit(EXIT_MODEL_ERROR)


def _forest(
    sc: Any,
    dem: Path,
    points: list[tuple[float, float]],
    units_file: Path,
    options: dict[str, Any],
    output: Path,
    picture: bool,
    cluster: tuple[int | None, str | None],
) -> None:
    import json

    from ..plan import PlanError, plan_units, write_outputs
    from ..plan.forest import forest_summary
    from .batch import dask_client

    try:
        with dask_client(*cluster) as client:
            results = plan_units(sc, dem, units_file, points, client=client, **options)
    except PlanError as exc:
        raise fail_invalid(str(exc)) from None
    output.mkdir(exist_ok=True)
    for name, result in results:
        write_outputs(result, output / name, picture=picture)
        _report(result, name)
    forest = forest_summary(results)
    (output / "forest.json").write_text(json.dumps(forest, indent=2) + "\n")
    say(
        f"{len(results)} units; forest totals in {output / 'forest.json'}, each unit's files in its folder"
    )
    wrote(output)


def _report(result: PlanResult, name: str | None = None) -> None:
    s = result.summary
    length = s["length_unit"]

    def n(key: str, digits: int = 1) -> str:
        v = s.get(key)
        return "-" if v is None else f"{v:,.{digits}f}"

    cost = next((k for k in ("cost_per_m3", "cost_per_mbf", "cost_per_ccf") if k in s), None)
    lines = [
        f"{name + ': ' if name else ''}reachable {n('reachable_area_ha')} of "
        f"{n('planned_area_ha')} ha, volume {n('reachable_volume_m3', 0)} m³, "
        f"mean skid {n('mean_skid_distance', 0)} {length}",
        f"  {n('turns', 0)} turns, {n('machine_hours')} machine hours, cost ${n('cost', 0)}"
        + (f", ${n(cost, 2)} per {cost.removeprefix('cost_per_')}" if cost else ""),
        f"  trails {n('trail_length', 0)} {length}, over the rut limit "
        f"{n('area_over_rut_limit_ha', 2)} ha",
    ]
    if s.get("unreachable_by_reason"):
        why = ", ".join(f"{k} {v}" for k, v in s["unreachable_by_reason"].items())
        lines.insert(1, f"  unreachable cells: {why}")
    say("\n".join(lines))
