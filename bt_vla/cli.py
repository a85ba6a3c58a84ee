"""``bt-vla``: run an instruction against a scene, parse one, check and show behaviour trees.

Exit codes of ``run`` (DESIGN.md): 0 acted, 3 asked for clarification, 4 refused for safety, 5 execution
failed and the fail-safe ran, 2 bad input or usage, 1 internal error. With ``--json`` stdout holds the
decision record alone; everything else goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from bt_vla.errors import BtVlaError
from bt_vla.record import EXIT_BAD_INPUT, EXIT_INTERNAL
from bt_vla.resources import check_output_path, resolve_named, scenes_dir, trees_dir

MAX_VIEW_S = 7 * 24 * 3600.0  # --view-seconds and --at: a week is plenty, and keeps sleep() in range

EPILOG = """\
exit codes (run): 0 acted · 3 asked for clarification · 4 refused for safety ·
5 execution failed, fail-safe ran · 2 bad input or usage · 1 internal error

examples:
  bt-vla run "pick up the red cup" --scene scenes/kitchen.yaml
  bt-vla run "put the red cup on the tray" --scene kitchen --json
  bt-vla parse "could you please pick up the small cup"
  bt-vla chat --scene two_red_cups --history chat.jsonl
  bt-vla check trees/
  bt-vla show trees/pick_up.yaml --svg pick_up.svg
  bt-vla run "put the red cup on the tray" --scene kitchen --html plan.html --report report.html
  bt-vla run "put the red cup on the tray" --scene kitchen --view
  bt-vla play record.json --html plan.html --coarse
