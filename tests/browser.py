"""Headless Chromium for the tests, driven through the DevTools protocol over a pipe.

Chromium started with ``--remote-debugging-pipe`` reads protocol messages (JSON, each ended
by a NUL byte) on its file descriptor 3 and writes its answers and events on descriptor 4: no
port, no websocket, no dependency. WebGL runs on SwiftShader, the CPU renderer shipped with
Chromium (``--use-angle=swiftshader``), as there is no GPU::

    with Chromium() as browser:
        page = browser.open(Path("view3d.html").resolve().as_uri(),
                            ready="window.view3dReady && window.view3dReady.then(() => true)")
        assert page.errors == [] and page.evaluate("document.querySelectorAll('canvas').length") > 0
        png = page.screenshot()

:func:`find_chromium` finds the executable (``PCGAU_CHROMIUM``, else ``chromium`` on the
PATH, as Debian's package installs it).
"""

import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import time

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    # without these, the closed network of a sandbox makes Chromium's own requests fail
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    # WebGL without a GPU: ANGLE on SwiftShader, asked for (Chromium 156 still falls back to it
    # by itself, a fallback that Chromium deprecates)
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--hide-scrollbars",
    "--mute-audio",
    "--remote-debugging-pipe",
]


def find_chromium():
    """The Chromium executable, or None."""
    exe = os.environ.get("PCGAU_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    return exe if exe and os.access(exe, os.X_OK) else None


class BrowserError(RuntimeError):
    pass


class Page:
    """One tab: its console errors, uncaught exceptions and error log entries are collected in
    :attr:`errors`, the URLs it requested in :attr:`requests`."""

    def __init__(self, browser, session):
        self.browser, self.session = browser, session
        self.errors, self.requests = [], []

    def send(self, method, params=None, timeout=60):
        return self.browser.send(method, params, self.session, timeout)

    def evaluate(self, expression, timeout=60, frame=None):
        """The value of a JavaScript expression (a promise is awaited); with ``frame``, in the
        page's child frame of that index (an iframe), in an isolated world: its DOM, not its
        scripts' variables."""
        params = {"expression": expression, "returnByValue": True, "awaitPromise": True}
        if frame is not None:
            frames = self.send("Page.getFrameTree")["frameTree"].get("childFrames", [])
            if len(frames) <= frame:
                raise BrowserError(f"the page has {len(frames)} child frames, not {frame + 1}")
            params["contextId"] = self.send("Page.createIsolatedWorld", {"frameId": frames[frame]["frame"]["id"]})[
                "executionContextId"
            ]
        r = self.send("Runtime.evaluate", params, timeout=timeout)
        if "exceptionDetails" in r:
            raise BrowserError(f"{expression[:80]!r} threw: {_exception_text(r['exceptionDetails'])}")
        return r["result"].get("value")

    def wait_for(self, expression, timeout=60, interval=0.25, frame=None):
        """Poll ``expression`` (in ``frame``, see :meth:`evaluate`) until it is truthy; return its
        value. In a frame, an error counts as not yet (the frame may be loading: no such frame
        yet, or its document replaced while the expression ran)."""
        end = time.monotonic() + timeout
        while True:
            try:
                value, error = self.evaluate(expression, timeout=timeout, frame=frame), None
            except BrowserError as exc:
                if frame is None:
                    raise
                value, error = None, exc
            if value or time.monotonic() > end:
                if not value:
                    raise BrowserError(
                        f"timed out after {timeout} s waiting for {expression[:80]!r}"
                        + (f" (last: {error})" if error else "")
                    )
                return value
            time.sleep(interval)

    def frame_urls(self):
        """The URLs of the page's child frames (iframes)."""
        return [f["frame"]["url"] for f in self.send("Page.getFrameTree")["frameTree"].get("childFrames", [])]

    def screenshot(self, full_page=False):
        """The viewport (or the whole page) as PNG bytes."""
        params = {"format": "png"}
        if full_page:
            w, h = self.evaluate("[document.documentElement.scrollWidth, document.documentElement.scrollHeight]")
            params.update(captureBeyondViewport=True, clip={"x": 0, "y": 0, "width": w, "height": h, "scale": 1})
        return base64.b64decode(self.send("Page.captureScreenshot", params)["data"])

    def close(self):
        self.browser.send("Target.closeTarget", {"targetId": self.target})
        self.browser._pages.pop(self.session, None)


def _exception_text(details):
    exc = details.get("exception") or {}
    return exc.get("description") or details.get("text", "?")


def _error_of(event):
    """The text of a console error, uncaught exception or error log entry, or None."""
    method, p = event.get("method"), event.get("params", {})
    if method == "Runtime.exceptionThrown":
        return "exception: " + _exception_text(p["exceptionDetails"])
    if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
        return "console.error: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
    if method == "Log.entryAdded" and p["entry"].get("level") == "error":
        e = p["entry"]
        return f"log ({e.get('source')}): {e.get('text')} {e.get('url', '')}".rstrip()
    return None


class Chromium:
    """A headless Chromium process (a context manager); ``open`` gives a :class:`Page`."""

    def __init__(self, executable=None, width=1400, height=1000):
        self.executable = executable or find_chromium()
        if self.executable is None:
            raise BrowserError("chromium not found (install Debian's chromium package, or set PCGAU_CHROMIUM)")
        self.width, self.height = width, height
        self.profile = tempfile.mkdtemp(prefix="pcgau-chromium-")
        to_chrome, self._w = os.pipe()  # Chromium reads its descriptor 3
        self._r, from_chrome = os.pipe()  # and writes its descriptor 4

        def descriptors():  # in the child: dup first, so that neither target is one of the pipe's ends
            a, b = os.dup(to_chrome), os.dup(from_chrome)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.stderr = open(os.path.join(self.profile, "stderr.txt"), "w")
        self.proc = subprocess.Popen(
            [
                self.executable,
                *FLAGS,
                f"--user-data-dir={self.profile}",
                f"--window-size={width},{height}",
                "about:blank",
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=self.stderr,
            close_fds=False,
            preexec_fn=descriptors,
        )
        os.close(to_chrome)
        os.close(from_chrome)
        self._buf, self._id, self._pages = b"", 0, {}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self.proc.poll() is None:
            try:
                self.send("Browser.close", timeout=10)
                self.proc.wait(timeout=10)
            except Exception:
                self.proc.kill()
                self.proc.wait()
        for fd in (self._w, self._r):
            try:
                os.close(fd)
            except OSError:
                pass
        self.stderr.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    # ----- the protocol ----------------------------------------------------------------------
    def send(self, method, params=None, session=None, timeout=60):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        end = time.monotonic() + timeout
        while True:
            m = self._receive(end - time.monotonic(), method)
            if m.get("id") == self._id:
                if "error" in m:
                    raise BrowserError(f"{method}: {m['error'].get('message')}")
                return m.get("result", {})
            page = self._pages.get(m.get("sessionId"))
            if page is not None:
                error = _error_of(m)
                if error:
                    page.errors.append(error)
                if m.get("method") == "Network.requestWillBeSent":
                    page.requests.append(m["params"]["request"]["url"])

    def _receive(self, timeout, method):
        while b"\0" not in self._buf:
            if timeout <= 0 or not select.select([self._r], [], [], timeout)[0]:
                raise BrowserError(f"no answer from chromium to {method} in time")
            chunk = os.read(self._r, 1 << 20)
            if not chunk:
                raise BrowserError(f"chromium exited ({self.proc.poll()}) during {method}")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def open(self, url, ready=None, timeout=90):
        """A new tab showing ``url``, once it has loaded and, if given, the JavaScript
        expression ``ready`` is truthy (a promise: resolved); then two animation frames more."""
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        page = self._pages[session] = Page(self, session)
        page.target = target
        for domain in ("Runtime", "Log", "Page", "Network"):
            page.send(domain + ".enable")
        page.send(
            "Emulation.setDeviceMetricsOverride",
            {"width": self.width, "height": self.height, "deviceScaleFactor": 1, "mobile": False},
        )
        page.send("Page.navigate", {"url": url})
        page.wait_for("document.readyState === 'complete'", timeout=timeout)
        if ready:
            page.wait_for(ready, timeout=timeout)
        page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))")
        return page
