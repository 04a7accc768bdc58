#!/usr/bin/env python3
"""Screen a grid of rectangular liquid storage tanks for seismic sloshing against their freeboard.

Uploads one earthquake record to a running sloshd (or uses the service's synthetic record),
submits one job per tank of the grid lengths x fill heights x freeboards, waits for all of them,
and prints and writes a table that ranks the tanks by peak sloshing height over freeboard, most
critical first, with the margin and a pass/fail verdict.

Python 3 standard library only (urllib); copy it and change what you need.
"""

import argparse
import csv
import itertools
import json
import math
import os
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

FINISHED = ("succeeded", "diverged", "failed", "cancelled", "out_of_range")
WITH_RESULTS = ("succeeded", "diverged", "out_of_range")
ROOF_TOLERANCE = 1e-9  # m: a peak this close to the freeboard counts as reaching the roof

EPILOG = """\
what is computed, for each tank of the grid:
  tank       length L, breadth B, fill height h, freeboard f; the tank height is h + f.
  probes     two wave gauges, "left" at x = OFFSET * L and "right" at x = (1 - OFFSET) * L.
  peak       the peak sloshing height: the largest free-surface elevation above the still
             level at either gauge over the whole run (m), with the gauge and the time.
  margin     freeboard - peak (m); negative when the wave would reach the roof.
  ratio      peak / freeboard; the table is sorted by it, largest (most critical) first.
  verdict    pass when the run succeeded and peak < freeboard, fail when peak >= freeboard
             (to 1e-9 m; also for a run that diverged after reaching it), n/a when the tank
             could not be evaluated (rejected, failed, or diverged below the freeboard).
  base shear max |force| x breadth (N): the peak horizontal force of the walls on the liquid.

models:
  auto       (default) the cheapest model that covers the tank's motion: linear where its peak
             stays within the limits of linear theory, otherwise potential flow, and SPH only
             where potential flow stops out of range; the table's model column says which ran.
  potential  fully nonlinear potential flow (a fraction of a second per simulated second); stops
             out_of_range where the wave steepens past 45 degrees, overturns, reaches the roof or
             uncovers the bottom (a roof stop is a fail, the others n/a).
  sph        the 2-D SPH engine. The tank is closed: the liquid bounces off the roof,
             so its elevation is capped at the freeboard and a peak equal to the freeboard means
             it hit the roof. Costs about 20 us per time step for a few hundred particles
             (dt = 5e-5 s: 20000 steps per simulated second); use --particles-x and --end to
             keep a screening fast.
  linear     the linear modal model: milliseconds per tank, no roof; small-amplitude theory,
             meaningful while the peak stays well below the fill height.

examples:
  # the El Centro record, three tank lengths, two fills, two freeboards, linear theory
  screen_tanks.py ../shared/data/ground_motions/I-ELC180.AT2 --pga 0.2457 --model linear \\
      --lengths 0.4,0.8,1.2 --fills 0.1,0.2 --freeboards 0.1,0.3 --out elcentro.csv

  # the same with SPH over the first 5 s at a coarse resolution
  screen_tanks.py I-ELC180.AT2 --pga 0.2457 --model sph --particles-x 30 --end 5 \\
      --lengths 0.4 --fills 0.1 --freeboards 0.1,0.3

  # no record file: the service's deterministic synthetic motion (20 s, 0.2 g)
  screen_tanks.py --synthetic --model linear --lengths 0.4,0.8 --fills 0.1 --freeboards 0.2

exit status: 0 every tank was evaluated (pass or fail), 1 a request failed, a job was rejected,
failed or could not be evaluated, or the wait timed out, 2 bad arguments.
"""


class ServerError(Exception):
    """An error answer of the service: {"error": {"code", "message", "field"}}."""

    def __init__(self, status, code, message, field=None):
        super().__init__(message)
        self.status, self.code, self.message, self.field = status, code, message, field

    def __str__(self):
        where = f" (field {self.field})" if self.field else ""
        return f"HTTP {self.status} {self.code}{where}: {self.message}"


