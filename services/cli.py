"""The ``w2w`` command line: one subcommand per job, each a thin shell over plain functions."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from shared.errors import W2WError
from shared.language import print_command


def _write(text: str, output: str | None) -> None:
    if output:
        Path(output).write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")


def _waypoint_limit(text: str) -> int:
    """argparse type: a waypoint limit the planner accepts (a bad one is a usage error, exit 2)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 1 <= value <= 1_000_000:
        raise argparse.ArgumentTypeError(f"{value} is not in 1..1,000,000")
    return value


def _seconds(text: str) -> float:
    """argparse type: a positive, finite number of seconds (at most an hour)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not 0 < value <= 3600:
        raise argparse.ArgumentTypeError(f"{value:g} is not in (0, 3600] seconds")
    return value


def plan_json(plan) -> str:
    return json.dumps({
        "tokens": plan.tokens,
        "waypoints": [w.model_dump() for w in plan.waypoints],
        "stats": plan.stats.model_dump(),
        "checks": [c.model_dump(mode="json") for c in plan.checks],
    }, indent=1)


def cmd_plan(args: argparse.Namespace) -> int:
    from services.planner.exports import FORMATS
    from services.planner.geofence import load_geofence
    from services.planner.limits import PlanLimits
    from services.planner.pipeline import plan_and_check
    from services.planner.profile import load_profile
    from shared.language import parse_mission

    mission = parse_mission(args.tokens)
    profile = load_profile(args.vehicle)
    fence = load_geofence(args.geofence) if args.geofence else None
    plan = plan_and_check(mission, profile, fence, PlanLimits.from_profile(profile, args.max_waypoints))
    text = plan_json(plan) if args.format == "json" else FORMATS[args.format].write(mission, plan)
    _write(text, args.output)
    if args.format != "json":  # the checks still reach the operator when the output is a file format
        for c in plan.checks:
            print(f"{c.level.value}: {c.code}: {c.message}", file=sys.stderr)
    return 1 if plan.has_errors else 0


def cmd_import(args: argparse.Namespace) -> int:
    """A .plan, .waypoints or GeoJSON file back into W2W tokens (exit 2 saying where it does not map)."""
    from services.planner.exports import import_file
    from shared.language import print_mission

    print(print_mission(import_file(args.file, args.format)))
    return 0


def _translator(args: argparse.Namespace):
    from services.translator.translate import Translator

    from services.translator.translate import DEFAULT_CHECKPOINT

    return Translator(backend=args.backend, device=args.device,
                      checkpoint=Path(args.checkpoint) if args.checkpoint else DEFAULT_CHECKPOINT)


def _read_jsonl(path: str) -> list[dict]:
    """Objects of a JSON-lines file; a bad line is an error naming its number."""
    cases = []
    with open(path, encoding="utf-8") as fh:
        for n, line in enumerate(fh, 1):
            if not line.strip():
                continue
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as exc:
                raise W2WError(f"{path} line {n}: not JSON ({exc.msg})") from None
            if not isinstance(obj, dict) or not isinstance(obj.get("text"), str):
                raise W2WError(f"{path} line {n}: expected an object with a string 'text'")
            cases.append(obj)
    return cases


def cmd_translate(args: argparse.Namespace) -> int:
    from services.translator.errors import TranslationError

    translator = _translator(args)
    if args.jsonl:
        for case in _read_jsonl(args.jsonl):
            try:
                t = translator.translate(case["text"], from_speech=args.from_speech)
                out = {"id": case.get("id"), "tokens": t.tokens,
                       "uncertain": [{"index": d.index, "reason": d.reason} for d in t.uncertain]}
            except TranslationError as exc:
                out = {"id": case.get("id"), "error": str(exc)}
            print(json.dumps(out), flush=True)
        return 0
    text = args.text if args.text is not None else sys.stdin.read()
    result = translator.translate(text, from_speech=args.from_speech)
    print(result.tokens)
    for d in result.uncertain:
        print(f"uncertain: command {d.index} {print_command(result.mission.commands[d.index])}: {d.reason}",
              file=sys.stderr)
    if args.confidence:
        from services.translator.translate import describe_confidence

        for line in describe_confidence(result):
            print(line, file=sys.stderr)
    return 0


def cmd_eval(args: argparse.Namespace) -> int:
    from services.translator.errors import TranslationError
    from services.translator.evaluate import Report

    translator = _translator(args)
    report = Report()
    for case in _read_jsonl(args.file):
        if "expect" not in case or "kind" not in case or "style" not in case:
            raise W2WError(f"{args.file}: case {case.get('id')!r} lacks 'kind', 'style' or 'expect'")
        try:
            t = translator.translate(case["text"])
            report.add(case, t.tokens, None, [d.index for d in t.uncertain])
        except TranslationError as exc:
            report.add(case, None, str(exc))
    print(report.table())
    if args.failures:
        for f in report.failures:
            print(json.dumps(f), file=sys.stderr)
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    from services.translator.config import TrainConfig
    from services.translator.train import DEFAULT_CHECKPOINT, train

    if args.steps is not None and args.steps < 1:
        print("w2w train: --steps must be at least 1", file=sys.stderr)
        return 2
    cfg = TrainConfig(examples=args.examples, minutes=args.minutes, steps=args.steps, seed=args.seed,
                      d_model=args.d_model, d_ff=args.d_ff, layers=args.layers, heads=args.heads,
                      batch_size=args.batch_size, threads=args.threads, lr=args.lr, warmup_steps=args.warmup_steps,
                      init_from=args.init)
    train(cfg, Path(args.out) if args.out else DEFAULT_CHECKPOINT)
    return 0


def cmd_corpus(args: argparse.Namespace) -> int:
    from services.translator.corpus import generate, to_case

    lines = [json.dumps(to_case(ex, f"g{i:05d}")) for i, ex in enumerate(generate(args.n, seed=args.seed))]
    _write("\n".join(lines), args.output)
    return 0


def cmd_service(args: argparse.Namespace) -> int:
    from services.settings_cli import build
    from shared.manifest import BY_NAME, load_object
    from shared.service import setup_logging

    svc = BY_NAME[args.command]
    settings = build(load_object(svc.settings), args)
    setup_logging()
    return load_object(svc.main)(settings)


def cmd_replay(args: argparse.Namespace) -> int:
    from shared.bus import ZenohBus
    from shared.replay import replay
    from shared.service import stop_event
    from shared.settings import ServiceSettings

    settings = ServiceSettings(**({"connect": args.connect} if args.connect else {}),
                               **({"vessel": args.vessel} if args.vessel else {}))
    bus = ZenohBus.open(settings.vessel, settings.connect)
    try:
        result = replay(bus, args.file, speed=args.speed, stop=stop_event())
    finally:
        bus.close()
    print(f"replayed {len(result.messages)} messages from {args.file}")
    if result.damage:
        print(f"note: {result.damage}; replayed up to there", file=sys.stderr)
    return 0


def cmd_alive(args: argparse.Namespace) -> int:
    """Exit 0 when the service holds its liveliness token: the containers' health check."""
    from shared.bus import ZenohBus
    from shared.settings import ServiceSettings

    from pydantic import ValidationError

    from shared.language import first_problem

    try:
        # W2W_VESSEL, W2W_CONNECT and W2W_CERTS as the service itself reads them: in a secure
        # profile the check dials TLS with the service's own certificate and password
        settings = ServiceSettings(**({"connect": args.connect} if args.connect else {}))
    except ValidationError as exc:
        where, what = first_problem(exc)
        raise W2WError(f"bad setting {where} (env W2W_{where.upper()}): {what}") from None
    bus = ZenohBus.open(settings.vessel, settings.connect, identity=settings.identity(args.service))
    try:
        found = bus.alive(bus.keys.alive(args.service, args.name))
        status = _current_status(bus, args.service, args.name, args.status_timeout_s) if found else None
    finally:
        bus.close()
    verdict, code = alive_verdict(args.service, args.name, settings.vessel, found, status)
    print(verdict)
    return code


