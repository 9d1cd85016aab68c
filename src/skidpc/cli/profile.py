"""``skidpc profile``: ``[[segment]]`` tables from a GPX track or a line on a DEM.

The work is :mod:`skidpc.terrain`'s (imported when the command runs: gpxpy, pyproj,
shapely and rasterio load only here). Every bad input is one line naming the file and
exit 2 (``fail_invalid``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import typer

from .common import CatalogOption, OutputOption, Units, emit, fail_invalid, lazy_resolver

Soil = Literal["fine", "coarse"]
Traffic = Literal["single", "multiple"]
ElevationUnit = Literal["m", "ft"]


def _read_into(into: Path, units: Units | None) -> tuple[dict[str, Any], str]:
    """The scenario to put the segments into, as plain data, and the units to use."""
    from ..scenario import ScenarioError
    from ..scenario.files import read_raw

    try:
        raw = read_raw(into)
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None
    if not isinstance(raw, dict):
        raise fail_invalid(f"{into}: not a scenario (a TOML table or JSON object)")
    system = str(raw.get("units", "us"))
    if units is not None and units != system:
        raise fail_invalid(
            f"--units {units}: {into} is in {system} units; the segments take the "
            "scenario's units (leave out --units)"
        )
    return raw, system


def _merged(
    raw: dict[str, Any], tables: list[dict[str, Any]], into: Path, catalog: Any
) -> dict[str, Any]:
    """The scenario with its segments replaced, checked as ``skidpc validate`` does."""
    from ..scenario import ScenarioError
    from ..scenario.files import apply_preset
    from ..scenario.validate import validate_scenario

    merged = {**raw, "segment": tables}
    try:
        validate_scenario(apply_preset(merged, lazy_resolver(catalog), str(into)), str(into))
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None
    return merged


def _write(data: dict[str, Any], header: str, output: Path | None) -> None:
    """TOML after the header comment, or JSON (no comment) for an ``-o *.json`` file."""
    if output is not None and output.suffix.lower() == ".json":
        import json

        emit(json.dumps(data, indent=2) + "\n", output)
        return
    emit(header + to_toml(data), output)


def to_toml(data: dict[str, Any]) -> str:
    """TOML with the segments as ``[[segment]]`` tables, last, one key a line (tomli_w
    writes short tables inline, as ``segment = [{ ... }]``)."""
    import tomli_w

    rest = {k: v for k, v in data.items() if k != "segment"}
    blocks = [tomli_w.dumps(rest)] if rest else []
    for table in data.get("segment", []):
        blocks.append("[[segment]]\n" + "".join(tomli_w.dumps({k: v}) for k, v in table.items()))
    return "\n".join(blocks)


GpxOption = Annotated[
    Path | None, typer.Option("--gpx", help="GPX track with elevations.", dir_okay=False)
]
DemOption = Annotated[
    Path | None, typer.Option("--dem", help="GeoTIFF elevation model.", dir_okay=False)
]
LineOption = Annotated[
    Path | None,
    typer.Option("--line", help="The trail on the DEM: GeoJSON or GPX.", dir_okay=False),
]
ReverseOption = Annotated[
    bool, typer.Option("--reverse", help="The line runs from the landing: turn it.")
]
SegmentLengthOption = Annotated[
    float | None, typer.Option("--segment-length", help="Cut every L (ft | m).")
]
SlopeBreakOption = Annotated[
    float | None,
    typer.Option("--slope-break", help="Cut where the grade changes by more than P points."),
]
MinLengthOption = Annotated[
    float | None, typer.Option("--min-length", help="Shortest segment (ft | m).")
]
ConeIndexOption = Annotated[
    float | None, typer.Option("--cone-index", help="Cone index of every segment (psi | kPa).")
]
ConeIndexRasterOption = Annotated[
    Path | None,
    typer.Option("--cone-index-raster", help="GeoTIFF of cone index (psi | kPa): segment means."),
]
SoilOption = Annotated[Soil | None, typer.Option("--soil", help="fine or coarse.")]
TrafficOption = Annotated[Traffic | None, typer.Option("--traffic", help="single or multiple.")]
SlashOption = Annotated[float | None, typer.Option("--slash", help="tons/acre | t/ha.")]
MaxRutDepthOption = Annotated[float | None, typer.Option("--max-rut-depth", help="in | cm.")]
UnitsOption = Annotated[
    Units | None,
    typer.Option("--units", help="us (ft) or si (m); default us, or the --into scenario's."),
]
ElevationUnitsOption = Annotated[
    ElevationUnit | None,
    typer.Option("--elevation-units", help="The DEM's z unit (default: the band's, else m)."),
]
IntoOption = Annotated[
    Path | None, typer.Option("--into", help="Put the segments into this scenario.")
]


def _check_output(output: Path | None, *inputs: Path | None) -> None:
    """-o must not be one of the command's inputs (the track, line, DEM, raster or the
    --into scenario): refused in one line, exit 2, the input untouched."""
    if output is None:
        return
    from .files import output_problem

    given = [p for p in inputs if p is not None]
    problem = output_problem(output, given, "-o", "one of this command's inputs")
    if problem is not None:
        raise fail_invalid(problem)


def profile_command(
    gpx: GpxOption = None,
    dem: DemOption = None,
    line: LineOption = None,
    reverse: ReverseOption = False,
    segment_length: SegmentLengthOption = None,
    slope_break: SlopeBreakOption = None,
    min_length: MinLengthOption = None,
    cone_index: ConeIndexOption = None,
    cone_index_raster: ConeIndexRasterOption = None,
    soil: SoilOption = None,
    traffic: TrafficOption = None,
    slash: SlashOption = None,
    max_rut_depth: MaxRutDepthOption = None,
    units: UnitsOption = None,
    elevation_units: ElevationUnitsOption = None,
    into: IntoOption = None,
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """The segment tables of a trail from a GPX track (--gpx) or a line on a
    DEM (--dem --line), from the loading point to the landing; cut by --segment-length
    or by --slope-break with --min-length. With --into, the scenario with these segments.
    Every bad input: one line naming the file, exit 2."""
    _check_output(output, gpx, dem, line, into, cone_index_raster)
    raw, system = _read_into(into, units) if into is not None else (None, None)
    system = system or units or "us"
    from ..terrain import TerrainError, build_profile, segments_of
    from ..terrain.options import check_numbers

    numbers = {
        "segment_length": segment_length,
        "slope_break": slope_break,
        "min_length": min_length,
        "cone_index": cone_index,
        "slash": slash,
        "max_rut_depth": max_rut_depth,
    }
    try:
        check_numbers(numbers, system)  # before any file is read
        profile = build_profile(
            gpx=gpx,
            line=line,
            dem=dem,
            reverse=reverse,
            elevation_unit=elevation_units,
        )
        tables = segments_of(
            profile,
            units="si" if system == "si" else "us",
            segment_length=segment_length,
            slope_break=slope_break,
            min_length=min_length,
            cone_index=cone_index,
            cone_index_raster=cone_index_raster,
            soil=soil,
            traffic=traffic,
            slash=slash,
            max_rut_depth=max_rut_depth,
        )
    except TerrainError as exc:
        raise fail_invalid(str(exc)) from None
    header = _header(profile.source, reverse, tables, system)
    if raw is not None and into is not None:
        trail = (
            gpx.name
            if gpx is not None
            else f"{line.name if line else ''} on {dem.name if dem else ''}"
        )
        old = raw.get("title")
        if isinstance(old, str) and old:
            header += f"# --into {into.name}, whose title was: {' '.join(old.split())}\n"
        raw = {**raw, "title": trail_title(trail, tables, system, into.name)}
        _write(_merged(raw, tables, into, catalog), header, output)
    else:
        _write({"segment": tables}, header, output)


def trail_title(trail: str, tables: list[dict[str, Any]], system: str, into: str) -> str:
    """The title of a scenario given a new trail by ``profile --into``: the old one told
    of the old trail (its length, its segments, downhill or uphill)."""
    total = sum(t["distance"] for t in tables)
    unit = "m" if system == "si" else "ft"
    count = f"{len(tables)} segment{'s' if len(tables) != 1 else ''}"
    return f"Trail from {trail}, {count}, {total:,.0f} {unit}, the machine and load of {into}"


def _header(source: str, reverse: bool, tables: list[dict[str, Any]], system: str) -> str:
    total = sum(t["distance"] for t in tables)
    unit = "m" if system == "si" else "ft"
    return (
        f"# skidpc profile: {source}{' (reversed)' if reverse else ''}, "
        f'{len(tables)} segments, {total:.2f} {unit} along the ground, units = "{system}"\n'
    )
