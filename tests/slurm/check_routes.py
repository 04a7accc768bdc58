#!/usr/bin/env python3
"""One campaign of 4 SPH tasks through every route, on the Slurm that run_slurm_test.sh started
(SLURM_CONF in the environment):

  local    slosh campaign plan + slosh campaign run -j 2
  array    slosh campaign plan + slosh campaign slurm --wait (one sbatch --array job)
  service  sloshd --executor slurm: the record uploaded once, the 4 documents posted by id
  threads  sloshd --executor local, the same 4 documents

and checks: the collected tables (4 rows, statuses, peaks, verdicts, base shear = per metre x
breadth), missing and diverged tasks reported by collect, the Slurm states seen by the service
(PENDING -> queued, RUNNING -> running, COMPLETED -> succeeded, scancel on DELETE -> cancelled),
and that the results of every route are identical bit for bit: result CSVs byte for byte, result
JSON documents equal once diagnostics.wall_seconds (the only field that must differ) is removed.
Python 3 standard library only.
"""

import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time
import urllib.error
import urllib.request

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("  not ok:", message, file=sys.stderr)
    return condition


def slurm_state():
    """What Slurm says about the node and the jobs, for a failure message."""
    out = []
    for argv in (["sinfo", "-N", "-l"], ["squeue", "--states=all", "-o", "%i %K %T %r"]):
        try:
            p = subprocess.run(argv, capture_output=True, text=True, timeout=10)
            out.append(f"$ {' '.join(argv)}\n{p.stdout}{p.stderr}")
        except (OSError, subprocess.TimeoutExpired) as e:
            out.append(f"$ {' '.join(argv)}: {e}")
    return "\n".join(out)


# One command of the test may take this long: a task of the campaign takes well under a second,
# Slurm schedules every second (sched_interval=1), so a minute means something is stuck.
COMMAND_TIMEOUT = 60.0


