"""Every command in the language's registry, walked through everything that must know it: the
parser and printer, the validator, the planner (geometry step, closed-form size, vehicle checks,
mission items), every export and import, the translator's compact target and generator, and
the page's legend. A command added to `shared.language.COMMANDS` that one of them misses fails
here, naming the command and the part."""

from __future__ import annotations

from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from services.planner.exports import FORMATS
from services.planner.geometry import plan_mission
from services.planner.limits import command_size
from services.planner.mission_items import mission_items
from services.planner.pipeline import plan_and_check
from services.translator import corpus
from services.translator.compact import ROLES, SYMBOLS, CompactError, target_vocabulary
from services.translator.dataset import to_pair
from services.translator.evaluate import Report
from shared.bus import MemoryBus
from shared.language import COMMANDS, FIELDS, Level, Mission, parse_mission, print_mission, spec_of, validate_mission

START, END = COMMANDS["S"].example(), COMMANDS["E"].example()
LEG = next(s for s in COMMANDS.values() if s.sets_leg).example()


def mission_with(symbol: str) -> Mission:
    """A valid mission holding the command: after a start and a leg (what a track repeats)."""
    spec = COMMANDS[symbol]
    if spec.starts or spec.ends:
        return Mission(commands=(START, LEG, END))
    return Mission(commands=(START, LEG, spec.example(), END))


def index_of(mission: Mission, symbol: str) -> int:
    return next(i for i, c in enumerate(mission.commands) if c.kind == symbol)


SYMBOL_LIST = list(COMMANDS)


def test_the_registry_is_consistent():
    # the compact vocabulary is built in this order: a trained model needs it kept, a new command goes last
    assert SYMBOL_LIST[:7] == ["S", "E", "Mv", "Tr", "Az", "Cr", "Sp"]
    assert SYMBOLS == tuple(SYMBOL_LIST)
    for symbol, spec in COMMANDS.items():
        assert spec.model.model_fields["kind"].default == symbol
        assert set(spec.args) == set(spec.model.model_fields) - {"kind"}, f"{symbol}: args and model fields differ"
        for name in spec.args:
            assert name in FIELDS, f"{symbol}.{name} has no FieldSpec"
            assert FIELDS[name].example is not None, f"{symbol}.{name} has no example value"
    assert sum(s.starts for s in COMMANDS.values()) == 1 and sum(s.ends for s in COMMANDS.values()) == 1


@pytest.mark.parametrize("symbol", SYMBOL_LIST)
def test_parse_and_print(symbol):
    spec = COMMANDS[symbol]
    command = spec.example()
    tokens = print_mission([command])
    assert tokens.startswith(f"[{symbol}: ")
    assert parse_mission(tokens).commands == (command,)
    for alias in spec.aliases:
        assert parse_mission(tokens.replace(f"[{symbol}:", f"[{alias}:")).commands == (command,)
    mission = mission_with(symbol)
    assert parse_mission(print_mission(mission)) == mission


@pytest.mark.parametrize("symbol", SYMBOL_LIST)
def test_validate_checks_every_ranged_field(symbol):
    spec = COMMANDS[symbol]
    assert validate_mission(mission_with(symbol)) == []
    for name in spec.args:
        rule = FIELDS[name].range
        if rule is None or spec.arg_kind(name) == "z" and spec.example().z_m is None:
            continue
        bad = next(v for v in (-1e6, -1.0, 0.0, 1e6) if not rule[1](v))
        command = spec.model(**{**spec.example().model_dump(exclude={"kind"}), name: bad})
        codes = [i.code for i in validate_mission(Mission(commands=(START, LEG, command, END)))]
        assert rule[0] in codes, f"{symbol}.{name} = {bad} is not refused with {rule[0]}"


@pytest.mark.parametrize("symbol", SYMBOL_LIST)
def test_plan_places_it_within_its_closed_form_size(symbol):
    mission = mission_with(symbol)
    plan = plan_mission(mission)
    assert not [i for i in plan.checks if i.level == Level.ERROR], plan.checks
    k = index_of(mission, symbol)
    placed = [w for w in plan.waypoints if w.command == k]
    assert placed, f"{symbol} placed no waypoint"
    last_leg = LEG.distance_m if k > 1 else None
    assert command_size(mission.commands[k], last_leg).waypoints >= len(placed)
    full = plan_and_check(mission)  # the vehicle's checks know its fields
    assert not [i for i in full.checks if i.level == Level.ERROR], full.checks
    assert mission_items(mission, plan), f"{symbol}: no mission items"


@pytest.mark.parametrize("symbol", SYMBOL_LIST)
@pytest.mark.parametrize("fmt", list(FORMATS))
def test_every_export_writes_it_and_the_readable_ones_read_back(symbol, fmt):
    mission = mission_with(symbol)
    plan = plan_mission(mission)
    f = FORMATS[fmt]
    text = f.write(mission, plan)
    assert text.strip()
    if f.reader is not None:
        back = f.read(text)
        assert spec_of(back.commands[0]).starts and spec_of(back.commands[-1]).ends
        assert plan_mission(back).waypoints[-1].lat == pytest.approx(plan.waypoints[-1].lat, abs=1e-6)


def test_the_compact_target_has_every_symbol_and_role():
    vocabulary = target_vocabulary(1, 1, 1)
    assert set(SYMBOLS) <= set(vocabulary)
    for spec in COMMANDS.values():
        for name in spec.args:
            assert set(FIELDS[name].compact_roles) <= set(ROLES) <= set(vocabulary)


@pytest.mark.parametrize("symbol", SYMBOL_LIST)
def test_the_generator_says_it_and_the_compact_form_round_trips(symbol):
    spec = COMMANDS[symbol]
    if not (spec.starts or spec.ends):
        assert symbol in dict(corpus.MIXED), f"{symbol}: the generator's mixed missions never draw it"
    found, failed = 0, []
    for ex in corpus.generate(400, seed=3):
        if ex.mission is not None and any(c.kind == symbol for c in ex.mission.commands):
            try:
                words, target = to_pair(ex)  # encodes and decodes; a changed mission raises
            except CompactError as exc:  # the generator's known slips (a rounded value the text lacks)
                failed.append(str(exc))
                continue
            assert symbol in target and words
            found += 1
    assert found >= 3 and len(failed) <= found / 10, f"{symbol}: {found} round trips, failures: {failed}"


def test_evaluation_reports_every_command():
    report = Report()
    for symbol in SYMBOL_LIST:
        report.per_command[symbol]["total"] += 1
    table = report.table()
    for symbol in SYMBOL_LIST:
        assert f"\n{symbol:<7} " in table


def test_the_page_legend_lists_every_command_from_the_registry():
    from services.ui.app import UISettings, create_app

    with TestClient(create_app(UISettings(vessel="v"), bus=MemoryBus("v")), base_url="http://127.0.0.1:8000") as client:
        listed = client.get("/api/commands").json()
    assert [c["symbol"] for c in listed] == SYMBOL_LIST
    for c in listed:
        spec = COMMANDS[c["symbol"]]
        assert c["name"] == spec.name and c["color"] == spec.color and c["aliases"] == list(spec.aliases)
        assert [f["name"] for f in c["fields"]] == list(spec.args)
    script = (Path(__file__).parents[1] / "services/ui/web/static/app.js").read_text(encoding="utf-8")
    for symbol in SYMBOL_LIST:  # the page takes its legend from the API, not a list of its own
        assert f'"{symbol}"' not in script and f"{symbol}:" not in script.split("function loadCommands")[0]
