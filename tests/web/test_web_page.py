#!/usr/bin/env python3
"""End-to-end test of the page sloshd serves at GET /, in a real headless chromium.

Starts sloshd on 127.0.0.1 (an ephemeral port, a fresh data directory) and chromedriver, then,
as a user would: uploads the El Centro record through the page's file input, submits a short
coarse SPH job from the form, waits for the result, and checks that
  - the record's metadata and trace are shown (PGA equal to the API's),
  - the elevation chart and the particle animation are drawn (canvas pixels read back),
  - the peaks and the freeboard check shown equal those of GET /v1/jobs/{id}/result,
  - the animation scrubs, plays and recolours, and the download links give the files;
then restarts sloshd with a bearer token and checks that the page asks for it and, once it is
pasted, shows the stored record and the finished job again. Saves screenshots into the artifact
directory and prints their paths. Everything started is stopped, also on failure.

  test_web_page.py --sloshd PATH --shared DIR --artifacts DIR [--chromium P] [--chromedriver P]

Exit 0 passed, 1 failed, 77 skipped (no El Centro record, no chromium or chromedriver).
"""

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import webdriver  # noqa: E402

SKIP = 77
END = 2.0           # s of the record the job simulates
PARTICLES_X = 24    # particles across the tank: 24 x 6, a second or two of work
TOKEN = "web-page-test-token"


class Failure(AssertionError):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


# ---- sloshd


class Sloshd:
    """sloshd on 127.0.0.1 with --port 0; url from its first stdout line; stop() is SIGTERM."""

    def __init__(self, binary, data_dir, log_path, token=None):
        env = {k: v for k, v in os.environ.items() if not k.startswith("SLOSH_")}
        if token:
            env["SLOSH_TOKEN"] = token
        self._log = open(log_path, "ab")
        self.process = subprocess.Popen(
            [binary, "--host", "127.0.0.1", "--port", "0", "--data-dir", data_dir,
             "--workers", "1"],
            stdout=subprocess.PIPE, stderr=self._log, env=env)
        line = self.process.stdout.readline().decode()
        m = re.fullmatch(r"sloshd: listening on (http://127\.0\.0\.1:\d+)\n", line)
        if not m:
            self.stop()
            raise Failure(f"sloshd did not start: {line!r}")
        self.url = m.group(1)
        self.token = token

    def api(self, path, raw=False):
        req = urllib.request.Request(self.url + path)
        if self.token:
            req.add_header("Authorization", "Bearer " + self.token)
        with urllib.request.urlopen(req, timeout=30) as res:
            body = res.read()
        return body if raw else json.loads(body)

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.process.stdout.close()
        self._log.close()
        return self.process.returncode


# ---- what the page shows

# counts the pixels of a canvas that differ from its first (background) pixel and returns
# {width, height, drawn, colours} (colours: distinct colours among the drawn pixels, at most 512)
CANVAS_STATS = """
const c = document.getElementById(arguments[0]);
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let drawn = 0; const colours = new Set();
for (let i = 0; i < d.length; i += 4) {
  if (d[i + 3] === 0) continue;
  if (d[i] > 250 && d[i + 1] > 250 && d[i + 2] > 250) continue;
  ++drawn;
  if (colours.size < 512) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
}
return {width: c.width, height: c.height, drawn: drawn, colours: colours.size};
"""

# a digest of a canvas's pixels, to see that it changed
CANVAS_DIGEST = """
const c = document.getElementById(arguments[0]);
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let h = 2166136261;
for (let i = 0; i < d.length; i += 7) { h ^= d[i]; h = Math.imul(h, 16777619) >>> 0; }
return h;
"""

# the text of every element with a data-<key> attribute, by its value
DATA_TEXTS = """
const out = {};
for (const e of document.querySelectorAll('[data-' + arguments[0] + ']'))
  out[e.dataset[arguments[0]]] = e.textContent;
return out;
"""


def number(text):
    m = re.search(r"[-+]?\d+(\.\d+)?", text.replace("\u2212", "-"))
    check(m, f"no number in {text!r}")
    return float(m.group(0))


def check_close(shown_text, expected, tolerance, what):
    shown = number(shown_text)
    check(abs(shown - expected) <= tolerance,
          f"{what}: the page shows {shown_text!r}, the API says {expected!r}")


