"""`bt-vla chat`: a scripted dialogue on stdin through the real CLI, and the session underneath."""

import json
import subprocess
import sys

import pytest

from bt_vla.dialogue import Session

from .conftest import ROOT


def chat(lines, *args):
    proc = subprocess.run(
        [sys.executable, str(ROOT / "cli.py"), "chat", *args],
        input="\n".join(lines) + "\n",
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    return [line.removeprefix("robot> ") for line in proc.stdout.splitlines()]


def test_a_clarification_dialogue_resolves_and_moves_things(tmp_path):
    history = tmp_path / "chat.jsonl"
    replies = chat(
        [
            "pick up the red cup",
            "the left one",
            "put it on the tray",
            "now the other one",
            "pick up the red cup",
            "never mind",
            "pick up the mug",
            "the one on the table",
        ],
        "--scene",
        "two_red_cups",
        "--history",
        str(history),
    )
    assert replies == [
        "Which cup: the red cup on the left or the red cup on the right?",
        "Done: picked up red_cup_left.",
        "Done: put red_cup_left on tray.",
        "Done: put red_cup_right on tray.",
        "Which cup: the red cup at the back or the red cup at the front?",  # both on the tray now
        "OK, never mind.",
        "Which mug: the red cup at the back or the red cup at the front?",
        "That isn't one of them. Which one: the red cup at the back or the red cup at the front?",
    ]
    turns = [json.loads(line) for line in history.read_text().splitlines()]
    assert [t["turn"] for t in turns] == list(range(1, 9))
    final = turns[3]["final_positions"]
    assert final["red_cup_right"][:2] != turns[2]["final_positions"]["red_cup_left"][:2]  # side by side
    assert turns[-1]["memory"]["pending"]["candidates"] == ["red_cup_left", "red_cup_right"]


def test_answers_by_colour_ordinal_and_side(tmp_path):
    replies = chat(
        ["pick up the cup", "the blue one", "put it on the tray", "pick up the cup", "the second"],
        "--scene",
        "kitchen",
    )
    assert replies[0] == "Which cup: the red cup or the blue cup?"
    assert replies[1] == "Done: picked up blue_cup."
    assert replies[2] == "Done: put blue_cup on tray."
    assert replies[3].startswith("Which cup:")
    assert replies[4] == "Done: picked up blue_cup."  # second from the left: the blue cup, now on the tray


def test_questions_name_what_the_candidates_stand_on():
    replies = chat(
        ["pick up the red cup", "the left one", "put it on the tray", "pick up the red cup", "the one on the table"],
        "--scene",
        "two_red_cups",
    )
    assert replies[3] == "Which cup: the red cup on the grey tray or the red cup on the brown table?"
    assert replies[4] == "Done: picked up red_cup_right."


def test_resume_continues_from_the_history(tmp_path):
    history = tmp_path / "h.jsonl"
    chat(["pick up the red cup", "the right one"], "--scene", "two_red_cups", "--history", str(history))
    replies = chat(["put it on the tray"], "--scene", "two_red_cups", "--resume", str(history))
    assert replies == ["Done: put red_cup_right on tray."]  # "it" and the held cup came from the file
    assert len(history.read_text().splitlines()) == 3


def test_resume_with_a_broken_history_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.jsonl"
    bad.write_text("not json\n")
    proc = subprocess.run(
        [sys.executable, str(ROOT / "cli.py"), "chat", "--scene", "kitchen", "--resume", str(bad)],
        input="",
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2 and f"{bad}:1: not a history line" in proc.stderr


def test_pronouns_and_the_red_one_across_turns(engine, kitchen):
    session = Session(engine, kitchen)
    assert session.say("pick up the blue cup").reply == "Done: picked up blue_cup."
    assert session.say("put it on the tray").reply == "Done: put blue_cup on tray."
    assert session.say("now bring me the red one").reply == "Done: brought red_cup to you."
    assert session.memory.held is None and session.memory.recent == ("red_cup",)


def test_chat_json_lines(tmp_path):
    lines = chat(["pick up the red cup"], "--scene", "kitchen", "--json")
    entry = json.loads(lines[0])
    assert entry["reply"] == "Done: picked up red_cup." and entry["record"]["decision"] == "simple_action"


def test_put_it_back_returns_the_object_where_it_stood(engine, kitchen):
    session = Session(engine, kitchen)
    session.say("pick up the red cup")
    session.say("put it on the tray")
    turn = session.say("put it back")
    assert turn.reply == "Done: put red_cup on table."
    assert turn.record.final_positions["red_cup"] == pytest.approx(list(kitchen.get("red_cup").position), abs=1e-3)
    assert session.say("put the blue cup back").reply.startswith("The blue cup is where it was")


def test_nothing_is_picked_from_under_another_object(engine):
    breakfast = engine.load_scene(ROOT / "scenes" / "breakfast.yaml")
    session = Session(engine, breakfast)
    session.say("put the apple on the tray")
    assert session.say("put the banana on the apple").reply == "Done: put banana on apple."
    reply = session.say("pick up the fruit under the banana").reply
    assert reply == "I won't do that: banana rests on apple; take it off first."


def test_what_was_handed_over_is_with_the_person(engine, kitchen):
    session = Session(engine, kitchen)
    assert session.say("bring me the red cup").reply == "Done: brought red_cup to you."
    assert session.say("put it down").reply.startswith("I gave you red_cup")
    assert "red_cup" not in session.memory.objects_now({o.id: o for o in kitchen.objects})


def test_resume_refuses_a_history_of_another_scene(tmp_path):
    history = tmp_path / "h.jsonl"
    chat(["pick up the red cup"], "--scene", "kitchen", "--history", str(history))
    proc = subprocess.run(
        [sys.executable, str(ROOT / "cli.py"), "chat", "--scene", "two_red_cups", "--resume", str(history)],
        input="",
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2 and "recorded on scene 'kitchen', not 'two_red_cups'" in proc.stderr
