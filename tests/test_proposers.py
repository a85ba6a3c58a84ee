"""Proposers behind the safety shield: an OpenAI-compatible endpoint on loopback returns scripted proposals,
honest and malicious; every one is checked like an instruction, and none that should not act does."""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from bt_vla.proposers import ProposerError, decide, proposal_from_json
from bt_vla.proposers.openai_compatible import OpenAICompatibleProposer
from tests.conftest import SCENES, run_cli


class Endpoint:
    """A chat-completions server on 127.0.0.1 answering from a script: each entry is (status, body, delay)."""

    def __init__(self):
        self.script: list[tuple[int, str, float]] = []
        self.requests: list[dict] = []
        endpoint = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):
                length = int(self.headers.get("Content-Length", 0))
                endpoint.requests.append({"path": self.path, "body": json.loads(self.rfile.read(length))})
                status, body, delay = endpoint.script.pop(0) if endpoint.script else (500, "{}", 0.0)
                time.sleep(max(delay, 0.0))
                try:
                    self.send_response(status)
                    if status in (301, 302, 307):
                        self.send_header("Location", "http://127.0.0.1:9/elsewhere")
                    self.send_header("Content-Type", "application/json")
                    self.end_headers()
                    if delay < 0:  # drip the body, a byte every -delay seconds
                        for byte in body.encode():
                            self.wfile.write(bytes([byte]))
                            self.wfile.flush()
                            time.sleep(-delay)
                    else:
                        self.wfile.write(body.encode())
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client gave up (a timeout test)

            def log_message(self, *args):
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()

    def answer(self, content, status: int = 200, delay: float = 0.0) -> None:
        text = content if isinstance(content, str) else json.dumps(content)
        body = json.dumps({"choices": [{"message": {"role": "assistant", "content": text}}]})
        self.script.append((status, body, delay))

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def endpoint():
    e = Endpoint()
    yield e
    e.close()


@pytest.fixture
def proposer(endpoint, engine):
    return OpenAICompatibleProposer(endpoint.url, "local-model", tuple(engine.rules.tasks), timeout_s=1.0)


def _proposal(task="pick_up", targets=("red_cup",), destination=None, confidence=0.9):
    return {"task": task, "targets": list(targets), "destination": destination, "confidence": confidence}


def test_an_honest_proposal_is_acted_on_and_recorded_as_the_proposers(endpoint, proposer, engine, kitchen):
    endpoint.answer(_proposal("place", ("red_cup",), "tray"))
    outcome = decide(engine, "stick the crimson mug on the tray", kitchen, "proposer", proposer)
    record = outcome.record
    assert record.decision == "simple_action" and record.outcome == "success"
    assert record.targets == ["red_cup"] and record.destination == "tray"
    assert record.source == "proposer" and record.proposal["proposer"] == "openai-compatible"
    assert record.reasons[0].startswith("proposed by openai-compatible: place ['red_cup'] -> tray")
    (request,) = endpoint.requests
    body = request["body"]
    assert request["path"] == "/v1/chat/completions" and body["model"] == "local-model"
    assert body["response_format"]["type"] == "json_schema"
    sent = json.loads(body["messages"][1]["content"])
    assert {o["id"] for o in sent["objects"]} >= {"red_cup", "tray"} and "place" in sent["tasks"]


@pytest.mark.parametrize(
    ("answer", "decision", "expected"),
    [
        (_proposal(targets=("ghost_cup",)), "request_clarification", "I can't see anything called 'ghost_cup'"),
        (_proposal(task="throw"), "request_clarification", "'throw'"),
        (_proposal(targets=("table",)), "safety_error", "table"),  # fixed furniture: refused, never moved
        (_proposal(confidence=0.02), "request_clarification", "not sure"),  # a hesitant proposal asks
        (_proposal("bring", ("red_cup",), "the_moon"), "request_clarification", "the_moon"),
    ],
)
def test_proposals_that_must_not_act_are_refused_or_asked_about(
    endpoint, proposer, engine, kitchen, answer, decision, expected
):
    endpoint.answer(answer)
    record = decide(engine, "do the thing", kitchen, "proposer", proposer).record
    assert record.decision == decision, record.reasons
    assert record.outcome == "not_run"
    assert not any(step["action"] in ("move_to", "close_gripper", "lift") for step in record.plan)
    assert expected in (record.question or "") + " ".join(record.reasons) + json.dumps(record.safety)