def check_canvas(session, canvas, min_share, min_colours, what):
    stats = session.execute(CANVAS_STATS, canvas)
    share = stats["drawn"] / max(1, stats["width"] * stats["height"])
    print(f"{what}: {stats['width']} x {stats['height']} px, {100 * share:.1f} % drawn, "
          f"{stats['colours']} colours")
    check(share >= min_share, f"{what} is blank ({100 * share:.2f} % of the pixels drawn)")
    check(stats["colours"] >= min_colours,
          f"{what} has {stats['colours']} colours, expected at least {min_colours}")


# ---- the test


def run(args, tmp, started):
    # chromedriver takes only canonical paths for a file input (no "..")
    elcentro = os.path.realpath(os.path.join(args.shared, "data", "ground_motions", "I-ELC180.AT2"))
    data_dir = os.path.join(tmp, "data")
    log = os.path.join(tmp, "sloshd.log")
    os.makedirs(args.artifacts, exist_ok=True)

    server = Sloshd(args.sloshd, data_dir, log)
    started.append(server)
    driver = webdriver.ChromeDriver(args.chromedriver, os.path.join(tmp, "chromedriver.log"))
    started.append(driver)
    session = webdriver.Session(driver.url, args.chromium, os.path.join(tmp, "profile"))
    started.append(session)

    # the page loads and its script talks to the server
    session.get(server.url + "/")
    session.wait_for("return document.getElementById('server-info').textContent", 15,
                     "the page shows the server's version")
    check(session.execute("return typeof window.slosh") == "object", "app.js did not run")

    # upload the record through the file input
    session.type("#record-file", elcentro, clear=False)
    session.click("#upload")
    pga_text = session.wait_for(
        "const e = document.querySelector('[data-meta=PGA]'); return e && e.textContent", 20,
        "the uploaded record's metadata")
    records = server.api("/v1/records")["records"]
    check(len(records) == 1 and records[0]["name"] == "I-ELC180.AT2", f"stored: {records}")
    record = records[0]
    check_close(pga_text, record["pga_g"], 0.00005, "PGA (g)")
    duration_text = session.execute("return document.querySelector('[data-meta=duration]').textContent")
    check_close(duration_text, record["duration"], 0.005, "duration (s)")
    session.wait_for(
        "const c = document.getElementById('record-chart');"
        "const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
        "for (let i = 3; i < d.length; i += 4) if (d[i] && d[i - 1] < 128) return true;"
        "return false;", 10, "the record's trace")
    check_canvas(session, "record-chart", 0.003, 2, "record trace")

    # picking a preset sets its resolution; the job then runs the paper preset, coarsely
    pick_preset = ("const s = document.getElementById('preset'); s.value = arguments[0];"
                   "s.dispatchEvent(new Event('change'));")
    session.execute(pick_preset, "fast")
    across = session.execute("return document.getElementById('particles-x').value")
    check(across == "30", f"the fast preset set {across!r} particles across, not 30")
    session.execute(pick_preset, "paper")

    # the form: the default tank, a coarse resolution, the first END seconds
    session.type("#particles-x", str(PARTICLES_X))
    session.type("#end", str(END))
    note = session.execute("return document.getElementById('frame-note').textContent")
    check("snapshots" in note, f"no frame interval note: {note!r}")
    session.click("#submit")

    # progress, then the result
    seen = set()
    running_lines = set()
    deadline = time.monotonic() + 45
    while True:
        status = session.execute("return document.getElementById('status-badge').textContent")
        progress = session.execute("return document.getElementById('progress-text').textContent")
        if status:
            seen.add(status)
        if status == "running":
            running_lines.add(progress)
        if status in ("succeeded", "failed", "diverged", "cancelled"):
            break
        check(time.monotonic() < deadline, f"the job did not finish within 45 s ({status})")
        time.sleep(0.1)
    print(f"statuses seen: {sorted(seen)}; last progress line: {progress!r}")
    check(status == "succeeded", f"the job ended {status}: " +
          session.execute("return document.getElementById('job-reason').textContent"))
    check(re.search(r"100\.0 %", progress), f"progress at the end: {progress!r}")
    # a 1-2 s run is polled several times while it runs, each time with its ETA
    check("running" in seen, f"the page never showed the job running: {sorted(seen)}")
    check(any(re.search(r"\d+(\.\d+)? % .*ETA \d", line) for line in running_lines),
          f"no progress with an ETA while running: {sorted(running_lines)}")
    session.wait_for("return window.slosh.state.frames !== null", 20, "the animation frames")
    job_id = session.execute("return window.slosh.state.job.id")
    check(re.fullmatch(r"[0-9a-f]{32}", job_id or ""), f"job id {job_id!r}")

    # the job the page submitted
    job = server.api(f"/v1/jobs/{job_id}")
    eff = job["effective"]
    check(eff["numerics"]["particles_x"] == PARTICLES_X, f"particles_x {eff['numerics']}")
    check(eff["preset"] == "paper", f"preset {eff.get('preset')!r}")
    check(abs(eff["excitation"]["end"] - END) < 1e-12, f"end {eff['excitation']}")
    snapshot_times = eff["output"]["snapshots"]
    check(len(snapshot_times) >= 10, f"{len(snapshot_times)} snapshots requested")

    # the peaks shown are the API's
    result = server.api(f"/v1/jobs/{job_id}/result")
    shown = session.execute(DATA_TEXTS, "peak")
    print("peaks shown:", shown)
    probes = result["peaks"]["probes"]
    check(set(probes) == {"left", "centre", "right"}, f"probes {probes}")
    for name, p in probes.items():
        for key in ("max", "min"):
            check_close(shown[f"{name}.{key}"], 1000 * p[key], 0.05 + 1e-9, f"{name} {key} (mm)")
        for key in ("t_max", "t_min"):
            check_close(shown[f"{name}.{key}"], p[key], 0.005 + 1e-9, f"{name} {key} (s)")
    force = result["peaks"]["force"]
    check_close(shown["force.max_abs"], force["max_abs"], 0.05 + 1e-9, "max |force| (N/m)")
    check_close(shown["force.t"], force["t"], 0.005 + 1e-9, "time of max |force| (s)")
    # the design loads shown are the API's: the moments beside the base shear, the gauges
    for key in ("ebp", "ibp"):
        m = result["peaks"]["moment"][key]
        check_close(shown[f"moment.{key}.max_abs"], m["max_abs"], 0.005 + 1e-9, f"max |{key}| (N m/m)")
        check_close(shown[f"moment.{key}.t"], m["t"], 0.005 + 1e-9, f"time of max |{key}| (s)")
    gauges = result["peaks"]["pressure_probes"]
    check(set(gauges) == {"left_0.02", "left_0.06", "right_0.02"}, f"pressure gauges {gauges}")
    for name, p in gauges.items():
        check_close(shown[f"pressure_probes.{name}.max"], p["max"], 0.05 + 1e-9, f"{name} max (Pa)")

    # the verdict shown is the result's
    quality = session.execute(DATA_TEXTS, "quality")
    check(result["quality"]["verdict"] in quality["verdict"], f"verdict shown: {quality}")
    for c in result["quality"]["checks"]:
        check(c["name"] in quality and ("\u2713" if c["ok"] else "\u2717") in quality[c["name"]],
              f"check {c['name']} shown as {quality.get(c['name'])!r}")

    # the freeboard check shown is the result's code_check
    cc = result["effective"]["code_check"]
    checks = session.execute(DATA_TEXTS, "check")
    print("freeboard check shown:", checks)
    for key in ("freeboard", "sloshing_height_aci", "sloshing_height_first_mode"):
        check_close(checks[key], 1000 * cc[key], 0.05 + 1e-9, f"{key} (mm)")
    check(("OK" in checks["freeboard_ok"]) and
          (("NOT OK" not in checks["freeboard_ok"]) == bool(cc["freeboard_ok"])),
          f"verdict {checks['freeboard_ok']!r} for freeboard_ok = {cc['freeboard_ok']}")

    # the loads check shown is the result's code_check.loads
    loads = cc["loads"]
    shown_loads = session.execute(DATA_TEXTS, "loads")
    print("loads check shown:", shown_loads)
    check_close(shown_loads["base_shear"], loads["base_shear"], 0.05 + 1e-9, "ACI base shear (N/m)")
    check_close(shown_loads["moment_ibp"], loads["moment_ibp"], 0.005 + 1e-9, "ACI IBP moment (N m/m)")
    for name, g in loads["pressure_probes"].items():
        check_close(shown_loads[f"pressure.{name}"], g["hydrostatic"] + g["combined"], 0.5 + 1e-9,
                    f"ACI pressure at {name} (Pa)")

    # the chart and the animation are drawn
    check_canvas(session, "elevation-chart", 0.01, 3, "elevation chart")
    check_canvas(session, "pressure-chart", 0.01, 3, "wall pressure chart")
    check_canvas(session, "force-chart", 0.005, 2, "base shear chart")
    check_canvas(session, "moment-chart", 0.005, 3, "overturning moment chart")
    check_canvas(session, "particles", 0.02, 8, "particle animation")
    frames = server.api(f"/v1/jobs/{job_id}/frames?max_frames=400")
    page_frames = session.execute("return window.slosh.state.frames.count")
    check(page_frames == frames["count"] == len(snapshot_times),
          f"frames on the page {page_frames}, API {frames['count']}, snapshots {len(snapshot_times)}")

    # scrubbing, playing and recolouring change what is drawn
    first = session.execute(CANVAS_DIGEST, "particles")
    session.execute("const s = document.getElementById('scrub'); s.value = s.max;"
                    "s.dispatchEvent(new Event('input'));")
    label = session.execute("return document.getElementById('frame-time').textContent")
    check(f"frame {page_frames} / {page_frames}" in label, f"after scrubbing to the end: {label!r}")
    check_close(label, frames["frames"][-1]["t"], 0.0005 + 1e-9, "time of the last frame (s)")
    last = session.execute(CANVAS_DIGEST, "particles")
    check(last != first, "the last frame looks like the first")
    session.execute("document.getElementById('colour-by').value = 'speed';"
                    "document.getElementById('colour-by').dispatchEvent(new Event('change'));")
    check(session.execute(CANVAS_DIGEST, "particles") != last, "colouring by speed changed nothing")
    session.click("#play")
    session.wait_for("return window.slosh.state.frame > 2", 10, "the animation advancing")
    check(session.text("#play") == "Pause", "the play button does not offer to pause")
    session.click("#play")
    stopped_at = session.execute("return window.slosh.state.frame")
    time.sleep(0.3)
    check(session.execute("return window.slosh.state.frame") == stopped_at, "pause did not stop it")
    session.execute("const s = document.getElementById('scrub'); s.value = Math.round(s.max / 2);"
                    "s.dispatchEvent(new Event('input'));")

    # the download links give the files
    links = session.execute(
        "return ['download-h5', 'download-csv', 'download-json'].map("
        "id => document.getElementById(id).getAttribute('href'))")
    check(links == [f"/v1/jobs/{job_id}/result.h5", f"/v1/jobs/{job_id}/result.csv",
                    f"/v1/jobs/{job_id}/result"], f"links {links}")
    check(server.api(links[0], raw=True)[:8] == b"\x89HDF\r\n\x1a\n", "result.h5 is not HDF5")
    check(server.api(links[1], raw=True).startswith(b"t,left,centre,right,force"), "result.csv")

    message = session.execute("const m = document.getElementById('message');"
                              "return m.hidden ? '' : m.className + ': ' + m.textContent")
    check(not message.startswith("error"), f"the page shows an error: {message}")
    session.execute("window.scrollTo(0, 0)")
    screenshot = os.path.join(args.artifacts, "web_page.png")
    size = session.screenshot(screenshot)
    check(size > 10000, f"the screenshot has {size} bytes")
    print(f"screenshot: {screenshot}")

    # ---- an ensemble from the form: the statistics beside the peaks, the band in the chart
    check(session.execute("return document.getElementById('ensemble-peaks').hidden"),
          "the ensemble table shows for a run without an ensemble")
    session.type("#ensemble-members", "3")
    session.click("#submit")
    session.wait_for("const j = window.slosh.state.job; return j && j.id !== arguments[0] && "
                     "['succeeded', 'failed', 'diverged'].includes(j.status) && "
                     "window.slosh.state.result && window.slosh.state.result.ensemble", 90,
                     "the ensemble job's result", job_id)
    ens_id = session.execute("return window.slosh.state.job.id")
    ens = server.api(f"/v1/jobs/{ens_id}/result")
    check(ens["status"] == "succeeded", f"the ensemble job ended {ens['status']}")
    check(ens["ensemble"]["members"] == 3, f"members {ens['ensemble']['members']}")
    shown = session.execute(DATA_TEXTS, "ensemble")
    print("ensemble statistics shown:", shown)
    for name, st in ens["ensemble"]["peaks"]["probes"].items():
        for key in ("mean", "sd", "p84"):
            check_close(shown[f"{name}.max.{key}"], 1000 * st["max"][key], 0.05 + 1e-9,
                        f"ensemble {name} max {key} (mm)")
    force_st = ens["ensemble"]["peaks"]["force"]["max_abs"]
    check_close(shown["force.max_abs.mean"], force_st["mean"], 0.05 + 1e-9, "ensemble force mean")
    check(not session.execute("return document.getElementById('ensemble-note').hidden"),
          "no ensemble note")
    check_canvas(session, "elevation-chart", 0.01, 3, "elevation chart with the ensemble band")
    session.execute("window.scrollTo(0, document.getElementById('result-section').offsetTop)")
    screenshot = os.path.join(args.artifacts, "web_page_ensemble.png")
    session.screenshot(screenshot)
    print(f"screenshot: {screenshot}")
    session.type("#ensemble-members", "")

    # ---- with a bearer token: the page is served, the API calls wait for the token
    check(server.stop() == 0, "sloshd did not stop cleanly")
    server = Sloshd(args.sloshd, data_dir, log, token=TOKEN)
    started.append(server)
    session.execute("sessionStorage.clear()")
    session.get(server.url + "/")
    message = session.wait_for(
        "const m = document.getElementById('message'); return !m.hidden && m.textContent", 15,
        "the page asking for a token")
    check("401" in message and "token" in message, f"message without a token: {message!r}")
    check(session.execute("return document.getElementById('auth').open"), "token field not opened")
    session.type("#token", TOKEN)
    session.click("#token-use")
    session.wait_for("return document.getElementById('server-info').textContent", 15,
                     "the server's version with the token")
    session.wait_for("return document.getElementById('record-select').value === arguments[0]", 15,
                     "the stored record with the token", record["id"])
    session.execute("const s = document.getElementById('job-select'); s.value = arguments[0];"
                    "s.dispatchEvent(new Event('change'));", job_id)
    session.wait_for("return window.slosh.state.frames !== null", 20, "the frames with the token")
    shown = session.execute(DATA_TEXTS, "peak")
    for name, p in probes.items():
        check_close(shown[f"{name}.max"], 1000 * p["max"], 0.05 + 1e-9, f"{name} max with a token")
    check_canvas(session, "particles", 0.02, 8, "particle animation with a token")
    session.execute("window.scrollTo(0, 0)")
    screenshot = os.path.join(args.artifacts, "web_page_token.png")
    session.screenshot(screenshot)
    print(f"screenshot: {screenshot}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sloshd", required=True)
    parser.add_argument("--shared", required=True, help="the ../shared directory")
    parser.add_argument("--artifacts", required=True, help="where the screenshots go")
    parser.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    parser.add_argument("--chromedriver",
                        default=shutil.which("chromedriver") or "/usr/bin/chromedriver")
    args = parser.parse_args()

    elcentro = os.path.join(args.shared, "data", "ground_motions", "I-ELC180.AT2")
    for path, what in ((elcentro, "the El Centro record"), (args.chromium, "chromium"),
                       (args.chromedriver, "chromedriver")):
        if not os.path.isfile(path):
            print(f"SKIP: {what} ({path}) is absent")
            return SKIP

    started = []
    tmp = tempfile.mkdtemp(prefix="slosh-web-")
    begin = time.monotonic()
    status = 0
    try:
        run(args, tmp, started)
    except Exception as e:  # any failure: report it, then stop everything
        status = 1
        print(f"FAIL: {e}", file=sys.stderr)
        if not isinstance(e, Failure):
            traceback.print_exc()
    finally:
        for thing in reversed(started):
            try:
                if isinstance(thing, webdriver.Session):
                    thing.quit()
                else:
                    thing.stop()
            except Exception as e:  # keep stopping the others
                print(f"note: stopping {type(thing).__name__}: {e}", file=sys.stderr)
        if status:
            for name in ("sloshd.log", "chromedriver.log"):
                path = os.path.join(tmp, name)
                if os.path.exists(path):
                    with open(path, errors="replace") as f:
                        lines = f.readlines()[-30:]
                    print(f"---- {name} (last {len(lines)} lines)", file=sys.stderr)
                    sys.stderr.writelines(lines)
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{'PASS' if status == 0 else 'FAIL'} in {time.monotonic() - begin:.1f} s")
    return status


if __name__ == "__main__":
    sys.exit(main())
