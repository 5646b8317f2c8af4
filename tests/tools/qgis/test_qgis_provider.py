"""The QGIS plugin, headless: `qgis_process` (QGIS 3.22, QT_QPA_PLATFORM=offscreen) with a fresh profile enables
the plugin, lists its algorithms, and runs them on the sample; what they write is what the tool writes. Run by
ctest with PYTHONPATH at the build's python/ folder, CITYMORPH_TOOL, CITYMORPH_SAMPLE and CITYMORPH_QGIS_PLUGINS
(the folder holding citymorph_qgis) set."""

import json
import os
import shutil
import subprocess

import pytest

TOOL = os.environ["CITYMORPH_TOOL"]
SAMPLE = os.environ["CITYMORPH_SAMPLE"]


def qgis_process():
    # Debian 12's /usr/bin/qgis_process wrapper passes --noversioncheck, which the program refuses: call the
    # program itself.
    for name in ("qgis_process.bin", "qgis_process"):
        if shutil.which(name):
            return shutil.which(name)
    pytest.fail("qgis_process is not installed (scripts/setup.sh --tests installs qgis)")


@pytest.fixture(scope="module")
def qgis(tmp_path_factory):
    home = tmp_path_factory.mktemp("home")
    env = dict(os.environ, HOME=str(home), QT_QPA_PLATFORM="offscreen", XDG_RUNTIME_DIR=str(home),
               QGIS_PLUGINPATH=os.environ["CITYMORPH_QGIS_PLUGINS"])
    program = qgis_process()

    def run(*args):
        done = subprocess.run([program, *args], env=env, capture_output=True, text=True, timeout=600)
        return done.returncode, done.stdout + done.stderr

    code, out = run("plugins", "enable", "citymorph_qgis")
    assert code == 0, out
    return run


def tool(*args, cwd):
    done = subprocess.run([TOOL, *args], cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_provider_lists_its_three_algorithms(qgis):
    code, out = qgis("list")
    assert code == 0, out
    for algorithm in ("citymorph:footprints_to_cfd_model", "citymorph:validate", "citymorph:openfoam_case"):
        assert algorithm in out, out
    code, out = qgis("help", "citymorph:footprints_to_cfd_model")
    assert code == 0 and "min_area" in out and "--min-area" in out, out


def test_footprints_to_cfd_model_writes_what_the_tool_writes(qgis, tmp_path):
    (tmp_path / "qgis").mkdir()
    (tmp_path / "cli").mkdir()
    code, out = qgis("run", "citymorph:footprints_to_cfd_model", "--", f"INPUT={SAMPLE}",
                     f"OUTPUT_STEP={tmp_path / 'qgis' / 'model.step'}",
                     f"OUTPUT_FOOTPRINTS={tmp_path / 'qgis' / 'model.geojson'}",
                     f"REPORT={tmp_path / 'qgis' / 'report.html'}")
    assert code == 0, out
    tool("convert", SAMPLE, "-o", "model.step", "-o", "model.geojson", cwd=tmp_path / "cli")
    for name in ("model.geojson", "model.step"):
        assert (tmp_path / "qgis" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert (tmp_path / "qgis" / "report.html").stat().st_size > 1000


def test_table_parameters_reach_the_run(qgis, tmp_path):
    (tmp_path / "qgis").mkdir()
    (tmp_path / "cli").mkdir()
    code, out = qgis("run", "citymorph:footprints_to_cfd_model", "--", f"INPUT={SAMPLE}", "min_area=400",
                     "cluster=1", f"OUTPUT_FOOTPRINTS={tmp_path / 'qgis' / 'big.geojson'}")
    assert code == 0, out
    tool("convert", SAMPLE, "--min-area", "400", "--cluster", "off", "-o", "big.geojson", cwd=tmp_path / "cli")
    tool("convert", SAMPLE, "-o", "all.geojson", cwd=tmp_path / "cli")
    ours = (tmp_path / "qgis" / "big.geojson").read_bytes()
    assert ours == (tmp_path / "cli" / "big.geojson").read_bytes()
    fewer = len(json.loads(ours)["features"])
    assert fewer < len(json.loads((tmp_path / "cli" / "all.geojson").read_text())["features"])


def test_validate_passes_good_solids_and_fails_on_errors(qgis, tmp_path):
    tool("convert", SAMPLE, "-o", "model.step", cwd=tmp_path)
    code, out = qgis("run", "citymorph:validate", "--", f"SOLIDS={tmp_path / 'model.step'}")
    assert code == 0, out
    broken = tmp_path / "broken.geojson"
    square = lambda x: [[[x, 0], [x + 30, 0], [x + 30, 30], [x, 30], [x, 0]]]  # noqa: E731
    broken.write_text(json.dumps({
        "type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "EPSG:32618"}},
        "features": [{"type": "Feature", "properties": {"height": 10},
                      "geometry": {"type": "Polygon", "coordinates": square(500000 + x)}} for x in (0, 10)]}))
    code, out = qgis("run", "citymorph:validate", "--", f"INPUT={broken}")
    assert code != 0 and "validation errors remain" in out, out


def test_openfoam_case_writes_a_case(qgis, tmp_path):
    code, out = qgis("run", "citymorph:openfoam_case", "--", f"INPUT={SAMPLE}", f"OUTPUT_CASE={tmp_path / 'case'}")
    assert code == 0, out
    assert (tmp_path / "case" / "system" / "blockMeshDict").exists()
    assert (tmp_path / "case" / "case.foam").exists()
