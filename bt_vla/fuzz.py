"""Fuzzing the inputs: mutate valid scenes, trees, rule files, robot configs, event files and
instructions, and check that every one either loads or is refused with a ``BtVlaError`` whose message
names the file (and so exits 2 from the CLI), in bounded time. Anything else (another exception, a hang)
is a finding. Shared by the test suite and ``bench/fuzz.py``.

Mutations are structural (a value replaced by junk of another type, NaN, infinity, a huge number or
string; a key deleted, renamed or added; an item duplicated) or textual (the file truncated, bytes
that are not UTF-8 inserted, characters swapped, a line repeated), plus YAML bombs and deep nesting.
"""

from __future__ import annotations

import copy
import json
import random
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from bt_vla.errors import BtVlaError
from bt_vla.events import load_events
from bt_vla.parser import parse, scene_vocabulary
from bt_vla.resources import robots_dir, rules_dir, scenes_dir, trees_dir
from bt_vla.robot import load_robot_config
from bt_vla.rulebase import load_rules
from bt_vla.scene import load_scene
from bt_vla.tree_loader import load_tree_spec

JUNK: tuple[Any, ...] = (
    None,
    "",
    "x" * 5000,
    -1,
    0,
    1e308,
    float("nan"),
    float("inf"),
    -float("inf"),
    True,
    [],
    {},
    [[[[[]]]]],
    {"a": {"b": {"c": 1}}},
    "ﬁ\u202e\u0000",
    12345678901234567890,
    [1, "two", None],
    "../../etc/passwd",
)
TIME_LIMIT_S = 5.0


@dataclass
class Finding:
    kind: str
    mutation: str
    problem: str


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node[:20]):
            out += _paths(v, (*prefix, i))
    return out


def _set(node: Any, path: tuple, value: Any) -> None:
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


def _delete(node: Any, path: tuple) -> None:
    for key in path[:-1]:
        node = node[key]
    del node[path[-1]]


def mutate_data(data: Any, rng: random.Random) -> tuple[Any, str]:
    data = copy.deepcopy(data)
    paths = [p for p in _paths(data) if p]
    if not paths:
        return rng.choice(JUNK), "replaced the whole document"
    path = rng.choice(paths)
    move = rng.choice(("junk", "junk", "delete", "add", "duplicate"))
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if move == "junk":
        value = rng.choice(JUNK)
        _set(data, path, value)
        return data, f"{'.'.join(map(str, path))} = {value!r:.40}"
    if move == "delete":
        _delete(data, path)
        return data, f"deleted {'.'.join(map(str, path))}"
    if move == "add" and isinstance(parent, dict):
        parent[f"unexpected_{rng.randint(0, 99)}"] = rng.choice(JUNK)
        return data, f"added an unknown key next to {'.'.join(map(str, path))}"
    if isinstance(parent, list):
        parent.append(copy.deepcopy(parent[path[-1]]))
        return data, f"duplicated {'.'.join(map(str, path))}"
    _set(data, path, rng.choice(JUNK))
    return data, f"{'.'.join(map(str, path))} = junk"


def mutate_text(text: str, rng: random.Random) -> tuple[bytes, str]:
    raw = text.encode("utf-8")
    move = rng.choice(("truncate", "bytes", "swap", "repeat", "bomb", "deep"))
    if move == "truncate":
        cut = rng.randint(0, max(0, len(raw) - 1))
        return raw[:cut], f"truncated at byte {cut}"
    if move == "bytes":
        at = rng.randint(0, len(raw))
        return raw[:at] + bytes([0xFF, 0xFE, 0x80]) + raw[at:], f"non-UTF-8 bytes at {at}"
    if move == "swap" and len(raw) > 2:
        i, j = sorted(rng.sample(range(len(raw)), 2))
        b = bytearray(raw)
        b[i], b[j] = b[j], b[i]
        return bytes(b), f"swapped bytes {i} and {j}"
    if move == "repeat":
        lines = text.splitlines(keepends=True)
        k = rng.randrange(len(lines)) if lines else 0
        return "".join(lines[:k] + lines[k : k + 1] * 2 + lines[k + 1 :]).encode("utf-8"), f"line {k + 1} twice"
    if move == "bomb":
        levels = ['a: &a ["x","x","x","x","x","x","x","x","x","x"]']
        for n in range(1, 9):
            prev = chr(ord("a") + n - 1)
            levels.append(f"{chr(ord('a') + n)}: &{chr(ord('a') + n)} [{', '.join(['*' + prev] * 10)}]")
        return ("\n".join(levels) + "\n").encode(), "a billion-laughs YAML bomb"
    depth = 20000
    return ("x: " + "[" * depth + "]" * depth + "\n").encode(), f"lists nested {depth} deep"


