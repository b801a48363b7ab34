import json
import subprocess
import sys

from tests.conftest import PAPER_1, ROOT


def w2w(*args):
    return subprocess.run([sys.executable, "-m", "services.cli", *args], cwd=ROOT, capture_output=True, text=True, timeout=120)


def test_plan_json():
    r = w2w("plan", "--tokens", PAPER_1)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) >= {"waypoints", "stats", "checks"}
    assert out["waypoints"][0] == {"lat": 38.7969, "lon": -75.1538, "depth_m": 0.0, "altitude_m": None,
                                   "speed_mps": 1.0, "command": 0}
    assert out["checks"] == []


def test_plan_with_error_exits_1_and_still_prints_checks():
    r = w2w("plan", "--tokens", "[S: 38.8, -75.1] [Az: d, 400] [E: 38.8, -75.1]")
    assert r.returncode == 1
    checks = json.loads(r.stdout)["checks"]
    assert checks[0]["code"] == "VEHICLE_MAX_DEPTH" and checks[0]["level"] == "error" and checks[0]["command"] == 1


def test_unparsable_tokens_exit_2_with_one_line():
    r = w2w("plan", "--tokens", "[S: 38.8 -75.1]")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr and "column 10" in r.stderr


def test_formats_to_files(tmp_path):
    for fmt, check in [("geojson", lambda t: json.loads(t)["type"] == "FeatureCollection"),
                       ("qgc", lambda t: json.loads(t)["fileType"] == "Plan"),
                       ("waypoints", lambda t: t.startswith("QGC WPL 110\n0\t1\t0\t16\t")),
                       ("kml", lambda t: t.startswith("<?xml")),
                       ("csv", lambda t: t.startswith("seq,command"))]:
        out = tmp_path / f"m.{fmt}"
        r = w2w("plan", "--tokens", PAPER_1, "--format", fmt, "-o", str(out))
        assert r.returncode == 0, r.stderr
        assert check(out.read_text())


def test_bad_vehicle_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "v.toml"
    bad.write_text("max_depth_m = [")
    r = w2w("plan", "--tokens", PAPER_1, "--vehicle", str(bad))
    assert r.returncode == 2 and "not valid TOML" in r.stderr and "Traceback" not in r.stderr
    r = w2w("plan", "--tokens", PAPER_1, "--geofence", str(tmp_path / "nope.geojson"))
    assert r.returncode == 2 and "cannot read geofence" in r.stderr


def test_import_gives_tokens_back_and_refuses_what_does_not_map(tmp_path):
    plan_file = tmp_path / "m.plan"
    assert w2w("plan", "--tokens", PAPER_1, "--format", "qgc", "-o", str(plan_file)).returncode == 0
    r = w2w("import", str(plan_file))
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1] [Mv: 180, 30, 1, n, n]")
    again = w2w("plan", "--tokens", r.stdout.strip(), "--format", "qgc")
    assert json.loads(again.stdout)["mission"]["items"] == json.loads(plan_file.read_text())["mission"]["items"]
    doc = json.loads(plan_file.read_text())
    doc["mission"]["items"][3] = {"type": "ComplexItem", "complexItemType": "survey"}
    plan_file.write_text(json.dumps(doc))
    r = w2w("import", str(plan_file))
    assert r.returncode == 2 and r.stdout == "" and "Traceback" not in r.stderr
    assert r.stderr == "w2w import: item 4: QGroundControl's survey pattern has no W2W command (W2W's patterns are its tracks, circles and spirals)\n"
    r = w2w("import", str(tmp_path / "m.kml"))
    assert r.returncode == 2 and "cannot tell its format" in r.stderr
