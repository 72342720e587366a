"""The CF checker (cfchecker, the reference implementation of CF's conformance rules) on a
chunk file and a sweep file with every observable group, ragged contact arrays included.

Opt-in (PIPECLOG_CF_TEST=1; .ci/run installs cfchecker and the udunits2 library it needs).
The checker's standard-name, area-type and region tables are downloaded by default; with no
network here they are given as empty tables: pipeclog's variables use no standard_name,
area type or region, so nothing is lost (a standard_name added later would be reported as
unknown, and fail this test, until a real table is given).
"""

import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(os.environ.get("PIPECLOG_CF_TEST") != "1",
                                reason="opt-in: PIPECLOG_CF_TEST=1 (needs cfchecker)")

TABLES = {
    "sn.xml": "<standard_name_table><version_number>0</version_number><last_modified>"
              "2026-01-01T00:00:00Z</last_modified></standard_name_table>",
    "area.xml": "<area_type_table><version_number>0</version_number><date>2026-01-01"
                "</date></area_type_table>",
    "region.xml": "<standardized_region_list><version_number>0</version_number><date>"
                  "2026-01-01</date></standardized_region_list>",
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    from pipeclog.data import io
    from pipeclog.model.protocol import PipePoint
    from pipeclog.model.settings import preset
    from pipeclog.pipeline.chunks import aggregate, simulate_chunk

    tmp = tmp_path_factory.mktemp("cf")
    chunks = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for x in (2.6, 2.8):  # clogged trials, so the arch and bulk contact arrays are filled
            ds = simulate_chunk(PipePoint(0.01, x, 0.9, 20), 4, preset("fast"), sweep="cf",
                                observables=("core", "arch", "bulk"))
            chunks.append(io.write_dataset(ds, tmp / f"chunk_{x}.nc"))
    sweep = aggregate(chunks, sweep="cf")
    assert int(sweep["arch_contact_count"].sum()) > 0
    # spheres (dimension 3) with their own group, clogging at D/d = 2.1, mu = 0.8
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = simulate_chunk(PipePoint(0.01, 2.1, 0.8, 20, dimension=3), 6, preset("fast"),
                            sweep="cf3", observables=("core", "spheres"))
    sphere_chunk = io.write_dataset(ds, tmp / "chunk_spheres.nc")
    spheres = aggregate([sphere_chunk], sweep="cf3")
    assert int(spheres["bed_contact_count"].sum()) > 0
    for name, text in TABLES.items():
        (tmp / name).write_text('<?xml version="1.0"?>\n' + text + "\n")
    return tmp, [chunks[0], io.write_dataset(sweep, tmp / "sweep.nc"), sphere_chunk,
                 io.write_dataset(spheres, tmp / "sweep_spheres.nc")]


@pytest.mark.parametrize("kind", [0, 1, 2, 3],
                         ids=["chunk", "sweep", "sphere_chunk", "sphere_sweep"])
def test_cf_checker_finds_no_error_and_no_warning(files, kind):
    tmp, paths = files
    checker = str(Path(sys.executable).with_name("cfchecks"))
    out = subprocess.run(
        [checker, "-v", "auto", "-s", str(tmp / "sn.xml"), "-a", str(tmp / "area.xml"),
         "-r", str(tmp / "region.xml"), str(paths[kind])],
        capture_output=True, text=True, timeout=300)
    text = out.stdout + out.stderr
    assert "Checking against CF Version CF-1.8" in text, text
    assert "ERRORS detected: 0" in text, text
    assert "WARNINGS given: 0" in text, text
