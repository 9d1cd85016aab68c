"""Hostile terrain input (issue 24, item 1): a seeded subset of ``benchmarks/fuzz_terrain.py``
(mutated GPX tracks, GeoJSON lines and GeoTIFF DEMs through the page's upload handling), and
one test for each rule it found."""

from __future__ import annotations

import pytest

from skidpc.terrain import TerrainError, profile_from_upload
from skidpc.terrain.errors import MAX_ECHO

from .conftest import benchmark_module

fuzz = benchmark_module("fuzz_terrain")
GPX = ("trail.gpx", fuzz.GPX)
FORM = {"segment_length": "100", "cone_index": "150"}


@pytest.mark.filterwarnings("ignore::Warning")  # GDAL's NotGeoreferencedWarning on mutants
def test_a_seeded_subset_of_mutated_terrain_files_finds_nothing() -> None:
    report = fuzz.fuzz(300, seed=24)
    assert report["cases"] == 300 and min(report["by_input"].values()) > 50
    assert report["findings"] == []


def test_a_cut_into_more_segments_than_a_scenario_holds_is_refused_before_it_is_made() -> None:
    # the bundled track is about 1,970 ft long; a first elevation of 1e7 m makes it ~1e7 m
    # of slope distance, which 1 ft segments would cut into ~3.3e7
    text = fuzz.GPX.replace(b"<ele>300.0</ele>", b"<ele>1e7</ele>")
    with pytest.raises(TerrainError, match=r"more than a scenario may hold \(10,000\)"):
        profile_from_upload({"gpx": ("t.gpx", text)}, {**FORM, "segment_length": "1"})


@pytest.mark.parametrize("length", ["0.01", "5e-324", "1e-300", "-0.0"])
def test_a_segment_length_under_one_foot_is_refused_naming_the_field(length: str) -> None:
    # 5e-324 ft is 0 m: the count of segments divided by zero (ZeroDivisionError)
    with pytest.raises(TerrainError) as refused:
        profile_from_upload({"gpx": GPX}, {**FORM, "segment_length": length})
    assert str(refused.value) == f"segment_length = '{length}': must be from 1 to 100,000 ft"


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("slash", "inf", "slash = 'inf': not a finite number"),
        ("slash", "1e9", "slash = '1e9': must be from 0 to 1,000 tons/acre"),
        ("max_rut_depth", "0", "max_rut_depth = '0': must be > 0 and at most 2,000 in"),
        ("cone_index", "1e300", "cone_index = '1e300': must be > 0 and at most 20,000 psi"),
        ("min_length", "-1", "min_length = '-1': must be from 0 to 100,000 ft"),
    ],
)
def test_every_numeric_field_is_refused_out_of_the_scenarios_range(
    field: str, value: str, message: str
) -> None:
    with pytest.raises(TerrainError) as refused:
        profile_from_upload({"gpx": GPX}, {**FORM, field: value})
    assert str(refused.value) == message


def test_a_geojson_integer_of_5000_digits_is_a_refusal_not_a_value_error() -> None:
    big = b'{"type":"LineString","coordinates":[[1' + b"0" * 5000 + b",2],[3,4]]}"
    with pytest.raises(TerrainError, match=r"^big.geojson: a coordinate is not a finite number"):
        profile_from_upload({"line": ("big.geojson", big), "dem": ("dem.tif", fuzz.DEM)}, FORM)


@pytest.mark.parametrize("name", ["a" * 300 + ".gpx", "..", "."])
def test_an_uploaded_file_name_that_cannot_name_a_file_is_stored_under_the_default(
    name: str,
) -> None:
    # a name over 255 bytes was an OSError, ".." an IsADirectoryError
    answer = profile_from_upload({"gpx": (name, fuzz.GPX)}, FORM)
    assert answer["segments"]


def test_a_trail_of_absurd_length_is_refused_without_allocating_its_breaks() -> None:
    # elevations of 1e300 m make the slope distance overflow (inf) or exceed any array
    text = fuzz.GPX.replace(b"<ele>300.0</ele>", b"<ele>1e300</ele>")
    with pytest.raises(TerrainError, match="not a finite number|more than a scenario"):
        profile_from_upload({"gpx": ("t.gpx", text)}, FORM)


def test_geojson_nested_too_deeply_is_a_refusal() -> None:
    deep = b'{"type": "LineString", "coordinates": ' + b"[" * 100_000 + b"]" * 100_000 + b"}"
    with pytest.raises(TerrainError, match="nest too deeply"):
        profile_from_upload({"line": ("l.geojson", deep), "dem": ("dem.tif", fuzz.DEM)}, FORM)


@pytest.mark.parametrize("field", ["segment_length", "cone_index", "units"])
def test_a_long_form_value_is_echoed_clipped(field: str) -> None:
    with pytest.raises(TerrainError) as refused:
        profile_from_upload({"gpx": GPX}, {**FORM, field: "x" * 5000})
    message = str(refused.value)
    assert message.startswith(f"{field} = 'xxx") and "…" in message
    assert len(message) < MAX_ECHO + 80


def test_a_dem_of_tiny_cells_is_refused_before_the_line_is_densified(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # a mutated DEM's transform may give cells of 1e-9 m: the 650 m stream line would be
    # densified to 6.5e11 points (GEOS refused with GEOSException; memory besides)
    from skidpc.terrain import raster

    monkeypatch.setattr(raster, "cell_size", lambda ds: 1e-9)
    files = {"line": ("line.geojson", fuzz.LINE), "dem": ("dem.tif", fuzz.DEM)}
    with pytest.raises(TerrainError, match=r"more than 1,000,000 points to sample"):
        profile_from_upload(files, FORM)


def test_an_astronomical_segment_count_is_said_in_a_short_number() -> None:
    # an elevation of 1e300 m at one point: ~2e300 m of slope distance in 1 ft pieces
    text = fuzz.GPX.replace(b"<ele>300.0</ele>", b"<ele>1e300</ele>", 1)
    with pytest.raises(TerrainError) as refused:
        profile_from_upload({"gpx": ("t.gpx", text)}, {**FORM, "segment_length": "1"})
    message = str(refused.value)
    assert "segments, more than a scenario may hold" in message and "e+30" in message
    assert len(message) < 200
