"""A meshcat server that listens on 127.0.0.1 only, and the client that sends it a plan.

meshcat's own server binds its ZeroMQ socket to 127.0.0.1 but its web server to every interface, which
would show the robot's plan to the whole network. ``LoopbackBridge`` is meshcat's bridge with the web
application bound to loopback; ``LiveViewer`` runs it in a child process (``python -m
bt_vla.playback.server``) or connects to a server already running, sends the drawing commands, and stops
the child when closed. It never asks the server to wait for a browser: meshcat 0.3.2 deadlocks when
``wait`` follows commands.
"""

from __future__ import annotations

import contextlib
import os
import re
import select
import subprocess
import sys
import time
from typing import Any

from bt_vla.errors import PlaybackError

LOOPBACK = "127.0.0.1"
_LOOPBACK_TCP = re.compile(r"^tcp://(127\.0\.0\.1|localhost|\[::1\]):(\d{1,5})$")
START_TIMEOUT_S = 20.0
REPLY_TIMEOUT_S = 10.0


class LiveViewer:
    """A live meshcat viewer: ``send`` commands, read ``web_url``, ``close`` to stop a server it started."""

    def __init__(self, zmq_url: str | None = None):
        self.process: subprocess.Popen | None = None
        if zmq_url is None:
            self.process, zmq_url, self.web_url = _start_server()
        else:
            check_zmq_url(zmq_url)
        self.zmq_url = zmq_url
        try:
            self._socket = _connect(zmq_url)
        except Exception as exc:  # zmq.ZMQError: an address zmq cannot use
            self.close_process()
            raise PlaybackError(f"cannot connect to the meshcat server at {zmq_url}: {exc}") from exc
        try:
            if self.process is None:
                self.web_url = self._request(b"url").decode("utf-8")
        except PlaybackError:
            self.close()
            raise

    def _request(self, *frames: bytes) -> bytes:
        import zmq

        try:
            self._socket.send_multipart(list(frames))
            return self._socket.recv()
        except zmq.error.Again as exc:
            raise PlaybackError(
                f"the meshcat server at {self.zmq_url} did not answer within {REPLY_TIMEOUT_S:.0f} s"
            ) from exc

    def send(self, commands: list[Any]) -> None:
        import umsgpack

        for command in commands:
            lowered = command.lower()
            packed = umsgpack.packb(lowered, force_float_precision="single")  # as the HTML export has them
            self._request(lowered["type"].encode(), lowered["path"].encode(), packed)

    def close(self) -> None:
        self._socket.close(linger=0)
        self.close_process()

    def close_process(self) -> None:
        """Stop the server this viewer started (a server it only connected to keeps running)."""
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.process = None

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def check_zmq_url(zmq_url: str) -> None:
    """Only a meshcat server on this machine: tcp on a loopback address, or an ipc socket file."""
    match = _LOOPBACK_TCP.match(zmq_url)
    if match and 0 < int(match.group(2)) < 65536:
        return
    if zmq_url.startswith("ipc://") and len(zmq_url) > len("ipc://"):
        return
    raise PlaybackError(
        f"--meshcat-url: {zmq_url!r} is not the ZeroMQ address of a meshcat server on this machine "
        "(tcp://127.0.0.1:PORT, tcp://localhost:PORT or ipc://PATH)"
    )


def _connect(zmq_url: str) -> Any:
    import zmq

    socket = zmq.Context.instance().socket(zmq.REQ)
    socket.setsockopt(zmq.RCVTIMEO, int(REPLY_TIMEOUT_S * 1000))
    socket.setsockopt(zmq.SNDTIMEO, int(REPLY_TIMEOUT_S * 1000))
    socket.connect(zmq_url)
    return socket


def _start_server() -> tuple[subprocess.Popen, str, str]:
    process = subprocess.Popen(
        [sys.executable, "-u", "-m", "bt_vla.playback.server"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        stdin=subprocess.DEVNULL,
        start_new_session=True,  # a Ctrl-C in the terminal reaches bt-vla, which stops the server itself
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert process.stdout is not None
    fd = process.stdout.fileno()
    found: dict[str, str] = {}
    pending = b""
    deadline = time.monotonic() + START_TIMEOUT_S
    while len(found) < 2:
        left = deadline - time.monotonic()
        chunk = os.read(fd, 4096) if left > 0 and select.select([fd], [], [], left)[0] else b""
        if not chunk:  # timed out, or the child exited before printing its addresses
            process.kill()
            process.wait()
            raise PlaybackError(f"the meshcat server did not start (no address printed within {START_TIMEOUT_S:.0f} s)")
        pending += chunk
        *lines, pending = pending.split(b"\n")
        for line in lines:
            key, _, value = line.decode("utf-8", "replace").strip().partition("=")
            if key in ("zmq_url", "web_url"):
                found[key] = value
    return process, found["zmq_url"], found["web_url"]


def loopback_bridge() -> Any:
    """meshcat's ZMQ-WebSocket bridge with its web server bound to 127.0.0.1."""
    import tornado.web
    from meshcat.servers import zmqserver

    class LoopbackApplication(tornado.web.Application):
        def listen(self, port: int, address: str = "", **kwargs: Any) -> Any:
            return super().listen(port, address=LOOPBACK, **kwargs)

    class LoopbackBridge(zmqserver.ZMQWebSocketBridge):
        def make_app(self) -> tornado.web.Application:
            return LoopbackApplication(
                [
                    (
                        r"/static/(.*)",
                        zmqserver.StaticFileHandlerNoCache,
                        {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML},
                    ),
                    (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
                ]
            )

    return LoopbackBridge(host=LOOPBACK)


def main() -> None:
    import tornado.ioloop

    parent = os.getppid()
    bridge = loopback_bridge()
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)

    def stop_if_orphaned() -> None:  # bt-vla was killed without stopping us: do not linger
        if os.getppid() != parent:
            bridge.ioloop.stop()

    tornado.ioloop.PeriodicCallback(stop_if_orphaned, 1000).start()
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()


if __name__ == "__main__":
    main()