def _current_status(bus, service: str, name: str, timeout_s: float):
    """The service's own answer to a status query, or the reason there was none."""
    from shared.bus import BusError
    from shared.messages import ServiceStatus, StatusQuery

    try:
        return bus.request_one(bus.keys.status(service, name), StatusQuery(), ServiceStatus, timeout_s)
    except BusError as exc:
        return str(exc)


def alive_verdict(service: str, name: str, vessel: str, found: bool, status) -> tuple[str, int]:
    """What ``w2w alive`` prints and its exit status: 0 only for a service that holds its token
    and whose status (the watchdog's verdict included) is not ``degraded``."""
    who = f"{service} {name}"
    if not found:
        return f"{who} is not alive on vessel {vessel}", 1
    if isinstance(status, str):
        return f"{who} holds its token but did not answer a status query: {status}", 1
    if status.state == "degraded":
        return f"{who} is degraded: {status.detail}", 1
    restarted = f" (restarted {status.restarts} times, last exit {status.last_exit})" if status.restarts else ""
    return f"alive: {status.state}{restarted}", 0


def cmd_record_info(args: argparse.Namespace) -> int:
    from shared.recording import summarise

    print(summarise(args.file))
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    from services.launcher import Stack, main as launch
    from shared.profiles import load

    name = args.profile or os.environ.get("W2W_PROFILE")
    profile = load(name) if name else None
    return launch(Stack(endpoint=args.endpoint, vessel=args.vessel, ui_host=args.host, ui_port=args.port,
                        recordings=Path(args.recordings), state=Path(args.state),
                        translators=args.translator or ["default"],
                        profile=profile), restart_policy(args))