"""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="bt-vla",
        description="Decide whether to act, ask or refuse for a language instruction in a perceived scene, "
        "prove the plan on a real robot model, and run it as a safety-guarded behaviour tree.",
        epilog=EPILOG,
    )
    p.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    run = _command(
        sub,
        "run",
        debug_help="show Python tracebacks for internal errors",
        help="decide and run an instruction against a scene",
        description="Decide and run INSTRUCTION against a scene file; prints a summary or, "
        "with --json, the decision record.",
        epilog=EPILOG,
    )
    run.add_argument("instruction", help='what the robot should do, e.g. "pick up the red cup"')
    run.add_argument("--scene", required=True, help="scene file (YAML/JSON) or a bundled scene name (kitchen)")
    _engine_options(run)
    run.add_argument(
        "--events", metavar="FILE", help="world events to apply at given ticks while it runs (e-stop, moves...)"
    )
    run.add_argument("--json", action="store_true", help="print the decision record as JSON (stdout holds only it)")
    run.add_argument("--log", metavar="FILE", help="append the decision record to FILE as one JSON line (an audit log)")
    run.add_argument(
        "--report",
        metavar="FILE",
        help="write a one-page HTML report of the decision (trees drawn if dot is installed)",
    )
    _playback_options(run)
    _policy_options(run)
    run.add_argument("--trace", action="store_true", help="add the tick-by-tick trace to the summary")

    parse = _command(sub, "parse", help="print what an instruction is parsed into (the Intent)")
    parse.add_argument("instruction")
    parse.add_argument("--scene", help="scene whose nouns and attributes count as known words")
    parse.add_argument("--rules", metavar="DIR", help="folder of rule files merged over the defaults")

    chat = _command(
        sub,
        "chat",
        help="talk to the robot: instructions and answers to its questions, one per line",
        description="An interactive session against one scene (also reads piped input line by line). The scene "
        "state carries over between turns; answer the robot's questions with 'the left one', 'the red one', "
        "'the second', or 'never mind'. End with Ctrl-D (or 'quit').",
    )
    chat.add_argument("--scene", required=True, help="scene file or bundled scene name")
    _engine_options(chat)
    chat.add_argument("--history", metavar="FILE", help="append every turn (with the memory) to this JSON-lines file")
    chat.add_argument("--resume", metavar="FILE", help="continue the conversation recorded in this history file")
    chat.add_argument("--json", action="store_true", help="print each turn as a JSON line instead of text")
    chat.add_argument("--log", metavar="FILE", help="append each turn's decision record to FILE as a JSON line")

    check = _command(sub, "check", help="validate behaviour-tree files before running them")
    check.add_argument("paths", nargs="*", help="tree files or folders (default: the bundled trees/)")

    show = _command(sub, "show", help="print a behaviour tree")
    show.add_argument("tree", help="tree file or bundled tree name (pick_up)")
    show.add_argument(
        "--record",
        metavar="FILE",
        help="a decision record (run --json): mark each node with the status it ended with in that run",
    )
    show.add_argument("--svg", metavar="FILE", help="also draw the tree to FILE as SVG (needs graphviz's dot)")
    show.add_argument("--png", metavar="FILE", help="also draw the tree to FILE as PNG (needs graphviz's dot)")

    rep = _command(
        sub,
        "replay",
        help="replay a decision record's plan on the robot model and check it",
        description="Walk the joint paths of a decision record (bt-vla run --json) on the robot model: each "
        "step must start where the last ended, stay within the joint limits and below the velocity limits. "
        "Prints each step's duration, peak speed and the hand position it reaches.",
    )
    rep.add_argument("record", help="a decision record JSON file, or - for stdin")
    rep.add_argument("--robot", help="robot config (default: the record's robot)")
    rep.add_argument("--scene", help="scene whose robot placement to use (default: the record's start)")

    play = _command(
        sub,
        "play",
        help="watch a saved decision record's plan: live in meshcat, or as a self-contained HTML file",
        description="Show the plan of a decision record (bt-vla run --json) on the robot model in its scene: "
        "live in a meshcat viewer on 127.0.0.1 (--view) or as one HTML file that opens anywhere without a "
        "server or network (--html).",
        epilog='examples:\n  bt-vla run "put the red cup on the tray" --scene kitchen --json > record.json\n'
        "  bt-vla play record.json --html plan.html\n  bt-vla play record.json --view",
    )
    _record_options(play)
    _playback_options(play)

    ev = _command(
        sub,
        "eval",
        help="run a suite of labelled cases and score the rule base (accuracy, over-ask, overstep, latency)",
        description="Decide every case of SUITE (a YAML or JSON-lines file, or a folder of them; see README "
        "'Evaluating a rule base') and print decision, target and destination accuracy, over-ask and overstep "
        "rates, safety violations, crashes and latency percentiles, overall and per tag.",
        epilog="examples:\n  bt-vla eval tests/corpus\n  bt-vla gen --n 2000 --seed 1 --out suite.jsonl && "
        "bt-vla eval suite.jsonl --workers 2 --out report.json --html report.html",
    )
    ev.add_argument("suite", help="suite file (.yaml with 'cases', or .jsonl) or a folder of them")
    ev.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: all cores)")
    ev.add_argument(
        "--scheduler", metavar="ADDRESS", help="run on a Dask cluster (tcp://host:8786; pip install 'bt-vla[dask]')"
    )
    ev.add_argument("--out", metavar="FILE", help="write the scores and every case's outcome as JSON")
    ev.add_argument("--html", metavar="FILE", help="write the scores and the failed cases as one HTML page")
    _rule_options(ev)
    ev.add_argument("--failures", type=int, default=10, metavar="N", help="list the first N failed cases (default 10)")
    ev.add_argument(
        "--calibration",
        action="store_true",
        help="add the expected calibration error of the stated confidence and a reliability table (and plot)",
    )
    ev.add_argument("--plot", metavar="PNG", help="with --calibration, write the reliability diagram as PNG")
    _policy_options(ev)

    cal = _command(
        sub,
        "calibrate",
        help="fit the ask/act threshold on a labelled suite (split conformal) and write a --rules overlay",
        description="Run SUITE, fit the grounding threshold by split conformal prediction on a calibration split "
        "so that on held-out cases the robot acts correctly at least --target-success of the time while asking "
        "as little as possible, print coverage, help rate and exact-set rate on the test split, and write a "
        "rule-base overlay (--out FOLDER, then --rules FOLDER).",
        epilog="example:\n  bt-vla gen --n 4000 --seed 3 --out suite.jsonl\n"
        "  bt-vla calibrate suite.jsonl --target-success 0.95 --out calibrated/\n"
        '  bt-vla run "pick up the red cup" --scene kitchen --rules calibrated/',
    )
    cal.add_argument("suite", help="a labelled suite (bt-vla gen output, or hand-written)")
    cal.add_argument("--target-success", type=float, default=0.95, metavar="P", help="coverage to certify (0.95)")
    cal.add_argument("--out", required=True, metavar="FOLDER", help="folder for the overlay (FOLDER/thresholds.yaml)")
    cal.add_argument("--calibration-fraction", type=float, default=0.5, metavar="F", help="share used to fit (0.5)")
    cal.add_argument("--seed", type=int, default=0, help="seed of the calibration/test split")
    cal.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: all cores)")
    _rule_options(cal)

    gen = _command(
        sub,
        "gen",
        help="generate a labelled suite of scenes and instructions (JSON lines) for bt-vla eval",
        description="Build N cases procedurally from scenario templates (the bundled ones, or --templates): "
        "objects, colours, sizes, positions, distractors, clutter, unreachable and overweight targets, low "
        "detection confidence, each with the decision the rule base must reach.",
        epilog="example:\n  bt-vla gen --n 10000 --seed 7 --out suite.jsonl",
    )
    gen.add_argument("--n", type=int, required=True, help="how many cases")
    gen.add_argument("--seed", type=int, default=0, help="the same seed gives the same suite (default 0)")
    gen.add_argument("--out", required=True, metavar="FILE", help="the suite to write (JSON lines)")
    gen.add_argument("--templates", metavar="FILE", help="scenario templates (default: the bundled ones)")
    gen.add_argument(
        "--paraphrase-share",
        type=float,
        default=0.0,
        metavar="P",
        help="share of cases phrased with words the shipped lexicon does not know (for training a proposer)",
    )

    conv = _command(
        sub,
        "convert",
        help="convert trees to BehaviorTree.CPP v4 XML (Groot2) and back",
        description="--to btcpp-xml: write a tree (and the subtrees it calls) as BehaviorTree.CPP v4 XML with a "
        "TreeNodesModel, so Groot2 opens and edits it. --from btcpp-xml: read such XML back into tree YAML; "
        "the result is checked like any tree (every motion under a safety decorator, a fail-safe at the end).",
        epilog="examples:\n  bt-vla convert place --to btcpp-xml --out place.xml\n"
        "  bt-vla convert place.xml --from btcpp-xml --out my_trees/",
    )
    conv.add_argument("source", help="a tree file or bundled tree name (--to), or an XML file (--from)")
    direction = conv.add_mutually_exclusive_group(required=True)
    direction.add_argument("--to", choices=("btcpp-xml",), help="write the tree in this format")
    direction.add_argument("--from", dest="from_format", choices=("btcpp-xml",), help="read a file in this format")
    conv.add_argument("--out", metavar="PATH", help="output file (or, for several trees, a folder); default: stdout")
    conv.add_argument("--trees", metavar="DIR", help="folder of trees the subtrees come from (default: bundled)")

    exp = _command(
        sub,
        "export",
        help="write a decision record as a ROS 2 bag (MCAP) for Foxglove or ros2 bag play",
        description="Write RECORD's instruction, decision record, planned JointTrajectory and JointState samples "
        "of the planned motion as a rosbag2 folder with MCAP storage (pip install 'bt-vla[ros]').",
        epilog='example:\n  bt-vla run "bring me the red cup" --scene tiago_far --json > record.json\n'
        "  bt-vla export record.json --bag bring   # bring/metadata.yaml and bring/bring.mcap",
    )
    _record_options(exp)
    exp.add_argument("--bag", required=True, metavar="FOLDER", help="a new folder for the bag (out or out.mcap)")

    ros = _command(
        sub,
        "ros2",
        help="run the decision engine as a ROS 2 node (needs a sourced ROS 2 with rclpy)",
        description="A ROS 2 node: subscribes instruction (std_msgs/String), scene (std_msgs/String, JSON) and "
        "joint_states (sensor_msgs/JointState); publishes decision (the record as JSON) and planned_trajectory "
        "(trajectory_msgs/JointTrajectory). Parameters: robot, rules_dir, trees_dir. Extra arguments go to ROS "
        "(e.g. --ros-args -p robot:=ur5 -r instruction:=/speech/text).",
    )
    ros.add_argument("ros_args", nargs=argparse.REMAINDER, help="arguments for ROS (--ros-args ...)")

    tp = _command(
        sub,
        "train-proposer",
        help="train the learned proposer on a labelled suite (cases with an 'intent'; bt-vla gen writes them)",
        description="Fit the learned proposer (bag of words -> task, noun, colour, destination; numpy) on SUITE "
        "and save it; use it with --policy hybrid --proposer learned --proposer-model FILE.",
        epilog="example:\n  bt-vla gen --n 3000 --seed 1 --paraphrase-share 0.5 --out train.jsonl\n"
        "  bt-vla train-proposer train.jsonl --out model.npz\n"
        '  bt-vla run "yoink the crimson beaker" --scene kitchen --policy hybrid --proposer learned '
        "--proposer-model model.npz",
    )
    tp.add_argument("suite", help="a labelled suite whose cases carry 'intent'")
    tp.add_argument("--out", required=True, metavar="FILE.npz", help="where to save the model")
    tp.add_argument("--epochs", type=int, default=300, help="gradient steps per head (300)")

    sch = _command(
        sub,
        "schema",
        help="print the JSON Schema of tree, scene or robot files (for YAML editors)",
        description="Print (or --out write) the JSON Schema of a file kind, for editor completion and checks, "
        "e.g. with the YAML language server: '# yaml-language-server: $schema=schemas/tree.schema.json'.",
    )
    sch.add_argument("kind", choices=("tree", "scene", "robot"))
    sch.add_argument("--out", metavar="FILE", help="write it to FILE instead of stdout")

    _command(sub, "nodes", help="list the node types trees may use, with their parameters")
    return p


def _policy_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("who proposes (see README 'Proposers and policies')")
    group.add_argument(
        "--policy",
        choices=("rules", "proposer", "hybrid"),
        default="rules",
        help="rules: the parser (default); proposer: the proposer; hybrid: the proposer only when the rules "
        "cannot parse or ground the instruction. Every proposal is checked like an instruction.",
    )
    group.add_argument("--proposer", choices=("learned", "openai-compatible"), help="the proposer plug-in to use")
    group.add_argument("--proposer-url", metavar="URL", help="OpenAI-compatible endpoint (http://127.0.0.1:8080/v1)")
    group.add_argument(
        "--proposer-model", metavar="NAME", help="learned: the model file (train-proposer); openai-compatible: its name"
    )
    group.add_argument(
        "--proposer-timeout", type=float, default=10.0, metavar="S", help="seconds to wait for a proposal (10)"
    )


def _proposer(args: argparse.Namespace, engine):
    """The proposer the options name (checked before any decision), or None for --policy rules."""
    if args.policy == "rules":
        if args.proposer:
            raise BtVlaError("--proposer: only with --policy proposer or hybrid")
        return None
    if not args.proposer:
        raise BtVlaError(f"--policy {args.policy}: needs --proposer (learned or openai-compatible)")
    if args.proposer == "learned":
        from bt_vla.proposers.learned import LearnedModel, LearnedProposer

        if not args.proposer_model:
            raise BtVlaError("--proposer learned: needs --proposer-model FILE.npz (bt-vla train-proposer)")
        return LearnedProposer(LearnedModel.load(Path(args.proposer_model)))
    if not (0 < args.proposer_timeout <= 600):
        raise BtVlaError(f"--proposer-timeout: must be between 0 and 600 seconds, got {args.proposer_timeout}")
    from bt_vla.proposers.openai_compatible import OpenAICompatibleProposer

    if not args.proposer_url:
        raise BtVlaError("--proposer openai-compatible: needs --proposer-url (e.g. http://127.0.0.1:8080/v1)")
    return OpenAICompatibleProposer(
        args.proposer_url,
        args.proposer_model or "",
        tuple(engine.rules.tasks),
        args.proposer_timeout,
        os.environ.get("BT_VLA_PROPOSER_API_KEY", ""),
    )


def _command(sub: Any, name: str, debug_help: str = argparse.SUPPRESS, **kwargs: Any) -> argparse.ArgumentParser:
    """One subcommand: examples in its epilog keep their lines, and every command takes --debug."""
    if "epilog" in kwargs:
        kwargs["formatter_class"] = argparse.RawDescriptionHelpFormatter
    parser = sub.add_parser(name, **kwargs)
    parser.add_argument("--debug", action="store_true", help=debug_help)
    return parser


def _record_options(parser: argparse.ArgumentParser) -> None:
    """A saved record and where it was made: shared by play and export."""
    parser.add_argument("record", help="a decision record JSON file (bt-vla run --json), or - for stdin")
    parser.add_argument("--scene", help="the scene the record was made in (default: the bundled scene it names)")
    parser.add_argument("--robot", help="robot config (default: the record's robot)")


def _playback_options(parser: argparse.ArgumentParser) -> None:
    """How to watch the plan: shared by run and play."""
    group = parser.add_argument_group("watching the plan")
    group.add_argument("--html", metavar="FILE", help="write the plan as one self-contained 3D HTML file (no server)")
    group.add_argument(
        "--view", action="store_true", help="play the plan in a meshcat viewer on 127.0.0.1 and print its URL"
    )
    group.add_argument(
        "--meshcat-url",
        metavar="ZMQ_URL",
        help="send the plan to a meshcat server already running (tcp://127.0.0.1:6000) instead of starting one",
    )
    group.add_argument(
        "--view-seconds",
        metavar="S",
        type=float,
        help="with --view, stop the viewer after S seconds (default: keep it until Ctrl-C)",
    )
    group.add_argument(
        "--screenshot",
        metavar="PNG",
        help="save a picture of the playback (needs Chromium and playwright: pip install 'bt-vla[browser]')",
    )
    group.add_argument(
        "--at", metavar="S", type=float, help="with --screenshot, the time into the plan to show (default: half way)"
    )
    group.add_argument(
        "--coarse", action="store_true", help="draw the robot with its collision meshes (a much smaller --html file)"
    )


def _rule_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--rules", metavar="DIR", help="folder of rule files merged over the defaults")
    parser.add_argument("--trees", metavar="DIR", help="folder of behaviour trees (default: the bundled trees/)")


def _engine_options(parser: argparse.ArgumentParser) -> None:
    """The options that configure an Engine, shared by run and chat."""
    parser.add_argument(
        "--robot",
        help="robot config name (panda, ur5, talos, tiago) or path; default: the scene's robot, else panda",
    )
    parser.add_argument(
        "--ik-memory",
        metavar="FILE",
        help="IK warm-start memory: seed IK from the solutions kept in FILE and save them back after the run",
    )
    _rule_options(parser)
    parser.add_argument(
        "--realtime", action="store_true", help="run on the wall clock, one tick per tick_s (default: simulated time)"
    )


def _version() -> str:
    from bt_vla import __version__

    return __version__


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_BAD_INPUT
    try:
        commands = {
            "run": _run,
            "chat": _chat,
            "parse": _parse,
            "check": _check,
            "show": _show,
            "nodes": _nodes,
            "replay": _replay,
            "play": _play,
            "eval": _eval,
            "gen": _gen,
            "calibrate": _calibrate,
            "schema": _schema,
            "convert": _convert,
            "export": _export,
            "ros2": _ros2,
            "train-proposer": _train_proposer,
        }
        return commands[args.command](args)
    except BtVlaError as exc:
        print(f"bt-vla: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # stdout closed early (e.g. piped into head): the reader had enough
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("bt-vla: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if getattr(args, "debug", False):
            traceback.print_exc()
        print(
            f"bt-vla: internal error: {type(exc).__name__}: {exc}"
            + ("" if getattr(args, "debug", False) else " (run with --debug for the traceback)"),
            file=sys.stderr,
        )
        return EXIT_INTERNAL


def _scene_path(value: str) -> Path:
    return resolve_named(value, scenes_dir())


def _check_robot_option(args: argparse.Namespace) -> None:
    if getattr(args, "robot", None) is not None and not args.robot.strip():
        raise BtVlaError("--robot: needs a robot name (panda, ur5, talos, tiago) or a config path")


def _run(args: argparse.Namespace) -> int:
    from bt_vla.engine import Engine
    from bt_vla.summary import format_summary

    _check_robot_option(args)
    engine = Engine(
        rules_dir=args.rules, trees_dir=args.trees, robot=args.robot, ik_memory=args.ik_memory, realtime=args.realtime
    )
    scene = engine.load_scene(_scene_path(args.scene))
    events = engine.load_events(args.events) if args.events else None
    log = _audit_log(args.log)
    report = Path(args.report) if args.report else None
    if report is not None:
        check_output_path(report, "--report")
    _check_playback_options(args)
    proposer = _proposer(args, engine)
    if proposer is None:
        record = engine.run(args.instruction, scene, events=events)
    else:
        from bt_vla.proposers import decide

        record = decide(engine, args.instruction, scene, args.policy, proposer, events=events).record
    if log is not None:
        _append_log(log, record)
    # one playback for the report and for --html/--view/--screenshot (meshes, timeline, commands)
    playback, no_playback = None, None
    if report is not None or _watching(args):
        playback, no_playback = _prepare_playback(args, record.to_dict(), scene, engine.robot_for(scene)[0])
    if report is not None:
        from bt_vla.playback import playback_page
        from bt_vla.report import write_report

        try:
            if no_playback is not None:
                print(f"bt-vla: warning: the report has no playback: {no_playback}", file=sys.stderr)
            page = playback_page(playback) if playback is not None else None
            write_report(report, record, engine.library, playback_page=page, playback_missing=no_playback)
            print(f"bt-vla: report written to {report}", file=sys.stderr)
        except BtVlaError as exc:  # the decision is made and printed below; a report that fails is a warning
            print(f"bt-vla: warning: {exc}", file=sys.stderr)
    try:
        if args.json:
            sys.stdout.write(record.to_json() + "\n")
        else:
            print(format_summary(record, show_trace=args.trace))
        sys.stdout.flush()
    except BrokenPipeError:  # the reader (head, a closed pipe) left early: not our error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    _save_ik_memory(engine, args)
    if _watching(args):
        try:
            if playback is None:
                raise BtVlaError(str(no_playback))
            _watch(args, playback)
        except BtVlaError as exc:  # the decision is made and printed; a playback that fails is a warning
            print(f"bt-vla: warning: {exc}", file=sys.stderr)
        except Exception as exc:  # a bug in the playback must not take the decision's exit code
            _playback_bug(args, exc)
    return record.exit_code


def _prepare_playback(args: argparse.Namespace, record: dict, scene, robot):
    """(the playback, None), or (None, why there is none): after a decision a playback is never fatal."""
    from bt_vla.playback import prepare
    from bt_vla.progress import Progress

    try:
        return prepare(record, scene, robot, coarse=args.coarse, progress=Progress()), None
    except BtVlaError as exc:
        return None, str(exc)
    except Exception as exc:  # a bug in the playback must not take the decision's exit code
        _playback_bug(args, exc)
        return None, f"internal error: {type(exc).__name__}: {exc}"


def _playback_bug(args: argparse.Namespace, exc: Exception) -> None:
    if args.debug:
        traceback.print_exc()
    print(f"bt-vla: warning: internal error in the playback: {type(exc).__name__}: {exc}", file=sys.stderr)


def _watching(args: argparse.Namespace) -> bool:
    return bool(args.html or args.screenshot or args.view or args.meshcat_url)


def _check_playback_options(args: argparse.Namespace) -> None:
    """Refuse unusable playback options before any work is done."""
    if args.html:
        check_output_path(Path(args.html), "--html")
    if args.screenshot:
        check_output_path(Path(args.screenshot), "--screenshot")
    if args.at is not None and not args.screenshot:
        raise BtVlaError("--at: only with --screenshot")
    if args.view_seconds is not None and not (0 <= args.view_seconds <= MAX_VIEW_S):
        raise BtVlaError(f"--view-seconds: must be between 0 and {MAX_VIEW_S} seconds, got {args.view_seconds}")
    if args.view_seconds is not None and not args.view:
        raise BtVlaError("--view-seconds: only with --view")
    if args.at is not None and not (0 <= args.at <= MAX_VIEW_S):
        raise BtVlaError(f"--at: must be a time into the plan in seconds (>= 0), got {args.at}")
    if args.meshcat_url:
        from bt_vla.playback.server import check_zmq_url

        check_zmq_url(args.meshcat_url)


def _watch(args: argparse.Namespace, playback) -> None:
    """--html, --screenshot and --view/--meshcat-url for run and play."""
    from bt_vla.playback import write_html
    from bt_vla.progress import Progress

    progress = Progress()
    motion = f"{playback.timeline.duration_s:.1f} s of motion, {len(playback.timeline.spans)} steps"
    if args.html:
        progress.note(f"exporting {args.html} ...")
        size = write_html(Path(args.html), playback)
        print(f"bt-vla: playback written to {args.html} ({size / 1e6:.1f} MB; {motion})", file=sys.stderr)
    if args.screenshot:
        _screenshot(args, playback, progress)
    if args.view or args.meshcat_url:
        _live_view(args, playback, motion)


def _screenshot(args: argparse.Namespace, playback, progress) -> None:
    import tempfile

    from bt_vla.playback import write_html
    from bt_vla.playback.browser import screenshot

    progress.note(f"drawing {args.screenshot} in headless Chromium ...")
    with tempfile.TemporaryDirectory(prefix="bt-vla-") as tmp:
        page = Path(args.html) if args.html else Path(tmp) / "playback.html"
        if not args.html:
            write_html(page, playback)
        shown = screenshot(page, Path(args.screenshot), args.at)
    print(f"bt-vla: screenshot of the plan at {shown:.1f} s written to {args.screenshot}", file=sys.stderr)


def _live_view(args: argparse.Namespace, playback, motion: str) -> None:
    import signal
    import time

    from bt_vla.playback.server import LiveViewer

    def stop(_signum, _frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, stop)
    viewer = None
    try:
        viewer = LiveViewer(args.meshcat_url)
        viewer.send(playback.commands)
        server = f"; meshcat server pid {viewer.process.pid}" if viewer.process is not None else ""
        print(f"bt-vla: watch the plan at {viewer.web_url} ({motion}{server})", file=sys.stderr, flush=True)
        if viewer.process is None:
            return  # someone else's server: it keeps the scene
        if args.view_seconds is None:
            print("bt-vla: the viewer runs until Ctrl-C", file=sys.stderr, flush=True)
            while True:
                time.sleep(3600)
        time.sleep(args.view_seconds)
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGTERM, previous)
        if viewer is not None:
            started = viewer.process is not None
            viewer.close()
            if started:
                print("bt-vla: viewer stopped", file=sys.stderr, flush=True)


def _read_record(path: str) -> dict:
    from bt_vla.yaml_lines import read_text

    try:
        text = sys.stdin.read() if path == "-" else read_text(Path(path))
        record = json.loads(text)
    except json.JSONDecodeError as exc:
        lines = [line for line in text.splitlines() if line.strip()]
        if exc.msg == "Extra data" and len(lines) > 1:
            raise BtVlaError(
                f"{path}: holds {len(lines)} JSON lines (an audit log or chat history?); give one decision "
                "record, e.g. one line of it saved to its own file"
            ) from exc
        raise BtVlaError(f"{path}: cannot read a decision record: {exc}") from exc
    except (ValueError, RecursionError, UnicodeDecodeError) as exc:
        raise BtVlaError(f"{path}: cannot read a decision record: {exc}") from exc
    if isinstance(record, dict) and isinstance(record.get("record"), dict) and "plan" not in record:
        record = record["record"]  # one line of bt-vla chat --json: the turn's record
    if not isinstance(record, dict):
        raise BtVlaError(f"{path}: not a decision record (a JSON object)")
    return record


def _play(args: argparse.Namespace) -> int:
    if not _watching(args):
        raise BtVlaError("play: nothing to do; give --html FILE, --screenshot PNG, --view or --meshcat-url ZMQ_URL")
    _check_robot_option(args)
    _check_playback_options(args)
    record, scene, robot = _record_in_scene(args)
    try:
        from bt_vla.playback import prepare
        from bt_vla.progress import Progress

        _watch(args, prepare(record, scene, robot, coarse=args.coarse, progress=Progress()))
    except BtVlaError as exc:
        raise type(exc)(f"{args.record}: {exc}") from exc
    return 0


def _export(args: argparse.Namespace) -> int:
    from bt_vla.bag_export import bag_folder, write_bag
    from bt_vla.playback.timeline import build_timeline
    from bt_vla.ros_messages import planned_trajectory

    _check_robot_option(args)
    folder = bag_folder(Path(args.bag))
    if folder.exists() or not folder.parent.is_dir():
        raise BtVlaError(f"{folder}: --bag needs a new folder name in an existing folder")
    record, scene, robot = _record_in_scene(args)
    try:
        trajectory = planned_trajectory(build_timeline(record, robot, scene), robot)
        mcap = write_bag(Path(args.bag), record, trajectory)
    except BtVlaError as exc:
        raise type(exc)(f"{args.record}: {exc}") from exc
    print(
        f"bt-vla: bag written to {folder}/ ({mcap.name}, metadata.yaml): {len(trajectory.points)} joint states over "
        f"{trajectory.points[-1].time_from_start_s:.1f} s, the planned trajectory, the instruction and the record",
        file=sys.stderr,
    )
    return 0


def _record_in_scene(args: argparse.Namespace):
    """The record of ``args.record``, its scene (``--scene`` or the bundled one it names) and robot."""
    from bt_vla.robot import load_robot
    from bt_vla.scene import load_scene

    record = _read_record(args.record)
    if args.scene:
        scene_path = _scene_path(args.scene)
    else:
        named = record.get("scene")
        scene_path = _scene_path(str(named)) if named else None
        if not named:
            raise BtVlaError(f"{args.record}: the record names no scene; give the scene it was made in: --scene FILE")
        if scene_path is None or not scene_path.is_file():
            raise BtVlaError(
                f"{args.record}: the record names scene {named!r}, which is not a bundled scene; give --scene FILE"
            )
    scene = load_scene(scene_path)
    if record.get("scene") and scene.name and record["scene"] != scene.name:
        print(f"bt-vla: warning: the record was made in scene {record['scene']!r}, not {scene.name!r}", file=sys.stderr)
    robot_name = args.robot or str(record.get("robot") or scene.robot_name or "panda")
    try:
        robot = load_robot(robot_name, scene.robot_base)
    except BtVlaError as exc:
        hint = "" if args.robot else " (the record's robot; give its config with --robot FILE)"
        raise type(exc)(f"{exc}{hint}") from exc
    return record, scene, robot


def _eval(args: argparse.Namespace) -> int:
    import time

    from bt_vla.eval_report import eval_html, format_scores
    from bt_vla.evaluate import EngineOptions, evaluate, report
    from bt_vla.progress import Progress
    from bt_vla.suite import load_suite

    for option, value in (("--out", args.out), ("--html", args.html), ("--plot", args.plot)):
        if value:
            check_output_path(Path(value), option)
    if args.workers is not None and args.workers < 1:
        raise BtVlaError(f"--workers: must be 1 or more, got {args.workers}")
    if args.workers is not None and args.scheduler:
        raise BtVlaError("--workers and --scheduler: give one (the Dask cluster has its own workers)")
    cases = load_suite(args.suite)
    from bt_vla.engine import Engine

    engine = Engine(rules_dir=args.rules, trees_dir=args.trees)  # bad rules or trees: refused here, not per worker
    _proposer(args, engine)  # and a bad proposer setting (or model file) too
    options = EngineOptions(
        rules_dir=args.rules,
        trees_dir=args.trees,
        policy=args.policy,
        proposer=args.proposer,
        proposer_model=str(Path(args.proposer_model).resolve()) if args.proposer == "learned" else args.proposer_model,
        proposer_url=args.proposer_url,
        proposer_timeout=args.proposer_timeout,
    )
    started = time.perf_counter()
    outcomes = evaluate(cases, workers=args.workers, scheduler=args.scheduler, options=options, progress=Progress())
    seconds = time.perf_counter() - started
    result = report(outcomes, seconds)
    if args.calibration or args.plot:
        from bt_vla.calibration import reliability

        result["calibration"] = reliability(outcomes)
    # the files first: a reader that closes the pipe early (| head) must not cost the report
    if args.out:
        _write_text(Path(args.out), json.dumps(result, indent=1) + "\n", "--out")
    if args.html:
        _write_text(Path(args.html), eval_html(result, f"bt_vla eval: {args.suite}"), "--html")
    if args.plot:
        from bt_vla.calibration import reliability_png

        try:
            Path(args.plot).write_bytes(reliability_png(result["calibration"]))
        except OSError as exc:
            raise BtVlaError(f"{args.plot}: --plot: cannot write it: {exc.strerror or exc}") from exc
        print(f"bt-vla: plot written to {args.plot}", file=sys.stderr)
    count = args.workers or os.cpu_count() or 1
    how = f"Dask at {args.scheduler}" if args.scheduler else f"{count} worker{'s' if count > 1 else ''}"
    print(f"{len(outcomes)} cases in {seconds:.1f} s ({len(outcomes) / seconds:.0f} decisions/s, {how})")
    print(format_scores(result, failures=args.failures))
    if "calibration" in result:
        _print_reliability(result["calibration"])
    return 0


def _print_reliability(rel: dict) -> None:
    ece = "-" if rel["ece"] is None else f"{rel['ece']:.3f}"
    print(f"\ncalibration of the stated confidence: ECE {ece} over {rel['cases']} cases")
    print(f"  {'confidence':>12} {'cases':>6} {'mean stated':>12} {'accuracy':>9}")
    for row in rel["bins"]:
        lo, hi = row["bin"]
        print(f"  {lo:>5.1f}-{hi:<6.1f} {row['cases']:>6} {row['confidence']:>12.3f} {row['accuracy']:>9.1%}")


def _calibrate(args: argparse.Namespace) -> int:
    from bt_vla.calibration import calibrate, check_overlay_folder, points, write_overlay
    from bt_vla.engine import Engine
    from bt_vla.evaluate import EngineOptions, evaluate
    from bt_vla.progress import Progress
    from bt_vla.suite import load_suite

    if not 0.0 < args.target_success < 1.0:
        raise BtVlaError(f"--target-success: must be between 0 and 1, got {args.target_success}")
    if not 0.0 < args.calibration_fraction < 1.0:
        raise BtVlaError(f"--calibration-fraction: must be between 0 and 1, got {args.calibration_fraction}")
    out = Path(args.out)
    check_overlay_folder(out)
    cases = load_suite(args.suite)
    Engine(rules_dir=args.rules, trees_dir=args.trees)  # bad rules: refused before any work
    options = EngineOptions(rules_dir=args.rules, trees_dir=args.trees)
    outcomes = evaluate(cases, workers=args.workers, options=options, progress=Progress())
    labelled = points(cases, outcomes)
    result = calibrate(
        labelled, {o["id"]: o for o in outcomes}, args.target_success, args.calibration_fraction, args.seed
    )
    path = write_overlay(out, result, args.suite)
    print(
        f"{len(labelled)} of {len(cases)} cases have a definite reference and a labelled answer: "
        f"{result.calibration_cases} to fit, {result.test_cases} held out"
    )
    print(f"threshold {result.threshold:.4f} (score = fit x detection confidence), target {result.target:.1%}")
    print(f"{'on the held-out cases':<24} {'coverage':>9} {'help rate':>10} {'exact set':>10} {'acts right':>11}")
    for name, r in (("calibrated", result.to_dict()), ("before (rule base)", result.before)):
        print(
            f"{name:<24} {r['coverage']:>9.1%} {r['help_rate']:>10.1%} {r['exact_set_rate']:>10.1%}"
            f" {r['act_correct_rate']:>11.1%}"
        )
    print(f"bt-vla: overlay written to {path}; use it with --rules {out}", file=sys.stderr)
    return 0


def _gen(args: argparse.Namespace) -> int:
    from bt_vla.progress import Progress
    from bt_vla.scenario_gen import generate, load_templates, write_suite

    if not 0.0 <= args.paraphrase_share <= 1.0:
        raise BtVlaError(f"--paraphrase-share: must be between 0 and 1, got {args.paraphrase_share}")
    if not 0 < args.n <= 10_000_000:
        raise BtVlaError(f"--n: must be between 1 and 10,000,000, got {args.n}")
    out = Path(args.out)
    check_output_path(out, "--out")
    templates = load_templates(args.templates)
    progress = Progress()

    def counted():
        for i, case in enumerate(generate(args.n, args.seed, templates, args.paraphrase_share), start=1):
            if i % 500 == 0 or i == args.n:
                progress(i, args.n, "cases")
            yield case

    count = write_suite(out, counted())
    print(f"bt-vla: {count} cases written to {out} (seed {args.seed}, templates {templates.source})", file=sys.stderr)
    return 0


def _convert(args: argparse.Namespace) -> int:
    from bt_vla.btcpp_xml import import_trees, to_xml
    from bt_vla.tree_loader import TreeLibrary
    from bt_vla.yaml_lines import read_text

    folder = Path(args.trees) if args.trees else trees_dir()
    if args.to:
        path = resolve_named(args.source, folder)
        library = TreeLibrary(path.parent)
        spec = library.get(path.stem)  # refused here, with file:line, if it is not a valid tree
        names = [spec.name] + [n for n in _called_trees(library, spec.name) if n != spec.name]
        trees = [yaml.safe_load(library.path_of(n).read_text(encoding="utf-8")) for n in names]
        text = to_xml(trees, main=spec.name)
        if args.out:
            check_output_path(Path(args.out), "--out")
            _write_text(Path(args.out), text, "--out")
        else:
            sys.stdout.write(text)
        return 0
    try:
        text = read_text(Path(args.source))
    except ValueError as exc:
        raise BtVlaError(str(exc)) from exc
    converted = import_trees(text, args.source, folder)
    out = Path(args.out) if args.out else None
    if out is not None and (out.is_dir() or len(converted) > 1):
        if not out.is_dir():
            raise BtVlaError(f"{out}: {len(converted)} trees need --out to be an existing folder")
        for name, body in converted.items():
            _write_text(out / f"{name}.yaml", body, "--out")
    elif out is not None:
        check_output_path(out, "--out")
        _write_text(out, next(iter(converted.values())), "--out")
    else:
        sys.stdout.write("\n---\n".join(converted.values()))
    return 0


def _called_trees(library, name: str, seen: list[str] | None = None) -> list[str]:
    """``name`` and every tree it calls through subtree nodes, each once, callers first."""
    seen = seen if seen is not None else []
    if name in seen:
        return seen
    seen.append(name)
    for call in library.get(name).subtrees:
        _called_trees(library, call[0], seen)
    return seen


def _train_proposer(args: argparse.Namespace) -> int:
    import time

    from bt_vla.proposers.learned import train, training_examples
    from bt_vla.suite import load_suite

    out = Path(args.out)
    check_output_path(out, "--out")
    if not 1 <= args.epochs <= 100_000:
        raise BtVlaError(f"--epochs: must be between 1 and 100,000, got {args.epochs}")
    examples = training_examples(load_suite(args.suite))
    started = time.perf_counter()
    model = train(examples, epochs=args.epochs)
    model.save(out)
    correct = sum(
        all(model.predict(text)[h][0] == intent.get(h, "none") for h in ("task", "noun", "color"))
        for text, intent in examples
    )
    print(
        f"bt-vla: trained on {len(examples)} cases in {time.perf_counter() - started:.1f} s "
        f"(training accuracy {correct / len(examples):.1%} on task, noun and colour); saved to {out}",
        file=sys.stderr,
    )
    return 0


def _ros2(args: argparse.Namespace) -> int:
    from bt_vla.ros2 import main as ros_main

    return ros_main(["bt-vla", *args.ros_args])


def _schema(args: argparse.Namespace) -> int:
    from bt_vla.schemas import schema

    text = json.dumps(schema(args.kind), indent=2) + "\n"
    if args.out:
        check_output_path(Path(args.out), "--out")
        _write_text(Path(args.out), text, "--out")
    else:
        sys.stdout.write(text)
    return 0


def _write_text(path: Path, text: str, option: str) -> None:
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise BtVlaError(f"{path}: {option}: cannot write it: {exc.strerror or exc}") from exc
    print(f"bt-vla: {option.lstrip('-')} written to {path}", file=sys.stderr)


def _audit_log(value: str | None) -> Path | None:
    """The audit log path, checked before anything runs: a decision must never be lost to a bad path."""
    if value is None:
        return None
    path = Path(value)
    check_output_path(path, "--log")
    if path.exists() and not path.is_file():
        raise BtVlaError(f"{path}: --log needs a regular file (not a device or pipe)")
    try:
        with path.open("a", encoding="utf-8"):
            pass
    except OSError as exc:
        raise BtVlaError(f"{path}: --log: cannot append to it: {exc.strerror or exc}") from exc
    return path


def _append_log(path: Path, record) -> None:
    try:
        with path.open("a", encoding="utf-8") as log:
            log.write(record.to_json(indent=None) + "\n")
    except OSError as exc:
        print(f"bt-vla: warning: {path}: could not append the record: {exc.strerror or exc}", file=sys.stderr)


def _save_ik_memory(engine, args: argparse.Namespace) -> None:
    """After the record is out: a memory that cannot be saved is a warning, not a lost decision."""
    if not args.ik_memory:
        return
    try:
        kept = engine.save_ik_memory()
    except BtVlaError as exc:
        print(f"bt-vla: warning: {exc}", file=sys.stderr)
        return
    print(f"bt-vla: {kept} IK solutions kept in {args.ik_memory}", file=sys.stderr)


def _chat(args: argparse.Namespace) -> int:
    from bt_vla.dialogue import Session
    from bt_vla.engine import Engine

    _check_robot_option(args)
    engine = Engine(
        rules_dir=args.rules, trees_dir=args.trees, robot=args.robot, ik_memory=args.ik_memory, realtime=args.realtime
    )
    scene = engine.load_scene(_scene_path(args.scene))
    history = Path(args.history) if args.history else None
    if history is not None:
        check_output_path(history, "--history")
    if args.resume:
        session = Session.resume(engine, scene, Path(args.resume), history)
        print(f"bt-vla: resumed after turn {session.turn} from {args.resume}", file=sys.stderr)
    else:
        session = Session(engine, scene, history=history)
    log = _audit_log(args.log)
    interactive = sys.stdin.isatty()
    if interactive:
        print("Talk to the robot (Ctrl-D or 'quit' to end).", file=sys.stderr)
    while True:
        if interactive:
            print("you> ", end="", flush=True)
        line = sys.stdin.readline()
        if not line or line.strip().lower() in ("quit", "exit", "bye"):
            break
        if not line.strip():
            continue
        try:
            turn = session.say(line)
        except BtVlaError as exc:  # one unusable line is answered, and the conversation goes on
            print(
                json.dumps({"said": line.strip()[:200], "error": str(exc)}) if args.json else f"robot> {exc}",
                flush=True,
            )
            continue
        if log is not None and turn.record is not None:
            _append_log(log, turn.record)
        if args.json:
            entry = {"said": turn.said, "reply": turn.reply}
            if turn.record is not None:
                entry["record"] = turn.record.to_dict()
            print(json.dumps(entry), flush=True)
        else:
            print(f"robot> {turn.reply}", flush=True)
    _save_ik_memory(engine, args)
    return 0


def _replay(args: argparse.Namespace) -> int:
    from bt_vla.replay import replay
    from bt_vla.robot import load_robot
    from bt_vla.scene import load_scene

    record = _read_record(args.record)
    name = args.robot or record.get("robot") or "panda"
    base = load_scene(_scene_path(args.scene)).robot_base if args.scene else None
    try:
        result = replay(record, load_robot(name, base))
    except BtVlaError as exc:
        raise type(exc)(f"{args.record}: {exc}") from exc
    if not result.steps:
        print(f"nothing to replay: the plan of {args.record} moves nothing (decision {record.get('decision')})")
        return 0
    for step in result.steps:
        what = "base at" if step.part == "base" else "hand at"
        print(
            f"{step.action:<14} {step.part:<6} {step.waypoints:>4} waypoints {step.duration_s:>6.1f} s  "
            f"peak speed {step.peak_speed_ratio:>4.0%} of the limit  {what} {step.reached}"
        )
    print(
        f"replayed {len(result.steps)} steps of {name} in {result.duration_s:.1f} s; "
        f"peak speed {result.peak_speed_ratio:.0%} of the velocity limits"
    )
    return 0


def _parse(args: argparse.Namespace) -> int:
    from bt_vla.parser import Vocabulary, parse, scene_vocabulary
    from bt_vla.rulebase import load_rules

    rules = load_rules(args.rules)
    vocabulary = Vocabulary()
    if args.scene:
        from bt_vla.scene import load_scene

        vocabulary = scene_vocabulary(load_scene(_scene_path(args.scene), rules.lexicon.fixed_classes).objects)
    parsed = parse(args.instruction, rules, vocabulary)
    print(json.dumps(parsed.to_dict(), indent=2))
    return 0


def _check(args: argparse.Namespace) -> int:
    from bt_vla.tree_loader import TreeLibrary

    paths = [Path(p) for p in args.paths] or [trees_dir()]
    failures = 0
    checked = 0
    for path in paths:
        if path.is_dir():
            results = TreeLibrary(path).check_all()
            if not results:
                print(f"{path}: no tree files (*.yaml) found", file=sys.stderr)
                failures += 1
        elif path.is_file():
            results = {str(path): _check_one(path)}
        else:
            print(f"{path}: no such file or folder", file=sys.stderr)
            failures += 1
            continue
        for file, problems in results.items():
            checked += 1
            if problems:
                failures += 1
                for problem in problems:
                    print(problem)
            else:
                print(f"{file}: ok")
    print(f"{checked} tree file(s) checked, {failures} with problems", file=sys.stderr)
    return EXIT_BAD_INPUT if failures else 0


def _check_one(path: Path) -> list[str]:
    from bt_vla.errors import TreeLoadError
    from bt_vla.tree_loader import TreeLibrary

    try:
        TreeLibrary(path.parent).get(path.stem)
    except TreeLoadError as exc:
        return exc.problems
    return []


def _show(args: argparse.Namespace) -> int:
    import py_trees

    from bt_vla.tree_loader import TreeLibrary

    path = resolve_named(args.tree, trees_dir())
    library = TreeLibrary(path.parent)
    spec = library.get(path.stem)
    print(f"{spec.name}: {spec.doc}")
    for name, decl in spec.params.items():
        req = "required" if decl.get("required") else f"default {decl.get('default')!r}"
        print(f"  param {name} ({req}): {decl.get('doc', '')}")
    placeholders = {p: d.get("default", f"<{p}>") for p, d in spec.params.items()}
    root = library.build(spec.name, None, placeholders, check_values=False)
    visited = _statuses_from_record(args.record, root) if args.record else None
    if visited is not None:
        print(f"statuses from {args.record} (- marks a node that did not run)")
    unicode = "utf" in (sys.stdout.encoding or "").lower()
    draw = py_trees.display.unicode_tree if unicode else py_trees.display.ascii_tree
    print(draw(root, show_status=visited is not None, visited=visited))
    for fmt in ("svg", "png"):
        target = getattr(args, fmt)
        if target:
            from bt_vla.tree_picture import render, to_dot

            render(to_dot(root, with_status=visited is not None), Path(target), fmt)
            print(f"bt-vla: drew {spec.name} to {target}", file=sys.stderr)
    return 0


def _statuses_from_record(path: str, root) -> dict:
    from bt_vla.tree_picture import mark_statuses
    from bt_vla.yaml_lines import read_text

    try:
        trace = json.loads(read_text(Path(path)))["trace"]
        return mark_statuses(root, trace)
    except (ValueError, KeyError, TypeError, RecursionError) as exc:
        raise BtVlaError(f"{path}: not a decision record with a trace: {exc}") from exc


def _nodes(args: argparse.Namespace) -> int:
    from bt_vla.nodes.registry import all_specs

    for name, spec in sorted(all_specs().items(), key=lambda kv: (kv[1].kind, kv[0])):
        print(f"{name}  [{spec.kind}]  {spec.doc}")
        for pname, param in spec.params.items():
            flag = "required" if param.required else "optional"
            choices = f" one of {', '.join(param.choices)};" if param.choices else ""
            print(f"    {pname}: {param.type}, {flag};{choices} {param.doc}")
    print("subtree  [include]  Run another tree file in place, with its parameters.")
    print("    tree: str, required; the name of the tree file (without .yaml)")
    print("    params: mapping, optional; values for the called tree's parameters ($param references allowed)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
