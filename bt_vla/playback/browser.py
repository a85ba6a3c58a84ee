"""Pictures of a playback from a headless Chromium: ``bt-vla play --screenshot`` and the browser tests.

Playwright drives the system's Chromium (Debian's ``chromium`` package; ``BT_VLA_CHROMIUM`` names another
binary); playwright never downloads a browser here. Both are optional: ``pip install 'bt-vla[browser]'``
and ``apt install chromium``. Every request a page makes other than to the file itself and ``data:`` URLs
is refused and counted, so a test can prove the export needs no network. WebGL runs on SwiftShader, the
software renderer, so no GPU or display is needed.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bt_vla.errors import PlaybackError

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
# quiet, sandbox-free (we run as root in CI) and without the background calls a closed network refuses
CHROMIUM_ARGS = (
    "--no-sandbox",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-quic",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
)
READY_TIMEOUT_MS = 60_000


def find_chromium() -> str | None:
    configured = os.environ.get("BT_VLA_CHROMIUM")
    if configured:
        return configured if Path(configured).is_file() else None
    return next((path for name in CHROMIUM_NAMES if (path := shutil.which(name))), None)


@dataclass
class Session:
    browser: Any
    blocked: list[str] = field(default_factory=list)  # URLs pages tried to fetch from the network
    errors: list[str] = field(default_factory=list)  # uncaught script errors of its pages

    def open(self, url: str, width: int = 1280, height: int = 800, allow_loopback: bool = False) -> Any:
        """A page at ``url`` with every request refused but the file's own (and, with ``allow_loopback``,
        127.0.0.1's, for the live viewer); refused URLs are kept in ``blocked``."""
        page = self.browser.new_page(viewport={"width": width, "height": height})
        page.on("pageerror", lambda exc: self.errors.append(str(exc)))

        def route(r: Any) -> None:
            target = r.request.url
            if target.startswith(("file:", "data:", "about:", "blob:")) or (allow_loopback and _is_loopback(target)):
                r.continue_()
            else:
                self.blocked.append(target)
                r.abort()

        page.route("**/*", route)
        page.goto(url)
        return page

    def wait_ready(self, page: Any) -> None:
        """Until the playback page has drawn its scene (``window.btReady``)."""
        page.wait_for_function("window.btReady === true", timeout=READY_TIMEOUT_MS)
        if self.errors:
            raise PlaybackError(f"the playback page failed: {self.errors[0]}")


def _is_loopback(url: str) -> bool:
    from urllib.parse import urlparse

    return urlparse(url).hostname in ("127.0.0.1", "localhost")


@contextlib.contextmanager
def chromium() -> Iterator[Session]:
    """A headless Chromium session; PlaybackError says what to install if it cannot start."""
    try:
        from playwright.sync_api import Error, sync_playwright
    except ImportError as exc:
        raise PlaybackError("screenshots need playwright: pip install 'bt-vla[browser]'") from exc
    executable = find_chromium()
    if executable is None:
        raise PlaybackError("screenshots need Chromium: apt install chromium (or set BT_VLA_CHROMIUM to a binary)")
    with sync_playwright() as p:
        try:
            browser = p.chromium.launch(executable_path=executable, args=list(CHROMIUM_ARGS), headless=True)
        except Error as exc:
            raise PlaybackError(f"{executable}: Chromium did not start: {str(exc).splitlines()[0]}") from exc
        try:
            yield Session(browser)
        finally:
            browser.close()


def screenshot(html: Path, out: Path, at_s: float | None = None, width: int = 1280, height: int = 800) -> float:
    """Save ``html``'s scene at ``at_s`` seconds (default: half way) as PNG; returns the time shown."""
    from playwright.sync_api import Error

    if at_s is not None and not math.isfinite(at_s):
        raise PlaybackError(f"--at: must be a number of seconds, got {at_s}")
    try:
        with chromium() as session:
            page = session.open(html.resolve().as_uri(), width, height)
            session.wait_ready(page)
            duration = float(page.evaluate("btPlayback.duration"))
            t = duration / 2.0 if at_s is None else min(max(at_s, 0.0), duration)
            page.evaluate("t => btPlayback.seek(t)", t)
            page.wait_for_timeout(100)
            png = page.screenshot()
    except Error as exc:
        raise PlaybackError(f"the screenshot failed in Chromium: {str(exc).splitlines()[0]}") from exc
    try:
        out.write_bytes(png)
    except OSError as exc:
        raise PlaybackError(f"{out}: cannot write the screenshot: {exc.strerror or exc}") from exc
    return t