class Unreachable(Exception):
    """No answer from the service."""


class Client:
    """A small JSON client of the sloshd v1 API. Every request retries a 429 answer after its
    Retry-After delay until `deadline` (time.monotonic() seconds)."""

    def __init__(self, base_url, deadline, log):
        self.base_url = base_url.rstrip("/")
        self.deadline = deadline
        self.log = log

    def request(self, method, path, body=None, content_type=None):
        data = body.encode() if isinstance(body, str) else body
        while True:
            req = urllib.request.Request(self.base_url + path, data=data, method=method)
            if content_type:
                req.add_header("Content-Type", content_type)
            try:
                with urllib.request.urlopen(req, timeout=60) as answer:
                    text = answer.read()
                    return json.loads(text) if text else None
            except urllib.error.HTTPError as e:
                text = e.read()
                if e.code == 429:
                    delay = retry_after(e.headers.get("Retry-After"))
                    if time.monotonic() + delay > self.deadline:
                        raise server_error(e.code, text) from None
                    self.log(f"the server's queue is full (429): retrying in {delay:g} s")
                    time.sleep(delay)
                    continue
                raise server_error(e.code, text) from None
            except urllib.error.URLError as e:
                raise Unreachable(f"no answer from {self.base_url}: {e.reason}") from None
            except (ConnectionError, TimeoutError) as e:
                raise Unreachable(f"no answer from {self.base_url}: {e}") from None

    def get(self, path):
        return self.request("GET", path)

    def post_json(self, path, document):
        return self.request("POST", path, json.dumps(document), "application/json")


def retry_after(value):
    """Seconds to wait from a Retry-After header (delay-seconds; 1 s when missing or odd)."""
    try:
        return max(0.0, float(value))
    except (TypeError, ValueError):
        return 1.0


def server_error(status, text):
    try:
        error = json.loads(text)["error"]
        return ServerError(status, error.get("code"), error.get("message"), error.get("field"))
    except (ValueError, KeyError, TypeError):
        return ServerError(status, "http_error", text.decode("utf-8", "replace")[:500])


# ---- arguments

def number_list(text):
    """'0.4,0.8' -> [0.4, 0.8]; every value a positive number."""
    values = []
    for item in text.replace(" ", ",").split(","):
        if not item:
            continue
        try:
            v = float(item)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a number: {item!r}") from None
        if not (math.isfinite(v) and v > 0):
            raise argparse.ArgumentTypeError(f"must be positive: {item!r}")
        values.append(v)
    if not values:
        raise argparse.ArgumentTypeError("needs at least one value")
    return values


