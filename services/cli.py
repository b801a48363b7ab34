"""The ``w2w`` command line: one subcommand per job, each a thin shell over plain functions."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from shared.language import W2WError


def _write(text: str, output: str | None) -> None:
    if output:
        Path(output).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")


def plan_json(plan) -> str:
    return json.dumps({
        "tokens": plan.tokens,
        "waypoints": [w.model_dump() for w in plan.waypoints],
        "stats": plan.stats.model_dump(),
        "checks": [c.model_dump(mode="json") for c in plan.checks],
    }, indent=1)


def cmd_plan(args: argparse.Namespace) -> int:
    from services.planner.exports import EXPORTERS
    from services.planner.geofence import load_geofence
    from services.planner.pipeline import plan_and_check
    from services.planner.profile import load_profile
    from shared.language import parse_mission

    mission = parse_mission(args.tokens)
    profile = load_profile(args.vehicle)
    fence = load_geofence(args.geofence) if args.geofence else None
    plan = plan_and_check(mission, profile, fence)
    text = plan_json(plan) if args.format == "json" else EXPORTERS[args.format](mission, plan)
    _write(text, args.output)
    if args.format != "json":  # the checks still reach the operator when the output is a file format
        for c in plan.checks:
            print(f"{c.level.value}: {c.code}: {c.message}", file=sys.stderr)
    return 1 if plan.has_errors else 0


SAMPLE_MISSION = ("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1] [Mv: 180, 30, 1, n, n] [Mv: 180, 10, 1, n, n] "
                  "[Mv: 180, 100, 1, n, n] [Tr: left, 14, 100, n, n] [E: 38.7968, -75.1535]")


def cmd_run(args: argparse.Namespace) -> int:
    """Until the bus services land, `run` plans the paper's first mission and writes its GeoJSON."""
    from services.planner.exports import to_geojson
    from services.planner.pipeline import plan_and_check
    from shared.language import parse_mission

    mission = parse_mission(SAMPLE_MISSION)
    plan = plan_and_check(mission)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(to_geojson(mission, plan), encoding="utf-8")
    s = plan.stats
    print(f"planned {len(mission.commands)} commands: {s.waypoint_count} waypoints, "
          f"{s.path_length_m:.0f} m, {s.duration_s / 60:.1f} min; {len(plan.checks)} checks")
    print(f"wrote {out}")
    return 1 if plan.has_errors else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="w2w", description="Word2Wave: plain English to AUV missions.")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("plan", help="plan a W2W token string, run the checks, export it")
    p.add_argument("--tokens", required=True, help="canonical W2W tokens, e.g. '[S: 38.8, -75.1] [E: 38.8, -75.1]'")
    p.add_argument("--vehicle", help="vehicle profile TOML (default: NemoSens-class profile)")
    p.add_argument("--geofence", help="operating area, GeoJSON Polygon/MultiPolygon")
    p.add_argument("--format", choices=["json", "geojson", "qgc", "kml", "csv"], default="json")
    p.add_argument("-o", "--output", help="write to this file instead of standard output")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("run", help="start the system on the embedded default")
    p.add_argument("--out", default="out/sample-mission.geojson", help="where the sample plan's GeoJSON goes")
    p.set_defaults(func=cmd_run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except W2WError as exc:
        print(f"w2w {args.command}: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"w2w {args.command}: {exc.strerror}: {exc.filename}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