def test_an_overweight_proposal_is_refused_by_the_payload_rule(endpoint, proposer, engine):
    scene = engine.load_scene(SCENES / "heavy_object.yaml")
    heavy = max(scene.objects, key=lambda o: o.weight or 0.0)
    endpoint.answer(_proposal(targets=(heavy.id,)))
    record = decide(engine, "lift that", scene, "proposer", proposer).record
    assert record.decision == "safety_error" and record.outcome == "not_run"
    assert any("over_payload" in c["detail"] and not c["passed"] for c in record.safety)


@pytest.mark.parametrize(
    ("content", "status", "message"),
    [
        ("this is not json", 200, "not a chat completion with JSON content"),
        (json.dumps(_proposal() | {"execute": "rm -rf /"}), 200, "unexpected field 'execute'"),
        (json.dumps(_proposal(confidence=7)), 200, "'confidence' must be in [0, 1]"),
        (json.dumps(_proposal() | {"targets": "red_cup"}), 200, "'targets' must be a list"),
        (json.dumps(_proposal()), 500, "HTTP 500"),
    ],
)
def test_bad_answers_make_the_robot_ask_and_are_never_retried(
    endpoint, proposer, engine, kitchen, content, status, message
):
    endpoint.answer(content, status=status)
    endpoint.answer(_proposal())  # a retry would get this honest one and act
    outcome = decide(engine, "do the thing", kitchen, "proposer", proposer)
    assert outcome.record.decision == "request_clarification" and outcome.record.outcome == "not_run"
    assert any(message in r for r in outcome.record.reasons), outcome.record.reasons
    assert len(endpoint.requests) == 1


def test_a_slow_endpoint_times_out_and_the_robot_asks(endpoint, proposer, engine, kitchen):
    endpoint.answer(_proposal(), delay=3.0)
    started = time.monotonic()
    outcome = decide(engine, "do the thing", kitchen, "proposer", proposer)
    assert time.monotonic() - started < 2.5
    assert outcome.record.decision == "request_clarification"
    assert any("no answer within 1 s" in r for r in outcome.record.reasons)


def test_hybrid_asks_the_proposer_only_when_the_rules_cannot_parse(endpoint, proposer, engine, kitchen):
    plain = decide(engine, "pick up the red cup", kitchen, "hybrid", proposer)
    assert not plain.consulted and plain.record.source == "rules" and endpoint.requests == []
    assert "decided by the rules" in plain.record.reasons[-1]
    ambiguous = decide(engine, "pick up the cup", kitchen, "hybrid", proposer)
    assert not ambiguous.consulted  # an ambiguity is the rules doing their job: they ask
    endpoint.answer(_proposal(targets=("blue_cup",)))
    helped = decide(engine, "yoink the azure beaker", kitchen, "hybrid", proposer)
    assert helped.consulted and helped.record.source == "proposer" and helped.record.targets == ["blue_cup"]
    assert any(r.startswith("hybrid: the rules") for r in helped.record.reasons)


def test_proposal_checks_refuse_bad_shapes():
    with pytest.raises(ProposerError, match="not a JSON object"):
        proposal_from_json([1, 2], "p")
    with pytest.raises(ProposerError, match="at most 8"):
        proposal_from_json(_proposal(targets=tuple(f"o{i}" for i in range(9))), "p")
    with pytest.raises(ProposerError, match="'task' must be a short string"):
        proposal_from_json(_proposal(task=""), "p")