def positive(text):
    """One positive number."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return v


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="screen_tanks.py", description=__doc__, epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("record", nargs="?",
                   help="the earthquake record to upload: a PEER AT2 file (values in g) or a CSV "
                        "file (time,accel columns, or one column with --dt); its format is "
                        "detected unless --format is given")
    p.add_argument("--synthetic", action="store_true",
                   help="upload nothing: every job uses the service's deterministic synthetic "
                        "record ({\"synthetic\": ...}: 40 sinusoids of 0.5-8 Hz under a Jennings "
                        "envelope) lasting --end s (default 20) with peak --pga g (default 0.2)")
    p.add_argument("--seed", type=int, default=1,
                   help="seed of the synthetic record (default 1)")
    p.add_argument("--format", choices=("at2", "csv"),
                   help="the record file's format (default: detected)")
    p.add_argument("--dt", type=positive,
                   help="s between samples of a one-column CSV record")
    p.add_argument("--units", choices=("g", "m/s2"),
                   help="units of a CSV record's accelerations (default g)")
    p.add_argument("--lengths", type=number_list, default=[0.4], metavar="L1,L2,...",
                   help="tank lengths in the direction of shaking, m (default 0.4)")
    p.add_argument("--fills", type=number_list, default=[0.1], metavar="H1,H2,...",
                   help="fill heights (still liquid depths), m (default 0.1)")
    p.add_argument("--freeboards", type=number_list, default=[0.3], metavar="F1,F2,...",
                   help="freeboards, m: the tank height is fill + freeboard (default 0.3)")
    p.add_argument("--breadth", type=positive, default=1.0,
                   help="tank breadth normal to the shaking, m; scales the base shear only "
                        "(the model is 2-D; default 1.0)")
    p.add_argument("--model", choices=("auto", "potential", "sph", "linear"), default="auto",
                   help="auto (default: linear, potential flow or SPH, whichever the motion "
                        "needs), potential (nonlinear potential flow), sph (nonlinear, slow) or "
                        "linear (modal theory, fast); see below")
    p.add_argument("--particles-x", type=int, metavar="N",
                   help="SPH particles across the tank length (default: the paper preset's 60; "
                        "30 is a coarse, fast screening)")
    p.add_argument("--end", type=positive, metavar="S",
                   help="simulate the record from 0 to S s (default: the whole record)")
    p.add_argument("--pga", type=positive, metavar="G",
                   help="scale the record to this peak ground acceleration, g (default: as "
                        "recorded)")
    p.add_argument("--damping", type=float, metavar="ZETA",
                   help="modal damping ratio of the linear model (default: the service's 0.005)")
    p.add_argument("--interval", type=positive, metavar="S",
                   help="s between output samples (default: the service's 0.01)")
    p.add_argument("--probe-offset", type=float, default=0.025, metavar="FRACTION",
                   help="distance of the wall gauges from the walls as a fraction of the length "
                        "(default 0.025, the paper's 0.01 m in a 0.4 m tank)")
    p.add_argument("--url", default=os.environ.get("SLOSH_URL", "http://127.0.0.1:8080"),
                   help="base URL of sloshd (default: $SLOSH_URL or http://127.0.0.1:8080)")
    p.add_argument("--out", default="screening.csv", metavar="TABLE.csv",
                   help="the table as CSV; the same as JSON (with the settings and the record) "
                        "is written beside it with the suffix .json (default screening.csv)")
    p.add_argument("--poll", type=positive, default=0.5, metavar="S",
                   help="s between polls of the jobs (default 0.5)")
    p.add_argument("--timeout", type=positive, default=3600.0, metavar="S",
                   help="give up after S s of waiting (default 3600)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines on stderr")
    args = p.parse_args(argv)
    if args.synthetic == bool(args.record):
        p.error("give a RECORD file or --synthetic (one of the two)")
    if args.synthetic and (args.format or args.dt or args.units):
        p.error("--format, --dt and --units describe a record file, not --synthetic")
    if args.particles_x is not None and args.particles_x < 2:
        p.error("--particles-x must be at least 2")
    if os.path.splitext(args.out)[1].lower() == ".json":
        p.error("--out names the CSV table; the JSON is written beside it")
    if not 0.0 < args.probe_offset < 0.5:
        p.error("--probe-offset must be between 0 and 0.5")
    return args


# ---- the screening

def tank_job(args, record, length, fill, freeboard):
    """The job document of one tank."""
    excitation = {"record": record, "start": 0.0}
    if args.end is not None:
        excitation["end"] = args.end
    if args.pga is not None and not args.synthetic:
        excitation["scale_to_pga"] = args.pga
    offset = args.probe_offset * length
    output = {"probes": [{"name": "left", "x": round(offset, 9)},
                         {"name": "right", "x": round(length - offset, 9)}]}
    if args.interval is not None:
        output["interval"] = args.interval
    job = {"model": args.model,
           "tank": {"length": length, "breadth": args.breadth,
                    "height": round(fill + freeboard, 9), "fill_height": fill},
           "excitation": excitation,
           "output": output}
    if args.model in ("sph", "auto") and args.particles_x is not None:
        job["numerics"] = {"particles_x": args.particles_x}
    if args.model in ("linear", "auto") and args.damping is not None:
        job["linear"] = {"damping_ratio": args.damping}
    return job


def evaluate(row, job, result, asked="sph"):
    """Fills the peak, margin, ratio and verdict of a row from the job and its result."""
    row["status"] = job["status"]
    if job["status"] == "failed":
        row["note"] = "failed: " + (job.get("error") or "")
    elif job["status"] == "cancelled":
        row["note"] = "cancelled" + (": " + job["reason"] if job.get("reason") else "")
    if result is None:
        return
    if result.get("model"):
        row["model"] = "auto: " + result["model"] if asked == "auto" else result["model"]
    peak = None
    for name, p in (result.get("peaks", {}).get("probes") or {}).items():
        if p.get("max") is not None and (peak is None or p["max"] > peak):
            peak, row["peak_probe"], row["t_peak_s"] = p["max"], name, p.get("t_max")
    force = (result.get("peaks", {}).get("force") or {}).get("max_abs")
    if force is not None:
        row["base_shear_N"] = force * row["breadth_m"]
    fb = row["freeboard_m"]
    if peak is not None:
        row["peak_m"] = peak
        row["margin_m"] = fb - peak
        row["ratio"] = peak / fb
    # the roof is at fill + freeboard: a peak within ROOF_TOLERANCE of the freeboard reaches it
    reaches_roof = peak is not None and peak >= fb - ROOF_TOLERANCE
    if job["status"] == "diverged":
        row["note"] = "diverged: " + (job.get("reason") or result.get("reason") or "")
        row["verdict"] = "fail" if reaches_roof else "n/a"
    elif job["status"] == "out_of_range":
        reason = job.get("reason") or result.get("reason") or ""
        row["note"] = "out of range: " + reason
        row["verdict"] = "fail" if reaches_roof or "roof" in reason else "n/a"
    elif peak is None:
        row["note"] = "no finite elevation in the result"
    else:
        row["verdict"] = "fail" if reaches_roof else "pass"
        if reaches_roof and row["model"] == "sph":
            row["note"] = "the liquid reached the roof (SPH elevations are capped at the freeboard)"


COLUMNS = ["rank", "length_m", "breadth_m", "fill_m", "freeboard_m", "height_m", "model",
           "peak_m", "peak_probe", "t_peak_s", "margin_m", "ratio", "verdict", "base_shear_N",
           "status", "job", "note"]


def fmt(value, digits=4):
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def print_table(rows, out):
    head = ["rank", "L m", "fill m", "freebd m", "peak m", "at", "t s", "margin m", "peak/fb",
            "verdict", "shear N", "status"]
    lines = [[str(r["rank"]), fmt(r["length_m"], 3), fmt(r["fill_m"], 3),
              fmt(r["freeboard_m"], 3), fmt(r["peak_m"]), fmt(r["peak_probe"]),
              fmt(r["t_peak_s"], 2), fmt(r["margin_m"]), fmt(r["ratio"], 2), r["verdict"],
              fmt(r["base_shear_N"], 1), r["status"]] for r in rows]
    widths = [max(len(h), *(len(line[k]) for line in lines)) for k, h in enumerate(head)]
    print("  ".join(h.rjust(w) for h, w in zip(head, widths)), file=out)
    for line, r in zip(lines, rows):
        print("  ".join(c.rjust(w) for c, w in zip(line, widths)), file=out)
        if r["note"]:
            print(" " * (widths[0] + 2) + r["note"], file=out)


def run(args):
    log = (lambda message: None) if args.quiet else (
        lambda message: print("screen_tanks: " + message, file=sys.stderr, flush=True))
    deadline = time.monotonic() + args.timeout
    client = Client(args.url, deadline, log)

    # the record: uploaded once, used by every job through its id
    record_meta = None
    if args.synthetic:
        synthetic = {"duration": args.end if args.end is not None else 20.0, "dt": 0.01,
                     "pga_g": args.pga if args.pga is not None else 0.2, "seed": args.seed}
        record = {"synthetic": synthetic}
        log("using the synthetic record " + json.dumps(synthetic))
    else:
        try:
            with open(args.record, "rb") as f:
                text = f.read()
        except OSError as e:
            raise SystemExit(f"screen_tanks: cannot read the record: {e}") from None
        query = {"name": os.path.basename(args.record)[:200]}
        for key in ("format", "dt", "units"):
            if getattr(args, key) is not None:
                query[key] = getattr(args, key)
        try:
            record_meta = client.request("POST", "/v1/records?" + urllib.parse.urlencode(query),
                                         text, "text/plain")
        except ServerError as e:
            raise SystemExit(f"screen_tanks: the record {args.record} was refused: {e}") from None
        record = {"id": record_meta["id"]}
        log("uploaded {name} ({format}, {npts} samples, dt {dt} s, {duration:.2f} s, "
            "PGA {pga_g:.4f} g): record {id}".format(**record_meta))

    # submit the grid
    rows = []
    for length, fill, freeboard in itertools.product(args.lengths, args.fills, args.freeboards):
        row = dict.fromkeys(COLUMNS)
        row.update(length_m=length, breadth_m=args.breadth, fill_m=fill, freeboard_m=freeboard,
                   height_m=round(fill + freeboard, 9), model=args.model, verdict="n/a", note="")
        document = tank_job(args, record, length, fill, freeboard)
        tank = f"L = {length:g} m, fill {fill:g} m, freeboard {freeboard:g} m"
        try:
            accepted = client.post_json("/v1/jobs", document)
            row["job"], row["status"] = accepted["id"], accepted["status"]
            log(f"submitted {tank}: job {row['job']}")
        except ServerError as e:
            row["status"], row["note"] = "rejected", f"rejected: {e}"
            print(f"screen_tanks: the job for {tank} was rejected: {e}", file=sys.stderr)
        rows.append(row)

    # wait for all, then fetch each result's peaks (the series thinned to one sample)
    pending = [r for r in rows if r["job"]]
    total, done = len(pending), 0
    while pending:
        still = []
        for row in pending:
            job = client.get(f"/v1/jobs/{row['job']}")
            if job["status"] not in FINISHED:
                row["status"] = job["status"]
                still.append(row)
                continue
            result = None
            if job["status"] in WITH_RESULTS:
                result = client.get(f"/v1/jobs/{row['job']}/result?every=1000000000")
            evaluate(row, job, result, args.model)
            done += 1
            log(f"{done}/{total} finished: L = {row['length_m']:g}, fill {row['fill_m']:g}, "
                f"freeboard {row['freeboard_m']:g}: {job['status']}")
        pending = still
        if pending:
            if time.monotonic() > deadline:
                for row in pending:
                    row["note"] = f"still {row['status']} after {args.timeout:g} s (--timeout)"
                print(f"screen_tanks: gave up waiting for {len(pending)} jobs after "
                      f"{args.timeout:g} s", file=sys.stderr)
                break
            time.sleep(args.poll)

    # rank: the largest peak/freeboard first, tanks without a peak last
    rows.sort(key=lambda r: (r["ratio"] is None, -(r["ratio"] or 0.0)))
    for k, row in enumerate(rows, 1):
        row["rank"] = k

    print_table(rows, sys.stdout)
    with open(args.out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if v is None else v) for k, v in row.items()})
    json_path = os.path.splitext(args.out)[0] + ".json"
    settings = {k: v for k, v in vars(args).items() if k not in ("quiet", "poll", "timeout")}
    with open(json_path, "w") as f:
        json.dump({"server": args.url, "record": record_meta or record, "settings": settings,
                   "tanks": rows}, f, indent=1)
        f.write("\n")
    passed = sum(r["verdict"] == "pass" for r in rows)
    failed = sum(r["verdict"] == "fail" for r in rows)
    unknown = len(rows) - passed - failed
    print(f"{passed} pass, {failed} fail" + (f", {unknown} not evaluated" if unknown else "") +
          f"; wrote {args.out} and {json_path}")
    return 0 if unknown == 0 else 1


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        return run(args)
    except (ServerError, Unreachable) as e:
        print(f"screen_tanks: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("screen_tanks: interrupted (submitted jobs keep running on the server)",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