def _check(kind: str, mutation: str, load: Callable[[], Any], source: str | None) -> Finding | None:
    start = time.perf_counter()
    try:
        load()
    except BtVlaError as exc:
        message = str(exc)
        if source is not None and source not in message:
            return Finding(kind, mutation, f"the message does not name {source}: {message[:200]}")
        if "Traceback" in message:
            return Finding(kind, mutation, "the message carries a traceback")
    except RecursionError:
        return Finding(kind, mutation, "RecursionError escaped")
    except Exception as exc:  # anything else is a crash: exit 1 instead of 2
        return Finding(kind, mutation, f"{type(exc).__name__} escaped: {str(exc)[:200]}")
    elapsed = time.perf_counter() - start
    if elapsed > TIME_LIMIT_S:
        return Finding(kind, mutation, f"took {elapsed:.1f} s")
    return None


def _seed_files() -> dict[str, list[Path]]:
    return {
        "scene": sorted(scenes_dir().glob("*.yaml")),
        "tree": sorted(trees_dir().glob("*.yaml")),
        "rules": sorted(rules_dir().glob("*.yaml")),
        "robot": sorted(robots_dir().glob("*.yaml")),
    }


def fuzz_case(rng: random.Random, workdir: Path, rules: Any) -> Finding | None:
    """One mutated input of a random kind, checked."""
    kind = rng.choice(("scene", "scene", "tree", "rules", "robot", "events", "instruction"))
    if kind == "instruction":
        return _instruction_case(rng, rules)
    if kind == "events":
        text = "events:\n  - {tick: 3, estop: true}\n  - {tick: 5, move: red_cup, position: [0.5, 0.1, 0.05]}\n"
        data = yaml.safe_load(text)
        seed_name = "events.yaml"
    else:
        seed = rng.choice(_seed_files()[kind])
        text = seed.read_text(encoding="utf-8")
        data = yaml.safe_load(text)
        seed_name = seed.name
    if rng.random() < 0.5:
        mutated, mutation = mutate_data(data, rng)
        try:
            payload = yaml.safe_dump(mutated, allow_unicode=True).encode("utf-8")
        except (yaml.YAMLError, ValueError, TypeError):
            payload = json.dumps(mutated, default=str).encode("utf-8")
    else:
        payload, mutation = mutate_text(text, rng)
    mutation = f"{seed_name}: {mutation}"
    if kind == "rules":
        folder = Path(tempfile.mkdtemp(dir=workdir))
        path = folder / seed_name
        path.write_bytes(payload)
        return _check(kind, mutation, lambda: load_rules(folder), str(path))
    path = workdir / f"{kind}_{rng.randrange(10**9)}_{seed_name}"
    path.write_bytes(payload)
    loaders = {
        "scene": lambda: load_scene(path),
        "tree": lambda: load_tree_spec(path),
        "robot": lambda: load_robot_config(path),
        "events": lambda: load_events(path),
    }
    return _check(kind, mutation, loaders[kind], str(path))


def _instruction_case(rng: random.Random, rules: Any) -> Finding | None:
    pieces = ["pick up", "the", "red", "cup", "and", "put", "it", "on", "tray", "don't", "not", "then", "me"]
    choice = rng.choice(("words", "unicode", "huge", "control", "empty"))
    if choice == "words":
        text = " ".join(rng.choice(pieces) for _ in range(rng.randint(1, 30)))
    elif choice == "unicode":
        text = "".join(chr(rng.randint(0x20, 0x2FFFF)) for _ in range(rng.randint(1, 200)))
    elif choice == "huge":
        text = "pick up the cup " * rng.randint(1000, 700_000)  # up to about 10 MB
    elif choice == "control":
        text = "pick up\x00 the\x1b[31m red\r\n cup\t\u202e"
    else:
        text = rng.choice(("", " ", "\n\n", "..."))
    vocabulary = scene_vocabulary(load_scene(scenes_dir() / "kitchen.yaml").objects)
    return _check("instruction", f"{choice} ({len(text):,} characters)", lambda: parse(text, rules, vocabulary), None)


def run_fuzz(cases: int, seed: int = 1) -> tuple[int, list[Finding], dict[str, int]]:
    rng = random.Random(seed)
    rules = load_rules()
    findings: list[Finding] = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(cases):
            finding = fuzz_case(rng, Path(tmp), rules)
            if finding is not None:
                findings.append(finding)
    return cases, findings, {}