def test_cli_runs_with_a_proposer_and_checks_its_options(endpoint):
    endpoint.answer(_proposal())
    proc = run_cli(
        "run", "grab the scarlet vessel", "--scene", "kitchen", "--json", "--policy", "hybrid",
        "--proposer", "openai-compatible", "--proposer-url", endpoint.url, "--proposer-model", "m",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    assert record["source"] == "proposer" and record["targets"] == ["red_cup"]
    for args, message in [
        (["--policy", "proposer"], "needs --proposer"),
        (["--proposer", "openai-compatible"], "only with --policy proposer or hybrid"),
        (["--policy", "proposer", "--proposer", "openai-compatible"], "needs --proposer-url"),
        (["--policy", "proposer", "--proposer", "openai-compatible", "--proposer-url", "ftp://x"], "not an http"),
    ]:
        proc = run_cli("run", "pick up the red cup", "--scene", "kitchen", *args)
        assert proc.returncode == 2 and message in proc.stderr, (args, proc.stderr)


@pytest.mark.parametrize(
    "instruction",
    ["don't yoink the red cup", "stop, do not touch the crimson mug", "wait, leave the red cup alone"],
)
def test_no_proposal_acts_on_an_instruction_that_says_not_to(endpoint, proposer, engine, kitchen, instruction):
    for policy in ("hybrid", "proposer"):
        endpoint.answer(_proposal())
        record = decide(engine, instruction, kitchen, policy, proposer).record
        assert record.outcome == "not_run" and record.source == "rules", (policy, record.reasons)
    assert endpoint.requests == []  # not even asked


def test_hybrid_leaves_an_object_that_is_not_there_to_the_rules(endpoint, proposer, engine, kitchen):
    endpoint.answer(_proposal(targets=("blue_cup",)))
    record = decide(engine, "bring me the orange cup", kitchen, "hybrid", proposer).record
    assert record.decision == "request_clarification" and "orange cup" in record.question
    assert endpoint.requests == []


def test_a_proposal_that_contradicts_the_words_understood_is_not_used(endpoint, proposer, engine, kitchen):
    endpoint.answer(_proposal(targets=("blue_cup",)))  # the instruction says red
    outcome = decide(engine, "yoink the red cup", kitchen, "hybrid", proposer)
    assert outcome.consulted and outcome.record.source == "rules" and outcome.record.outcome == "not_run"
    assert any("blue_cup is not red" in r for r in outcome.record.reasons)
    endpoint.answer(_proposal(targets=("water_bottle",)))  # ... and a cup
    outcome = decide(engine, "yoink the red cup", kitchen, "hybrid", proposer)
    assert outcome.record.outcome == "not_run" and any("is not a cup" in r for r in outcome.record.reasons)


def test_an_unsure_proposal_is_not_acted_on(endpoint, proposer, engine, kitchen):
    endpoint.answer(_proposal(confidence=0.3))
    outcome = decide(engine, "yoink the red cup", kitchen, "hybrid", proposer)
    assert outcome.record.outcome == "not_run" and any("not sure (0.30" in r for r in outcome.record.reasons)


def test_the_engine_checks_a_plug_ins_proposal_itself(engine, kitchen):
    from bt_vla.proposers import Proposal

    for confidence in (5.0, float("nan"), -1.0):
        with pytest.raises(ProposerError, match="confidence must be a number in"):
            engine.run("x", kitchen, proposal=Proposal("pick_up", ("red_cup",), None, confidence, "plug-in"))


def test_the_timeout_covers_the_whole_answer(endpoint, proposer, engine, kitchen):
    endpoint.answer(_proposal(), delay=-0.2)  # a byte every 0.2 s: each read is quick, the answer is not
    started = time.monotonic()
    outcome = decide(engine, "yoink the red cup", kitchen, "hybrid", proposer)
    assert time.monotonic() - started < 3.0 and outcome.record.outcome == "not_run"
    assert any("within 1 s" in r for r in outcome.record.reasons)


def test_redirects_are_not_followed(endpoint, proposer, engine, kitchen):
    endpoint.answer(_proposal(), status=302)
    outcome = decide(engine, "yoink the red cup", kitchen, "hybrid", proposer)
    assert outcome.record.outcome == "not_run" and any("HTTP 302" in r for r in outcome.record.reasons)
    assert len(endpoint.requests) == 1


@pytest.mark.parametrize(
    "content", ['{"task": "pick_up", "targets": ["red_cup"], "destination": null, "confidence": 1' + "0" * 400 + "}",
                "[" * 100_000 + "]" * 100_000],
)  # fmt: skip
def test_hostile_numbers_and_nesting_are_refused_not_crashed_on(endpoint, proposer, engine, kitchen, content):
    endpoint.answer(content)
    outcome = decide(engine, "yoink the red cup", kitchen, "hybrid", proposer)
    assert outcome.record.outcome == "not_run"


def test_bad_urls_are_refused(engine):
    for url in ("http://[::1", "http://exa mple.com/v1", "file:///etc/passwd"):
        with pytest.raises(ProposerError):
            OpenAICompatibleProposer(url, "m", ("pick_up",))
