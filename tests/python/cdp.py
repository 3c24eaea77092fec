"""A headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe), for
tests/python/test_report.py: no network (an unreachable proxy on the loopback, every host name
unresolvable, and the page's network emulated offline), every request, console message, log entry
and uncaught exception of a page recorded, real mouse events, screenshots.

  with Browser(find_chromium()) as b:
      page = b.open("file:///tmp/report.html")
      page.evaluate("document.title")
      page.mouse_move(100, 200)
      page.screenshot("/tmp/report.png")
      page.problems()   # console errors, exceptions, error log entries, requests other than the page
"""

import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time


def find_chromium():
    """The Chromium executable: $REINIT_CHROMIUM, else chromium (Debian's package) or
    chromium-browser on PATH; None when there is none."""
    env = os.environ.get("REINIT_CHROMIUM")
    if env:
        return env if os.access(env, os.X_OK) else None
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


class ProtocolError(Exception):
    pass


class Browser:
    """One Chromium process; pages are its targets, each attached in its own session."""

    FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
             "--no-first-run", "--no-default-browser-check", "--disable-extensions", "--disable-sync",
             "--disable-background-networking", "--disable-component-update", "--disable-default-apps",
             "--disable-features=Translate,MediaRouter,OptimizationHints", "--metrics-recording-only",
             "--mute-audio", "--hide-scrollbars",
             # no network: every connection goes to a proxy on the loopback that is not there, and
             # no host name resolves
             "--proxy-server=127.0.0.1:9", "--proxy-bypass-list=<-loopback>",
             "--host-resolver-rules=MAP * ~NOTFOUND"]

    def __init__(self, executable, width=1400, height=1000, timeout=60.0):
        self.timeout = timeout
        self.profile = tempfile.mkdtemp(prefix="reinit_chromium_")
        self.log = open(os.path.join(self.profile, "chromium.log"), "w+b")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()

        def fds():  # the browser reads commands on fd 3 and writes replies on fd 4
            a = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [executable] + self.FLAGS + ["--user-data-dir=" + self.profile, "--window-size=%d,%d" % (width, height),
                                         "about:blank"],
            stdin=subprocess.DEVNULL, stdout=self.log, stderr=self.log, preexec_fn=fds, pass_fds=(3, 4))
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buf = b""
        self._next = 0
        self.events = []
        self.call("Browser.getVersion")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self.proc.poll() is None:
            try:
                self.send("Browser.close")
                self.proc.wait(timeout=10)
            except (ProtocolError, OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        for fd in (self._to_browser, self._from_browser):
            try:
                os.close(fd)
            except OSError:
                pass
        self.log.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    def stderr_tail(self, n=2000):
        try:
            with open(self.log.name, "rb") as f:
                return f.read()[-n:].decode("utf-8", "replace")
        except OSError:
            return ""

    def send(self, method, params=None, session=None):
        self._next += 1
        msg = {"id": self._next, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        try:
            os.write(self._to_browser, json.dumps(msg).encode() + b"\0")
        except OSError as e:
            raise ProtocolError("chromium is gone (%s): %s" % (e, self.stderr_tail()))
        return self._next

    def _read(self, deadline):
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ProtocolError("no answer from chromium in %.0f s" % self.timeout)
            ready, _, _ = select.select([self._from_browser], [], [], left)
            if ready:
                chunk = os.read(self._from_browser, 1 << 20)
                if not chunk:
                    raise ProtocolError("chromium closed the pipe (exit %s): %s" % (self.proc.poll(), self.stderr_tail()))
                self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method, params=None, session=None):
        """Send a command and wait for its result (events that come first are kept)."""
        mid = self.send(method, params, session)
        deadline = time.monotonic() + self.timeout
        while True:
            msg = self._read(deadline)
            if msg.get("id") == mid:
                if "error" in msg:
                    raise ProtocolError("%s: %s" % (method, msg["error"]))
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def wait_event(self, method, session, timeout=None):
        """The first event `method` of the session not waited for before (kept events first)."""
        deadline = time.monotonic() + (timeout or self.timeout)
        for e in self.events:
            if e["method"] == method and e.get("sessionId") == session and not e.get("_used"):
                e["_used"] = True
                return e
        while True:
            msg = self._read(deadline)
            if "method" in msg:
                self.events.append(msg)
                if msg["method"] == method and msg.get("sessionId") == session:
                    msg["_used"] = True
                    return msg

    def open(self, url, settle=0.2):
        """A new page at url, loaded (its load event fired) with the network offline."""
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        page = Page(self, target, session, url)
        for m in ("Runtime.enable", "Log.enable", "Page.enable", "Network.enable"):
            self.call(m, session=session)
        self.call("Network.emulateNetworkConditions", {"offline": True, "latency": 0, "downloadThroughput": -1,
                                                       "uploadThroughput": -1}, session=session)
        self.call("Page.navigate", {"url": url}, session=session)
        self.wait_event("Page.loadEventFired", session)
        time.sleep(settle)
        self.call("Runtime.evaluate", {"expression": "1"}, session=session)  # collect what came meanwhile
        return page


class Page:
    def __init__(self, browser, target, session, url):
        self.browser, self.target, self.session, self.url = browser, target, session, url

    def events(self, method=None):
        return [e for e in self.browser.events if e.get("sessionId") == self.session
                and (method is None or e["method"] == method)]

    def evaluate(self, expression):
        """The value of a JavaScript expression in the page (promises awaited); ProtocolError on
        an exception."""
        r = self.browser.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                   "awaitPromise": True}, session=self.session)
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise ProtocolError("evaluate: %s" % (d.get("exception", {}).get("description") or d.get("text")))
        return r["result"].get("value")

    def mouse_move(self, x, y):
        self.browser.call("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x, "y": y}, session=self.session)

    def click(self, x, y):
        for t in ("mousePressed", "mouseReleased"):
            self.browser.call("Input.dispatchMouseEvent", {"type": t, "x": x, "y": y, "button": "left",
                                                           "clickCount": 1}, session=self.session)

    def screenshot(self, path, max_height=8000):
        """A PNG of the whole page (up to max_height CSS pixels) at path."""
        m = self.browser.call("Page.getLayoutMetrics", session=self.session)
        size = m.get("cssContentSize") or m["contentSize"]
        clip = {"x": 0, "y": 0, "width": size["width"], "height": min(size["height"], max_height), "scale": 1}
        r = self.browser.call("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True, "clip": clip},
                              session=self.session)
        with open(path, "wb") as f:
            f.write(base64.b64decode(r["data"]))
        return path

    def problems(self):
        """What went wrong while the page was open: console errors and warnings, uncaught
        exceptions, error log entries (a blocked or failed load, a CSP violation) and every request
        for anything but the page itself (data: URLs aside)."""
        out = []
        for e in self.events("Runtime.consoleAPICalled"):
            p = e["params"]
            if p["type"] in ("error", "assert", "warning"):
                out.append("console.%s: %s" % (p["type"], " ".join(str(a.get("value", a.get("description", "")))
                                                                  for a in p.get("args", []))))
        for e in self.events("Runtime.exceptionThrown"):
            d = e["params"]["exceptionDetails"]
            out.append("exception: %s" % (d.get("exception", {}).get("description") or d.get("text")))
        for e in self.events("Log.entryAdded"):
            entry = e["params"]["entry"]
            if entry["level"] in ("error", "warning"):
                out.append("log %s (%s): %s %s" % (entry["level"], entry.get("source"), entry.get("text"),
                                                   entry.get("url", "")))
        for e in self.events("Network.requestWillBeSent"):
            url = e["params"]["request"]["url"]
            if url != self.url and not url.startswith("data:"):
                out.append("request: %s" % url)
        return out

    def close(self):
        self.browser.call("Target.closeTarget", {"targetId": self.target})