def restart_policy(args: argparse.Namespace):
    """The launcher's restart policy from the flags, over W2W_RESTART_*; a bad value is one line."""
    from pydantic import ValidationError

    from services.launcher import RestartPolicy
    from shared.language import first_problem

    given = {k: getattr(args, f"restart_{k}") for k in RestartPolicy.model_fields
             if getattr(args, f"restart_{k}", None) is not None}
    try:
        return RestartPolicy(**given)
    except ValidationError as exc:
        where, what = first_problem(exc)
        if not where:  # a rule between two settings (the delays' order)
            raise W2WError(f"bad restart settings: {what}") from None
        raise W2WError(f"bad restart setting {where} (--restart-{where.replace('_', '-')}, "
                       f"env W2W_RESTART_{where.upper()}): {what}") from None


def cmd_certs_init(args: argparse.Namespace) -> int:
    from shared.certs import init

    written = init(Path(args.folder), hosts=args.host or [], force=args.force)
    for path in written:
        print(path)
    print(f"{len(written)} files in {args.folder}: keep ca-key.pem offline and the folder private", file=sys.stderr)
    return 0


def cmd_certs_show(args: argparse.Namespace) -> int:
    from shared.certs import describe

    for line in describe(Path(args.folder)):
        print(line)
    return 0


def _asr_settings(args: argparse.Namespace):
    """The ASR service's settings (W2W_* variables, validated), with the flags given over them."""
    from services.asr.node import ASRSettings

    given = {k: v for k, v in (("engine", getattr(args, "engine", None)), ("vosk_model", args.vosk_model),
                               ("whisper_model", args.whisper_model)) if v}
    if getattr(args, "no_vocabulary", False):
        given["vocabulary"] = False
    return ASRSettings(**given)


def cmd_transcribe(args: argparse.Namespace) -> int:
    from services.asr.audio import read_wav
    from services.asr.endpoint import EndpointConfig
    from services.asr.node import whisper_config
    from services.asr.recognize import transcribe
    from services.asr.select import open_engine

    settings = _asr_settings(args)
    samples, rate = read_wav(args.file)
    engine = open_engine(settings.engine, settings.vosk_model, settings.vocabulary, settings.whisper_model,
                         whisper_config(settings))
    finals = transcribe(engine, samples, rate, EndpointConfig(silence_s=args.silence_s))
    if not finals:
        print(f"w2w transcribe: no speech recognised in {args.file}", file=sys.stderr)
        return 1
    print(" ".join(t.text for t in finals))
    return 0