def run(argv, expect=0, timeout=COMMAND_TIMEOUT):
    try:
        p = subprocess.run(argv, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        # what the command wrote before it was stopped (bytes, even with text=True)
        for part in (e.stdout, e.stderr):
            if part:
                sys.stderr.write(part.decode(errors="replace") if isinstance(part, bytes) else part)
        sys.stderr.write(f"\n{slurm_state()}\n")
        raise SystemExit(f"{' '.join(argv)}: no answer within {timeout:.0f} s")
    if p.returncode != expect:
        sys.stderr.write(p.stdout + p.stderr)
        raise SystemExit(f"{' '.join(argv)}: exit status {p.returncode}, expected {expect}")
    return p


# ---- the campaign

def write_inputs(work):
    # a 1.5 s record: a 1.2 Hz sine with a 0.3 s ramp, 0.3 g
    with open(os.path.join(work, "quake.csv"), "w") as f:
        for i in range(151):
            t = 0.01 * i
            f.write(f"{t:.2f},{0.3 * math.sin(2 * math.pi * 1.2 * t) * min(1.0, t / 0.3):.6f}\n")
    spec = {
        # SPH everywhere (a campaign's default is "auto"): the routes run the engine
        "base": {"model": "sph", "tank": {"breadth": 2.0}, "numerics": {"particles_x": 24},
                 "output": {"interval": 0.02}},
        "tank_lengths": [0.3, 0.4], "fill_heights": [0.08], "freeboards": [0.02, 0.3],
        "records": [{"format": "csv", "path": "quake.csv"}], "pga_g": [0.25],
    }
    with open(os.path.join(work, "spec.json"), "w") as f:
        json.dump(spec, f)
    return os.path.join(work, "spec.json")


def read_table(directory):
    with open(os.path.join(directory, "campaign.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(directory, "campaign.json")) as f:
        return rows, json.load(f)


def check_table(name, directory):
    rows, doc = read_table(directory)
    check(len(rows) == 4, f"{name}: {len(rows)} rows, expected 4")
    check(doc["summary"]["succeeded"] == 4 and doc["summary"]["missing"] == 0,
          f"{name}: summary {doc['summary']}")
    lengths, freeboards = set(), set()
    for r in rows:
        check(r["status"] == "succeeded" and r["model"] == "sph", f"{name}: {r}")
        peaks = [float(r[f"peak_{p}_m"]) for p in ("left", "centre", "right")]
        check(float(r["peak_m"]) == max(peaks), f"{name}: peak_m is not the largest probe peak")
        check(r["peak_probe"] in ("left", "centre", "right"), f"{name}: peak_probe {r}")
        fb = float(r["freeboard_m"])
        check(abs(float(r["tank_height_m"]) - (0.08 + fb)) < 1e-12, f"{name}: height {r}")
        # the tank is closed: 2 cm of freeboard is reached, 30 cm is not
        expected = "fail" if fb == 0.02 else "pass"
        check(r["freeboard"] == expected, f"{name}: task {r['task']} verdict {r['freeboard']}")
        check(abs(float(r["margin_m"]) - (fb - float(r["peak_m"]))) < 1e-12, f"{name}: margin")
        shear = float(r["base_shear_max_N_per_m"])
        check(shear > 0 and float(r["base_shear_max_N"]) == shear * 2.0,
              f"{name}: base shear {r['base_shear_max_N_per_m']} / {r['base_shear_max_N']}")
        check(float(r["wall_seconds"]) > 0, f"{name}: wall time {r['wall_seconds']}")
        lengths.add(r["tank_length_m"])
        freeboards.add(r["freeboard_m"])
    check(lengths == {"0.3", "0.4"} and freeboards == {"0.02", "0.3"},
          f"{name}: grid {lengths} x {freeboards}")
    return rows


# ---- results of one route: {task: (csv text, json document)}

def task_results(directory):
    out = {}
    for t in ("0000", "0001", "0002", "0003"):
        with open(os.path.join(directory, "results", t + ".csv")) as f:
            text = f.read()
        with open(os.path.join(directory, "results", t + ".json")) as f:
            out[t] = (text, json.load(f))
    return out


def comparable(document):
    d = json.loads(json.dumps(document))
    d["diagnostics"].pop("wall_seconds")
    return d


# ---- sloshd

class Sloshd:
    def __init__(self, binary, data_dir, log_path, *args):
        self.log_path = log_path
        self.log = open(log_path, "w")
        env = {k: v for k, v in os.environ.items()
               if k not in ("SLOSH_HOST", "SLOSH_PORT", "SLOSH_DATA_DIR", "SLOSH_WORKERS",
                            "SLOSH_EXECUTOR", "SLOSH_TOKEN")}
        self.proc = subprocess.Popen([binary, "--host", "127.0.0.1", "--port", "0",
                                      "--data-dir", data_dir, *args],
                                     stdout=subprocess.PIPE, stderr=self.log, text=True, env=env)
        line = self.proc.stdout.readline()
        m = re.match(r"^sloshd: listening on (http://127\.0\.0\.1:\d+)$", line.strip())
        if not m:
            self.stop()
            raise SystemExit(f"sloshd did not start: {line!r}\n" + open(log_path).read())
        self.url = m.group(1)

    def request(self, method, path, body=None, content_type="application/json"):
        req = urllib.request.Request(self.url + path, data=body, method=method)
        if body is not None:
            req.add_header("Content-Type", content_type)
        try:
            with urllib.request.urlopen(req, timeout=30) as r:
                return r.status, r.read()
        except urllib.error.HTTPError as e:
            return e.code, e.read()

    def json(self, method, path, body=None, content_type="application/json"):
        status, data = self.request(method, path, body, content_type)
        return status, json.loads(data)

    def wait(self, job_id, done, timeout=60.0):
        seen = []
        deadline = time.time() + timeout
        while time.time() < deadline:
            _, job = self.json("GET", f"/v1/jobs/{job_id}")
            if not seen or seen[-1] != job["status"]:
                seen.append(job["status"])
            if done(job):
                return job, seen
            time.sleep(0.1)
        raise SystemExit(f"job {job_id} did not get there within {timeout} s: {seen}")

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()

    def log_text(self):
        with open(self.log_path) as f:
            return f.read()


def finished(job):
    return job["status"] not in ("queued", "running")


def run_service(binary, data_dir, log_path, jobs_dir, record_text, out_dir, *args):
    """Uploads the record, posts the campaign's 4 documents with it by id, waits for them and
    stores their results as out_dir/results/NNNN.{csv,json}; returns (sloshd, job ids, states
    seen)."""
    os.makedirs(os.path.join(out_dir, "results"), exist_ok=True)
    server = Sloshd(binary, data_dir, log_path, *args)
    status, record = server.json("POST", "/v1/records?format=csv&name=quake.csv",
                                 record_text.encode(), "text/plain")
    check(status == 201, f"record upload: {status} {record}")
    ids, seen = {}, {}
    for t in ("0000", "0001", "0002", "0003"):
        with open(os.path.join(jobs_dir, t + ".json")) as f:
            doc = json.load(f)
        doc["excitation"]["record"] = {"id": record["id"]}
        status, job = server.json("POST", "/v1/jobs", json.dumps(doc).encode())
        check(status == 202, f"submit {t}: {status} {job}")
        ids[t] = job["id"]
    for t, job_id in ids.items():
        job, seen[t] = server.wait(job_id, finished)
        check(job["status"] == "succeeded", f"service job {t}: {job['status']} {job.get('error')}")
        check(job["progress"] == 1.0 and job["started"] and job["finished"], f"job {t}: {job}")
        status, _ = server.request("GET", f"/v1/jobs/{job_id}/result")
        check(status == 200, f"GET result of {t}: {status}")
        status, data = server.request("GET", f"/v1/jobs/{job_id}/result.csv")
        check(status == 200, f"GET result.csv of {t}: {status}")
        with open(os.path.join(out_dir, "results", f"{t}.csv"), "wb") as f:
            f.write(data)
        # the result document as the job's files hold it
        with open(os.path.join(data_dir, "jobs", job_id, "result.json"), "rb") as f:
            data = f.read()
        with open(os.path.join(out_dir, "results", f"{t}.json"), "wb") as f:
            f.write(data)
    return server, ids, seen


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slosh", required=True)
    ap.add_argument("--sloshd", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    work = a.work
    spec = write_inputs(work)
    with open(os.path.join(work, "quake.csv")) as f:
        record_text = f.read()
    t0 = time.time()

    # ---- local: slosh campaign run
    local = os.path.join(work, "local")
    run([a.slosh, "campaign", "plan", spec, "-o", local])
    check(sorted(os.listdir(os.path.join(local, "jobs"))) ==
          ["0000.json", "0001.json", "0002.json", "0003.json"], "plan wrote 4 job documents")
    run([a.slosh, "campaign", "run", local, "-j", "2"])
    local_rows = check_table("local", local)
    print(f"local campaign: ok ({time.time() - t0:.1f} s)")

    # ---- array: slosh campaign slurm, one job array
    array = os.path.join(work, "array")
    run([a.slosh, "campaign", "plan", spec, "-o", array])
    p = run([a.slosh, "campaign", "slurm", array, "--partition", "debug", "--time", "5:00",
             "--cpus-per-task", "1", "--wait", "--poll", "0.3"])
    m = re.search(r"submitted 4 tasks as Slurm job array (\d+)", p.stdout)
    check(m is not None, f"no array job id in: {p.stdout}")
    with open(os.path.join(array, "campaign.sbatch")) as f:
        script = f.read()
    for line in ("#SBATCH --array=0-3", "#SBATCH --partition=debug", "#SBATCH --time=5:00",
                 "#SBATCH --cpus-per-task=1", f"#SBATCH --output={array}/logs/%4a.log"):
        check(line in script, f"campaign.sbatch lacks {line}")
    if m:
        # each task ran as an array element of that one job and completed
        q = run(["squeue", "-h", "-j", m.group(1), "--states=all", "-o", "%K %T"])
        states = dict(line.split() for line in q.stdout.split("\n") if line.strip())
        check(states == {str(k): "COMPLETED" for k in range(4)}, f"array tasks: {states}")
    array_rows = check_table("array", array)
    print(f"Slurm job array: ok ({time.time() - t0:.1f} s)")

    # the tables agree but for the wall time
    strip = lambda rows: [{k: v for k, v in r.items() if k != "wall_seconds"} for r in rows]
    check(strip(local_rows) == strip(array_rows), "local and array tables differ")

    # collect reports a missing task, and a diverged one
    os.remove(os.path.join(array, "results", "0002.json"))
    os.remove(os.path.join(array, "results", "0002.exit"))
    p = run([a.slosh, "campaign", "collect", array], expect=3)
    check("missing (no result yet): 0002" in p.stderr, f"collect did not report 0002: {p.stderr}")
    check(read_table(array)[1]["missing"] == ["0002"], "campaign.json lists no missing task")
    run([a.slosh, "campaign", "run", array, "--missing"])  # puts it back
    diverging = os.path.join(work, "diverging.json")
    with open(spec) as f:
        d = json.load(f)
    d["base"]["numerics"]["max_density_deviation"] = 1e-4
    d["tank_lengths"], d["freeboards"] = [0.4], [0.3]
    with open(diverging, "w") as f:
        json.dump(d, f)
    run([a.slosh, "campaign", "plan", diverging, "-o", os.path.join(work, "diverging")])
    p = run([a.slosh, "campaign", "run", os.path.join(work, "diverging")], expect=3)
    check("diverged 0000: " in p.stderr and "density" in p.stderr,
          f"collect did not report the diverged task: {p.stderr}")
    rows, _ = read_table(os.path.join(work, "diverging"))
    check(rows[0]["status"] == "diverged" and rows[0]["freeboard"] == "n/a", f"diverged row {rows}")

    # ---- service: sloshd --executor slurm
    service_out = os.path.join(work, "service")
    server, ids, seen = run_service(a.sloshd, os.path.join(work, "data-slurm"),
                                    os.path.join(work, "sloshd-slurm.log"),
                                    os.path.join(local, "jobs"), record_text, service_out,
                                    "--executor", "slurm", "--slurm-partition", "debug",
                                    "--slurm-time", "5:00", "--slurm-poll", "0.2", "--workers", "4")
    try:
        log = server.log_text()
        for t, job_id in ids.items():
            m = re.search(f"job {job_id} submitted to Slurm as job (\\d+)", log)
            check(m is not None, f"job {t} was not submitted to Slurm")
            check(f"job {job_id}: Slurm job {m.group(1) if m else '?'} is COMPLETED" in log,
                  f"job {t}: no COMPLETED state in the log")
            check(seen[t][-1] == "succeeded" and "queued" not in seen[t][1:],
                  f"job {t} went through {seen[t]}")
            job_dir = os.path.join(work, "data-slurm", "jobs", job_id)
            check(os.path.exists(os.path.join(job_dir, "slurm", "job.sbatch")), "no job.sbatch")
            check(os.path.exists(os.path.join(job_dir, "result.h5")), "no result.h5")
        check(re.search(r"Slurm job \d+ is RUNNING", log) is not None, "no RUNNING state")

        # a pending job is queued; a running one is running; DELETE cancels it with scancel
        long_doc = {"tank": {"length": 0.4, "height": 0.4, "fill_height": 0.1},
                    "excitation": {"record": {"synthetic": {"duration": 60.0}}},
                    "numerics": {"particles_x": 30}, "output": {"interval": 0.05}}
        status, job = server.json("POST", "/v1/jobs", json.dumps(long_doc).encode())
        check(status == 202, f"long job: {status}")
        running, states = server.wait(job["id"], lambda j: j["status"] == "running"
                                      and j["progress"] > 0.0, timeout=30)
        check(states[0] == "queued", f"the long job went through {states}")
        check(running["eta_seconds"] > 0 and running["sim_time"] > 0,
              f"no progress from the node: {running}")
        m = re.search(f"job {job['id']} submitted to Slurm as job (\\d+)", server.log_text())
        slurm_id = m.group(1) if m else "0"
        check(m is not None, "the long job was not submitted to Slurm")

        # sloshd stops: the Slurm job goes on; started again, sloshd follows it again
        server.stop()
        check("is left to go on" in server.log_text(), "the stop did not leave the Slurm job")
        q = run(["squeue", "-h", "-j", slurm_id, "--states=all", "-o", "%T"])
        check(q.stdout.strip() == "RUNNING", f"after the stop Slurm has it {q.stdout.strip()}")
        server = Sloshd(a.sloshd, os.path.join(work, "data-slurm"),
                        os.path.join(work, "sloshd-slurm-2.log"), "--executor", "slurm",
                        "--slurm-poll", "0.2", "--workers", "4")
        server.wait(job["id"], lambda j: j["status"] == "running"
                    and j["progress"] > running["progress"], timeout=30)
        check(f"follows Slurm job {slurm_id} again" in server.log_text(),
              "the restarted sloshd submitted the job again instead of following it")
        check("submitted to Slurm" not in server.log_text(), "a second Slurm job was submitted")

        status, _ = server.json("DELETE", f"/v1/jobs/{job['id']}")
        cancelled, _ = server.wait(job["id"], finished, timeout=30)
        check(cancelled["status"] == "cancelled", f"DELETE gave {cancelled['status']}")
        q = run(["squeue", "-h", "-j", slurm_id, "--states=all", "-o", "%T"])
        check(q.stdout.strip() == "CANCELLED", f"Slurm job state {q.stdout.strip()}")
    finally:
        server.stop()
    print(f"sloshd --executor slurm: ok ({time.time() - t0:.1f} s)")

    # ---- threads: sloshd --executor local
    threads_out = os.path.join(work, "threads")
    server, _, _ = run_service(a.sloshd, os.path.join(work, "data-local"),
                               os.path.join(work, "sloshd-local.log"),
                               os.path.join(local, "jobs"), record_text, threads_out,
                               "--workers", "2")
    server.stop()
    print(f"sloshd --executor local: ok ({time.time() - t0:.1f} s)")

    # ---- bit for bit
    routes = {name: task_results(d) for name, d in
              (("local", local), ("array", array), ("service", service_out),
               ("threads", threads_out))}
    for t in ("0000", "0001", "0002", "0003"):
        csv_ref, json_ref = routes["local"][t]
        check(len(json_ref["time"]) == 76, f"task {t}: {len(json_ref['time'])} samples")
        for name, results in routes.items():
            text, doc = results[t]
            check(text == csv_ref, f"task {t}: result.csv of {name} differs from local")
            check(comparable(doc) == comparable(json_ref),
                  f"task {t}: result JSON of {name} differs from local")
    print("results identical across local, array, service and threads routes"
          f" ({time.time() - t0:.1f} s)")

    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
