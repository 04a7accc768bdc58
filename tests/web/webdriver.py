"""A small W3C WebDriver client (https://www.w3.org/TR/webdriver2/) on the Python 3 standard
library: enough to drive chromium through chromedriver from a test. No selenium, no pip."""

import base64
import errno
import json
import os
import random
import signal
import socket
import subprocess
import time
import urllib.error
import urllib.request

# the key of a web element reference in the W3C protocol (WebDriver §12.1)
ELEMENT_KEY = "element-6066-11e4-a52e-4f735466cecf"

# the switches that keep a headless chromium from reaching the network on its own
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--no-default-browser-check",
]


class WebDriverError(RuntimeError):
    """An error answer of the driver: its W3C error code and message."""

    def __init__(self, status, error, message):
        super().__init__(f"HTTP {status} {error}: {message}")
        self.error = error


def free_port():
    """A TCP port that nothing holds right now on 127.0.0.1 nor on ::1 (chromedriver binds
    both), drawn below the kernel's ephemeral range, which the parallel tests' port-0 servers
    and every client connection draw from."""
    with open("/proc/sys/net/ipv4/ip_local_port_range") as f:
        low = int(f.read().split()[0])
    while True:
        port = random.randrange(10000, max(low, 20000))
        try:
            with socket.socket() as s:
                s.bind(("127.0.0.1", port))
            if socket.has_ipv6:
                try:
                    with socket.socket(socket.AF_INET6) as s:
                        s.bind(("::1", port))
                except OSError as e:
                    if e.errno == errno.EADDRINUSE:
                        continue
            return port
        except OSError:
            continue


def request(method, url, body=None, timeout=60):
    """One HTTP request with a JSON body; the parsed JSON answer (or raises)."""
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, method=method,
                                 headers={"Content-Type": "application/json; charset=utf-8"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as res:
            return json.loads(res.read() or b"null")
    except urllib.error.HTTPError as e:
        text = e.read()
        try:
            value = json.loads(text)["value"]
            raise WebDriverError(e.code, value.get("error"), value.get("message", "")) from None
        except (ValueError, KeyError, TypeError):
            raise WebDriverError(e.code, "unknown error", text[:500]) from None


class ChromeDriver:
    """A chromedriver process on a free port of 127.0.0.1, in a process group of its own so that
    stop() ends it and every browser it started, whatever state they are in."""

    def __init__(self, binary, log_path):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self._log = open(log_path, "wb")
        self.process = subprocess.Popen(
            [binary, f"--port={self.port}", "--allowed-ips=127.0.0.1"],
            stdout=self._log, stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + 20
        while True:
            if self.process.poll() is not None:
                raise RuntimeError(f"chromedriver exited with status {self.process.returncode}")
            try:
                if request("GET", self.url + "/status", timeout=2)["value"]["ready"]:
                    return
            except (OSError, WebDriverError, KeyError, TypeError):
                pass
            if time.monotonic() > deadline:
                self.stop()
                raise RuntimeError("chromedriver did not become ready within 20 s")
            time.sleep(0.1)

    def stop(self):
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGTERM)
                self.process.wait(timeout=10)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                pass
        # chromium's own processes stay in the group even when the driver has gone
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        if self.process.poll() is None:
            self.process.wait(timeout=10)
        self._log.close()


class Session:
    """A browser session: new_session on construction, quit() to end it."""

    def __init__(self, driver_url, chromium, user_data_dir, width=1280, height=3000):
        self.driver_url = driver_url
        capabilities = {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium,
                "args": CHROMIUM_ARGS + [f"--user-data-dir={user_data_dir}",
                                         f"--window-size={width},{height}"],
            },
        }
        answer = request("POST", driver_url + "/session",
                         {"capabilities": {"alwaysMatch": capabilities}})
        self.id = answer["value"]["sessionId"]
        self.base = f"{driver_url}/session/{self.id}"

    def command(self, method, path, body=None):
        return request(method, self.base + path, body)["value"]

    def quit(self):
        try:
            request("DELETE", self.base, timeout=20)
        except (OSError, WebDriverError):
            pass

    # ---- navigation, elements, scripts

    def get(self, url):
        self.command("POST", "/url", {"url": url})

    def find(self, css):
        """The element id of the first element matching css (raises when there is none)."""
        return self.command("POST", "/element", {"using": "css selector", "value": css})[ELEMENT_KEY]

    def click(self, css):
        self.command("POST", f"/element/{self.find(css)}/click", {})

    def type(self, css, text, clear=True):
        element = self.find(css)
        if clear:
            self.command("POST", f"/element/{element}/clear", {})
        self.command("POST", f"/element/{element}/value", {"text": text})

    def text(self, css):
        return self.command("GET", f"/element/{self.find(css)}/text")

    def execute(self, script, *args):
        """Runs script (a function body; arguments in `arguments`) and returns its value."""
        return self.command("POST", "/execute/sync", {"script": script, "args": list(args)})

    def wait_for(self, script, timeout, what, *args):
        """Polls script until it returns a truthy value, which is returned; raises after timeout s."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.execute(script, *args)
            if value:
                return value
            if time.monotonic() > deadline:
                raise TimeoutError(f"{what}: not within {timeout} s")
            time.sleep(0.1)

    def screenshot(self, path):
        """Saves a PNG of the viewport."""
        png = base64.b64decode(self.command("GET", "/screenshot"))
        with open(path, "wb") as f:
            f.write(png)
        return len(png)