def cmd_models(args: argparse.Namespace) -> int:
    from services.asr.models import VOSK_MODEL_NAME, how_to_get_whisper, vosk_model_state, whisper_model_state
    from services.asr.select import choose_engine
    from services.asr.vocabulary import LM_FILE

    settings = _asr_settings(args)
    vosk = vosk_model_state(settings.vosk_model)
    rows = [("vosk", "installed" if vosk.ready else "missing", str(settings.vosk_model) if vosk.ready else vosk.detail)]
    whisper, _ = whisper_model_state(settings.whisper_model)
    rows.append(("whisper", "installed" if whisper.ready else "missing", whisper.detail))
    try:
        from pocketsphinx import get_model_path

        rows.append(("pocketsphinx", "installed", f"{get_model_path()}/en-us (bundled English acoustic model)"))
    except ImportError:
        rows.append(("pocketsphinx", "missing", "pip install 'word2wave[speech]'"))
    rows.append(("mission LM", "installed" if LM_FILE.is_file() else "missing",
                 str(LM_FILE) if LM_FILE.is_file() else "run `w2w asr-lm`"))
    from services.translator.translate import DEFAULT_CHECKPOINT

    ckpt = (DEFAULT_CHECKPOINT / "model.safetensors").is_file()
    rows.append(("translator", "installed" if ckpt else "missing",
                 str(DEFAULT_CHECKPOINT) if ckpt else "run `w2w train` (the checkpoint ships with the repository)"))
    for name, state, where in rows:
        print(f"{name:<13} {state:<10} {where}")
    used = choose_engine(settings.engine, settings.vosk_model if vosk.ready else None, settings.whisper_model)
    print(f"\nspeech engine used: {used} (W2W_ENGINE={settings.engine})")
    if not vosk.ready:
        print(f"Vosk is optional; for it, {VOSK_MODEL_NAME} is expected (see its row).")
    if not whisper.ready:
        print(f"Whisper: {how_to_get_whisper()}")
    return 0


def cmd_asr_lm(args: argparse.Namespace) -> int:
    from services.asr.engines import pocketsphinx_words
    from services.asr.vocabulary import LM_FILE, build_lm

    path = build_lm(Path(args.out) if args.out else LM_FILE, known=pocketsphinx_words())
    print(f"{path} ({path.stat().st_size // 1024} KiB)")
    return 0


def cmd_users_add(args: argparse.Namespace) -> int:
    import getpass

    from services.ui.auth import add_user

    if args.password_stdin:
        password = sys.stdin.readline().rstrip("\n")
    else:
        password = getpass.getpass(f"password for {args.name}: ")
        if getpass.getpass("again: ") != password:
            print("w2w users add: the two passwords differ", file=sys.stderr)
            return 2
    add_user(Path(args.file), args.name, args.role, password)
    print(f"{args.name} ({args.role}) written to {args.file}")
    return 0


def cmd_profile(args: argparse.Namespace) -> int:
    from services.router.node import RouterSettings
    from shared.profiles import load

    p = load(args.name)
    if not args.router_config:
        print(f"{p.name}: {p.description}\n  runs: router ({p.router_identity}), {', '.join(p.services)}\n"
              f"  router listens on {', '.join(p.router_listen)}; connects to {', '.join(p.router_connect) or 'nothing'}\n"
              f"  services connect to {p.services_connect}\n  secure: {p.secure}"
              + (f" (certificates in {p.certs})" if p.certs else ""))
        return 0
    settings = RouterSettings(**p.router_settings(args.vessel))
    text = json.dumps(settings.config(), indent=1)
    if args.certs_at and p.certs is not None:  # where the router's container mounts the folder
        text = text.replace(json.dumps(str(p.certs))[1:-1], args.certs_at.rstrip("/"))
    print(text)
    return 0


def _bus_settings(args: argparse.Namespace):
    """W2W_VESSEL, W2W_CONNECT and W2W_CERTS as the services read them (the flags over them)."""
    from pydantic import ValidationError

    from shared.language import first_problem
    from shared.settings import ServiceSettings

    try:
        return ServiceSettings(**({"connect": args.connect} if args.connect else {}),
                               **({"vessel": args.vessel} if args.vessel else {}))
    except ValidationError as exc:
        where, what = first_problem(exc)
        raise W2WError(f"bad setting {where} (env W2W_{where.upper()}): {what}") from None


