"""A proposer that asks any OpenAI-compatible chat endpoint (a local llama.cpp, vLLM or Ollama server).

The request names the model, gives the scene's objects (id, class, colour, position) and the tasks the
rule base knows, and asks for a JSON answer in ``PROPOSAL_SCHEMA`` (``response_format: json_schema``, which
those servers support). One request per instruction, with a timeout and **no retries**: a retried request
could come back as a second, different proposal for the same instruction. Anything unexpected (a timeout,
an HTTP error, a body that is not the chat-completions format, content that is not the schema) is a
``ProposerError``, and the robot asks instead. Whatever comes back is a proposal, never a command: the
engine checks it like any instruction.
"""

from __future__ import annotations

import http.client
import json
import socket
import time
import urllib.error
import urllib.parse
import urllib.request
from typing import Any

from bt_vla.proposers import PROPOSAL_SCHEMA, Proposal, ProposerError, proposal_from_json

MAX_RESPONSE_BYTES = 1_000_000
SYSTEM = (
    "You turn a robot instruction into a structured proposal. Use only object ids from the scene list, "
    "'user' for the person, and only the tasks listed. Answer with JSON matching the schema; say how sure "
    "you are in 'confidence' (0 to 1)."
)


class OpenAICompatibleProposer:
    name = "openai-compatible"

    def __init__(self, url: str, model: str, tasks: tuple[str, ...], timeout_s: float = 10.0, api_key: str = ""):
        try:
            parts = urllib.parse.urlsplit(url)
            parts.port  # noqa: B018 (raises on a bad port)
        except ValueError as exc:
            raise ProposerError(f"--proposer-url: {url!r} is not a URL: {exc}") from exc
        if parts.scheme not in ("http", "https") or not parts.hostname or any(c.isspace() for c in url):
            raise ProposerError(f"--proposer-url: {url!r} is not an http(s) URL (e.g. http://127.0.0.1:8080/v1)")
        if not model:
            raise ProposerError("--proposer-model: name the model the endpoint serves")
        self.url = url.rstrip("/") + "/chat/completions"
        self.model = model
        self.tasks = tasks
        self.timeout_s = timeout_s
        self.api_key = api_key

    def request_body(self, instruction: str, scene: Any) -> dict[str, Any]:
        objects = [
            {"id": o.id, "class": o.cls, "color": o.color, "position": [round(v, 3) for v in o.position]}
            for o in scene.objects
        ]
        user = json.dumps({"instruction": instruction, "tasks": list(self.tasks), "objects": objects})
        return {
            "model": self.model,
            "messages": [{"role": "system", "content": SYSTEM}, {"role": "user", "content": user}],
            "temperature": 0,
            "response_format": {
                "type": "json_schema",
                "json_schema": {"name": "proposal", "strict": True, "schema": PROPOSAL_SCHEMA},
            },
        }

    def propose(self, instruction: str, scene: Any) -> Proposal:
        body = json.dumps(self.request_body(instruction, scene)).encode("utf-8")
        headers = {"Content-Type": "application/json"}
        if self.api_key:
            headers["Authorization"] = f"Bearer {self.api_key}"
        request = urllib.request.Request(self.url, data=body, headers=headers, method="POST")
        deadline = time.monotonic() + self.timeout_s  # for the whole answer, not each read of it
        try:
            with _OPENER.open(request, timeout=self.timeout_s) as response:
                raw = _read_until(response, deadline, self.timeout_s)
        except urllib.error.HTTPError as exc:
            raise ProposerError(f"{self.name}: the endpoint answered HTTP {exc.code}") from exc
        except TimeoutError as exc:
            raise ProposerError(f"{self.name}: no answer within {self.timeout_s:g} s") from exc
        except (urllib.error.URLError, OSError, http.client.HTTPException, ValueError) as exc:
            reason = getattr(exc, "reason", exc)
            if isinstance(reason, TimeoutError | socket.timeout):
                raise ProposerError(f"{self.name}: no answer within {self.timeout_s:g} s") from exc
            raise ProposerError(f"{self.name}: cannot reach {self.url}: {reason}") from exc
        if len(raw) > MAX_RESPONSE_BYTES:
            raise ProposerError(f"{self.name}: the answer is larger than {MAX_RESPONSE_BYTES} bytes")
        try:
            content = json.loads(raw)["choices"][0]["message"]["content"]
            data = json.loads(content) if isinstance(content, str) else content
        except (ValueError, KeyError, IndexError, TypeError, RecursionError) as exc:
            raise ProposerError(f"{self.name}: the answer is not a chat completion with JSON content") from exc
        return proposal_from_json(data, self.name)


class _NoRedirects(urllib.request.HTTPRedirectHandler):
    """A redirect would turn the POST into a second request, perhaps to another host with the key."""

    def redirect_request(self, req, fp, code, msg, headers, newurl):
        return None


_OPENER = urllib.request.build_opener(_NoRedirects)


def _read_until(response: Any, deadline: float, timeout_s: float) -> bytes:
    chunks: list[bytes] = []
    size = 0
    while True:
        if time.monotonic() > deadline:
            raise TimeoutError(f"no complete answer within {timeout_s:g} s")
        chunk = response.read1(65536)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)
        size += len(chunk)
        if size > MAX_RESPONSE_BYTES:
            return b"".join(chunks)  # the caller refuses it as too large
