"""The package installs itself: pyproject.toml declares every distribution the code imports (the
core for the services and the w2w command, extras for speech, training and tests), the
requirement files pin versions inside those ranges and the ones installed here, the core runs
with no extra installed, torch's CPU build is asked for where torch is installed, and a built
wheel carries the data files the services read."""

from __future__ import annotations

import ast
import importlib.metadata as md
import json
import shutil
import subprocess
import sys
import tomllib
import zipfile

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from tests.conftest import PAPER_1, ROOT

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
PROJECT = PYPROJECT["project"]
EXTRAS = PROJECT["optional-dependencies"]
PIN_FILES = ("requirements-runtime.txt", "requirements.txt", "requirements-torch.txt")
# import names of the extras' distributions: the core must run with none of them importable
EXTRA_MODULES = ("torch", "transformers", "safetensors", "sacrebleu", "vosk", "pocketsphinx", "pytest", "hypothesis",
                 "httpx", "yaml", "docker", "playwright", "jiwer", "jsonschema", "faster_whisper")


def declared(group: str | None = None) -> list[Requirement]:
    raw = PROJECT["dependencies"] if group is None else EXTRAS[group]
    return [r for r in map(Requirement, raw) if canonicalize_name(r.name) != "word2wave"]


def pins() -> dict[str, str]:
    out = {}
    for name in PIN_FILES:
        for line in (ROOT / name).read_text().splitlines():
            line = line.split("#")[0].strip()
            if line and not line.startswith("-"):
                r = Requirement(line)
                (spec,) = r.specifier
                assert spec.operator == "==", f"{name}: {line} is not pinned"
                out[canonicalize_name(r.name)] = spec.version
    return out


def third_party_imports() -> dict[str, set[str]]:
    """Top-level module names imported by the code (anywhere in a module), with where."""
    local = {"services", "shared", "tests"}
    found: dict[str, set[str]] = {}
    for path in [*ROOT.joinpath("services").rglob("*.py"), *ROOT.joinpath("shared").rglob("*.py")]:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in local and top not in sys.stdlib_module_names:
                    found.setdefault(top, set()).add(str(path.relative_to(ROOT)))
    return found


def test_every_imported_distribution_is_declared():
    names = {canonicalize_name(r.name) for group in (None, *EXTRAS) for r in declared(group)}
    dists = md.packages_distributions()
    for module, where in sorted(third_party_imports().items()):
        providers = {canonicalize_name(d) for d in dists.get(module, [])}
        assert providers & names, f"{module} (imported in {sorted(where)[0]}) comes from {providers or 'nowhere'}: " \
                                  "declare it in pyproject.toml"


def test_pins_lie_within_the_declared_ranges_and_are_what_is_installed():
    pinned = pins()
    for group in (None, *EXTRAS):
        for r in declared(group):
            name = canonicalize_name(r.name)
            assert name in pinned, f"{r.name} ({group or 'core'}) is pinned in none of {PIN_FILES}"
            assert r.specifier.contains(pinned[name], prereleases=True), f"{name}=={pinned[name]} is outside {r}"
    for name, version in pinned.items():
        assert md.version(name) == version, f"{name}: {md.version(name)} installed, {version} pinned"


def test_torch_comes_from_the_cpu_index():
    text = (ROOT / "requirements-torch.txt").read_text()
    assert "--extra-index-url https://download.pytorch.org/whl/cpu" in text and "torch==2.13.0+cpu" in text
    # only there: an index given in another file would be asked about every package in it
    assert not any(line.startswith("torch") for name in PIN_FILES[:2] for line in (ROOT / name).read_text().splitlines())
    assert "download.pytorch.org/whl/cpu" in (ROOT / "pyproject.toml").read_text()
    assert "download.pytorch.org/whl/cpu" in (ROOT / "README.md").read_text()
    assert md.version("torch").endswith("+cpu")


BLOCKER = f"""
import importlib.abc, sys
class NotInstalled(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {EXTRA_MODULES!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}} (an extra, not installed)", name=name)
sys.meta_path.insert(0, NotInstalled())
"""


def core_only(code: str) -> subprocess.CompletedProcess:
    """Python with none of the extras importable, as after a plain ``pip install .``."""
    return subprocess.run([sys.executable, "-c", BLOCKER + code], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)


def test_the_core_runs_without_any_extra(tmp_path):
    plan_file = tmp_path / "m.plan"
    r = core_only(f"""
import json
from services.cli import main
from shared.manifest import SERVICES, load_object
for service in SERVICES:  # every service's settings and main import with the core alone
    load_object(service.settings), load_object(service.main)
assert main(["plan", "--tokens", {PAPER_1!r}, "--format", "qgc", "-o", {str(plan_file)!r}]) == 0
assert main(["import", {str(plan_file)!r}]) == 0
assert main(["corpus", "--n", "3", "-o", {str(tmp_path / "c.jsonl")!r}]) == 0
from services.translator.translate import Translator
print(json.dumps(Translator(backend="ctranslate2", device="cpu").translate(
    "Start at 38.7969 N, 75.1538 W, move south 30 m, end at 38.7968 N, 75.1535 W").tokens))
from services.asr.select import open_engine
from services.asr.engines import EngineError
try:
    open_engine("pocketsphinx", None)
except EngineError as exc:
    print("speech:", exc)
""")
    assert r.returncode == 0, r.stderr[-3000:]
    lines = r.stdout.splitlines()
    assert lines[0].startswith("[S: 38.7969, -75.1538]") and json.loads(lines[-2]).startswith("[S: 38.7969")
    assert lines[-1] == "speech: the pocketsphinx package is not installed: pip install 'word2wave[speech]'"


def test_a_built_wheel_carries_the_data_the_services_read(tmp_path):
    source = tmp_path / "src"  # a copy: building writes build/ and egg-info beside the sources
    for part in ("services", "shared"):
        shutil.copytree(ROOT / part, source / part, ignore=shutil.ignore_patterns("node_modules", "__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", source)
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w",
                        str(tmp_path), str(source)], capture_output=True, text=True, timeout=300)
    if r.returncode != 0 and "No module named" in r.stderr:
        pytest.skip(f"cannot build here: {r.stderr.strip().splitlines()[-1]}")
    assert r.returncode == 0, r.stderr[-2000:]
    (wheel,) = tmp_path.glob("word2wave-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in ("services/translator/checkpoint/ct2-int8/model.bin", "services/translator/checkpoint/model.safetensors",
                   "services/translator/checkpoint/tokenizer.json", "services/asr/data/mission-3gram.arpa",
                   "services/asr/data/mission-words.txt", "services/planner/default_vehicle.toml",
                   "services/ui/web/static/index.html", "services/ui/web/static/app.js"):
        assert needed in names, f"{needed} is not in the wheel"
    metadata = zipfile.ZipFile(wheel).read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    assert "Provides-Extra: speech" in metadata and "Provides-Extra: train" in metadata