def cmd_vehicle_status(args: argparse.Namespace) -> int:
    """One line a second: from the vehicle service on the bus, or (``--to``) from a link of its own."""
    import threading

    from services.vehicle.report import status_line
    from shared.bus import MemoryBus, ZenohBus
    from shared.messages import MissionProgress, VehicleState
    from shared.service import stop_event

    stop = stop_event()
    if args.to:
        from services.planner.vehicle.mavlink import check_url
        from services.vehicle.link import VehicleLink

        bus = MemoryBus("local")  # its own link, published in-process to this loop
        link = VehicleLink(bus, check_url(args.to))
    else:
        settings = _bus_settings(args)
        bus = ZenohBus.open(settings.vessel, settings.connect, identity=settings.identity("ui"))
        link = None
    seen: dict[type, object] = {}
    lock = threading.Lock()

    def keep(_key, msg) -> None:
        with lock:
            seen[type(msg)] = msg

    bus.subscribe(bus.keys.vehicle_state, VehicleState, keep)
    bus.subscribe(bus.keys.mission_progress, MissionProgress, keep)
    if link is not None:
        link.start()
    try:
        n = 0
        while not stop.wait(0 if n == 0 else 1.0):
            with lock:
                print(status_line(seen.get(VehicleState), seen.get(MissionProgress)), flush=True)
            n += 1
            if args.count and n >= args.count:
                break
    finally:
        if link is not None:
            link.close()
        bus.close()
    return 0


def cmd_vehicle_command(args: argparse.Namespace) -> int:
    """Start, pause or abort through the vehicle service (which records who did it), once confirmed."""
    from shared.bus import NoReplier, ZenohBus
    from shared.messages import VehicleCommand, VehicleCommandReply

    action = args.vehicle_command
    if not args.yes:
        if not sys.stdin.isatty():
            raise W2WError(f"{action} needs a confirmation: answer the question on a terminal, or pass --yes")
        answer = input(f"{action.capitalize()} version {args.version} on the vehicle as {args.author}? [y/N] ")
        if answer.strip().lower() not in ("y", "yes"):
            print(f"{action}: not sent", file=sys.stderr)
            return 1
    settings = _bus_settings(args)
    bus = ZenohBus.open(settings.vessel, settings.connect, identity=settings.identity("ui"))
    try:
        reply = bus.request_one(bus.keys.vehicle_command, VehicleCommand(action=action, version=args.version,
                                                                         author=args.author),
                                VehicleCommandReply, timeout_s=args.timeout)
    except NoReplier:
        raise W2WError("no vehicle service answered (is it running, on this vessel and router?)") from None
    finally:
        bus.close()
    print(reply.message, file=sys.stdout if reply.accepted else sys.stderr)
    return 0 if reply.accepted else 1


def cmd_compose(args: argparse.Namespace) -> int:
    from services.compose import render

    _write(render(), args.output)
    return 0


def cmd_upload(args: argparse.Namespace) -> int:
    from services.planner.geofence import load_geofence
    from services.planner.mission_items import home_item, mission_items
    from services.planner.pipeline import plan_and_check
    from services.planner.profile import load_profile
    from services.planner.vehicle.mavlink import MAVLinkVehicle
    from shared.language import parse_mission

    mission = parse_mission(args.tokens)
    plan = plan_and_check(mission, load_profile(args.vehicle), load_geofence(args.geofence) if args.geofence else None)
    for c in plan.checks:
        print(f"{c.level.value}: {c.code}: {c.message}", file=sys.stderr)
    if plan.has_errors:
        print("w2w upload: not uploaded: error checks stand", file=sys.stderr)
        return 1
    vehicle = MAVLinkVehicle(args.to)
    status = vehicle.connect(args.timeout)
    print(f"connected to system {status.system_id} on {args.to}")
    try:
        items = [home_item(plan), *mission_items(mission, plan)]
        result = vehicle.upload(items, lambda p: print(f"{p.stage} {p.done}/{p.total}", file=sys.stderr))
    finally:
        vehicle.close()
    print(f"{result.result}: {result.message}")
    for m in result.mismatches:
        print(f"  {m}")
    return 0 if result.ok else 1


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    from services.planner.exports import FORMATS, READABLE

    parser = argparse.ArgumentParser(prog="w2w", description="Word2Wave: plain English to AUV missions.")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("plan", help="plan a W2W token string, run the checks, export it")
    p.add_argument("--tokens", required=True, help="canonical W2W tokens, e.g. '[S: 38.8, -75.1] [E: 38.8, -75.1]'")
    p.add_argument("--vehicle", help="vehicle profile TOML (default: NemoSens-class profile)")
    p.add_argument("--geofence", help="operating area, GeoJSON Polygon/MultiPolygon")
    p.add_argument("--format", choices=["json", *FORMATS], default="json")
    p.add_argument("-o", "--output", help="write to this file instead of standard output")
    p.add_argument("--max-waypoints", type=_waypoint_limit, default=20_000,
                   help="refuse (unplanned) a mission that would need more waypoints than this")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("import", help="a mission file (QGroundControl .plan, .waypoints, GeoJSON) back into W2W tokens")
    p.add_argument("file")
    p.add_argument("--format", choices=READABLE, help="the file's format (default: from its suffix)")
    p.set_defaults(func=cmd_import)

    def model_flags(p: argparse.ArgumentParser) -> None:
        p.add_argument("--backend", choices=["ctranslate2", "transformers"], default="ctranslate2")
        p.add_argument("--device", default="auto", help="auto (CUDA when present), cpu or cuda")
        p.add_argument("--checkpoint", help="checkpoint folder (default: the shipped one)")

    p = sub.add_parser("translate", help="plain English to W2W tokens")
    p.add_argument("text", nargs="?", help="the mission in words (standard input when absent)")
    p.add_argument("--jsonl", help="file of {id, text} objects; prints {id, tokens} or {id, error} per line")
    p.add_argument("--confidence", action="store_true", help="print per-command confidence on stderr")
    p.add_argument("--from-speech", action="store_true", help="the text is a speech recogniser's transcript: mark "
                   "the commands with values recognisers mishear (fifteen/fifty) as uncertain")
    model_flags(p)
    p.set_defaults(func=cmd_translate)

    p = sub.add_parser("eval", help="score the translator on an evaluation file (JSON lines)")
    p.add_argument("file")
    p.add_argument("--failures", action="store_true", help="print each failed case on stderr")
    model_flags(p)
    p.set_defaults(func=cmd_eval)

    from services.translator.config import TrainConfig as _TC

    d = _TC()
    p = sub.add_parser("train", help="train the translator from scratch (seeded)")
    p.add_argument("--minutes", type=float, default=d.minutes, help="training time budget")
    p.add_argument("--steps", type=int, default=None,
                   help="a step budget instead of --minutes, the same on any machine (the shipped steps: 8681, 4607)")
    p.add_argument("--examples", type=int, default=d.examples, help="generated training pairs")
    p.add_argument("--seed", type=int, default=d.seed)
    p.add_argument("--d-model", type=int, default=d.d_model)
    p.add_argument("--d-ff", type=int, default=d.d_ff)
    p.add_argument("--layers", type=int, default=d.layers)
    p.add_argument("--heads", type=int, default=d.heads)
    p.add_argument("--batch-size", type=int, default=d.batch_size)
    p.add_argument("--threads", type=int, default=d.threads)
    p.add_argument("--lr", type=float, default=d.lr, help="peak learning rate")
    p.add_argument("--warmup-steps", type=int, default=d.warmup_steps)
    p.add_argument("--init", help="continue training from this checkpoint folder")
    p.add_argument("--out", help="checkpoint folder (default: the shipped one)")
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("corpus", help="write generated examples in the evaluation-file format")
    p.add_argument("--n", type=int, default=500)
    p.add_argument("--seed", type=int, default=12345, help="a seed the training run did not use")
    p.add_argument("-o", "--output")
    p.set_defaults(func=cmd_corpus)

    from services.settings_cli import add_flags
    from shared.manifest import SERVICES, load_object

    chosen = (argv if argv is not None else sys.argv[1:])[:2]
    served = {}  # a service run as `w2w <name> <subcommand>`: its parser, for the command's own parser to take
    for svc in SERVICES:
        if svc.subcommand:
            served[svc.name] = svc
            continue
        p = sub.add_parser(svc.name, help=f"run the {svc.name} service")
        if chosen[:1] == [svc.name]:  # importing every service to list its flags would slow every command
            add_flags(p, load_object(svc.settings))
        p.set_defaults(func=cmd_service)

    def service_parser(parent, svc) -> None:
        p = parent.add_parser(svc.subcommand, help=f"run the {svc.name} service")
        if chosen == svc.command:
            add_flags(p, load_object(svc.settings))
        p.set_defaults(func=cmd_service)

    p = sub.add_parser("replay", help="republish a recording onto the bus")
    p.add_argument("file")
    p.add_argument("--speed", type=float, default=1.0, help="2 = twice as fast; 0 = as fast as possible")
    p.add_argument("--connect", help="router endpoint(s), comma-separated (env W2W_CONNECT)")
    p.add_argument("--vessel", help="vessel namespace (env W2W_VESSEL)")
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("upload", help="plan, check and upload a mission to a vehicle over MAVLink, verified")
    p.add_argument("--tokens", required=True)
    p.add_argument("--to", required=True, help="vehicle address: tcp:HOST:PORT, udp:HOST:PORT or serial:/dev/X:BAUD")
    p.add_argument("--vehicle", help="vehicle profile TOML")
    p.add_argument("--geofence", help="operating area GeoJSON")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the vehicle's heartbeat")
    p.set_defaults(func=cmd_upload)

    p = sub.add_parser("alive", help="is a service up? (exit 0 if so)")
    p.add_argument("service")
    p.add_argument("name", nargs="?", default="default")
    p.add_argument("--connect", help="router endpoint(s) (env W2W_CONNECT)")
    p.add_argument("--status-timeout-s", type=_seconds, default=2.0, help="how long to wait for its status answer")
    p.set_defaults(func=cmd_alive)

    p = sub.add_parser("record", help="recordings")
    rsub = p.add_subparsers(dest="record_command", required=True)
    p = rsub.add_parser("info", help="summarise a recording (a damaged one is read up to the damage)")
    p.add_argument("file")
    p.set_defaults(func=cmd_record_info)

    p = sub.add_parser("certs", help="the deployment's certificate authority and identities")
    csub = p.add_subparsers(dest="certs_command", required=True)
    p = csub.add_parser("init", help="create a CA, a certificate and a password per service, the routers' dictionary")
    p.add_argument("folder", nargs="?", default="deploy/certs")
    p.add_argument("--host", action="append", help="a name or address the routers are reached by (repeat)")
    p.add_argument("--force", action="store_true", help="replace an existing CA and everything it signed")
    p.set_defaults(func=cmd_certs_init)
    p = csub.add_parser("show", help="each identity's certificate and expiry")
    p.add_argument("folder", nargs="?", default="deploy/certs")
    p.set_defaults(func=cmd_certs_show)

    p = sub.add_parser("transcribe", help="speech in a WAV file to text with the configured engine")
    p.add_argument("file")
    p.add_argument("--engine", choices=["auto", "vosk", "whisper", "pocketsphinx"], help="default W2W_ENGINE or auto")
    p.add_argument("--vosk-model", help="folder of a Vosk model (default W2W_VOSK_MODEL)")
    p.add_argument("--whisper-model", help="a CTranslate2 Whisper folder (default W2W_WHISPER_MODEL, else the packages)")
    p.add_argument("--no-vocabulary", action="store_true", help="the engine's general model, not the mission vocabulary")
    p.add_argument("--silence-s", type=float, default=0.8, help="silence that ends an utterance")
    p.set_defaults(func=cmd_transcribe)

    p = sub.add_parser("models", help="which recognition and translation models are installed, and how to get the rest")
    p.add_argument("--vosk-model", help="a Vosk model folder to check (default W2W_VOSK_MODEL)")
    p.add_argument("--whisper-model", help="a Whisper model folder to check (default W2W_WHISPER_MODEL)")
    p.add_argument("--engine", choices=["auto", "vosk", "whisper", "pocketsphinx"], help="default W2W_ENGINE or auto")
    p.set_defaults(func=cmd_models)

    p = sub.add_parser("asr-lm", help="rebuild the recogniser's mission language model from the corpus generator")
    p.add_argument("--out", help="where to write it (default: the shipped one)")
    p.set_defaults(func=cmd_asr_lm)

    from services.ui.auth import ROLES

    p = sub.add_parser("users", help="the UI's sign-in users")
    usub = p.add_subparsers(dest="users_command", required=True)
    p = usub.add_parser("add", help="add or replace a user (the password is asked for, and stored hashed)")
    p.add_argument("file", help="the user file the UI reads (W2W_USERS)")
    p.add_argument("name")
    p.add_argument("--role", required=True, choices=ROLES)
    p.add_argument("--password-stdin", action="store_true", help="read the password from the first line of stdin")
    p.set_defaults(func=cmd_users_add)

    p = sub.add_parser("profile", help="show a deployment profile (local, vessel, shore or a .toml path)")
    p.add_argument("name")
    p.add_argument("--router-config", action="store_true", help="print the router's Zenoh configuration (zenohd -c)")
    p.add_argument("--vessel", default="local", help="the vessel whose keys the access control list covers")
    p.add_argument("--certs-at", help="the certificate folder's path inside the router's container")
    p.set_defaults(func=cmd_profile)

    import getpass

    p = sub.add_parser("vehicle", help="the vehicle: its state once a second; start, pause or abort its mission")
    vsub = p.add_subparsers(dest="vehicle_command", required=True)
    service_parser(vsub, served["vehicle"])
    p = vsub.add_parser("status", help="one line a second: link, position, depth, mode, battery, mission progress")
    p.add_argument("--to", help="a vehicle's MAVLink address to link to directly (default: the vehicle service's "
                   "state from the bus)")
    p.add_argument("--count", type=int, default=0, help="stop after this many lines (default: until Ctrl-C)")
    p.add_argument("--connect", help="router endpoint(s) (env W2W_CONNECT)")
    p.add_argument("--vessel", help="vessel namespace (env W2W_VESSEL)")
    p.set_defaults(func=cmd_vehicle_status)
    for action, what in (("start", "arm and start (or resume) the mission in AUTO"),
                         ("pause", "hold the vehicle's position"),
                         ("abort", "abort: surface or hold, as the vehicle profile says")):
        p = vsub.add_parser(action, help=what)
        p.add_argument("--version", type=int, required=True, help="the mission version on the vehicle (a confirmation)")
        p.add_argument("--author", default=getpass.getuser(), help="who gives the command (recorded); default: you")
        p.add_argument("--yes", action="store_true", help="confirmed: do not ask")
        p.add_argument("--timeout", type=_seconds, default=30.0, help="seconds to wait for the vehicle's answer")
        p.add_argument("--connect", help="router endpoint(s) (env W2W_CONNECT)")
        p.add_argument("--vessel", help="vessel namespace (env W2W_VESSEL)")
        p.set_defaults(func=cmd_vehicle_command)

    p = sub.add_parser("compose", help="write docker-compose.yml from the service manifest (shared/manifest.py)")
    p.add_argument("-o", "--output", help="write to this file instead of standard output")
    p.set_defaults(func=cmd_compose)

    p = sub.add_parser("run", help="start the whole system on this machine (router, services, UI)")
    p.add_argument("--profile", help="deployment profile: local (default), vessel, shore or a .toml (env W2W_PROFILE)")
    p.add_argument("--endpoint", default="tcp/127.0.0.1:7447", help="the router's endpoint")
    p.add_argument("--vessel", default="local")
    p.add_argument("--host", default="127.0.0.1", help="UI address")
    p.add_argument("--port", type=int, default=8000, help="UI port")
    p.add_argument("--recordings", default="recordings", help="folder for MCAP recordings")
    p.add_argument("--state", default=os.environ.get("W2W_STATE_DIR", "state"),
                   help="folder of the planner's draft databases (env W2W_STATE_DIR)")
    p.add_argument("--translator", action="append", help="a translator instance name (repeat for several)")
    from services.launcher import RestartPolicy

    for key, f in RestartPolicy.model_fields.items():
        p.add_argument(f"--restart-{key.replace('_', '-')}", dest=f"restart_{key}", metavar=key.upper(),
                       help=f"{f.description}; env W2W_RESTART_{key.upper()}; default {f.default}")
    p.set_defaults(func=cmd_run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser(argv).parse_args(argv)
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
