#!/usr/bin/python3
"""The running `robopack serve` process, from outside.

usage: check_service.py openapi|kill9 SOURCE_DIR ROBOPACK_EXE WORK_DIR

openapi: every route's happy path and error codes against a real server; each response (its
         code, content type and JSON body) must be one schemas/openapi.json documents, and every
         documented route and method must have been called.
kill9:   jobs accepted, the server killed with SIGKILL while one runs, started again on the same
         --data: every accepted job is there (done ones with their plan, the running one queued
         again or failed with a reason), they all end; then SIGTERM stops it with exit code 0.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request

import jsonschema

mode, src, exe, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL:", msg, flush=True)


def start(data, *extra):
    """Start the server on a free port; returns (process, base URL)."""
    p = subprocess.Popen([exe, "serve", "--bind", "127.0.0.1:0", "--data", data, *extra],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    m = re.search(r"listening on (http://\S+)", line)
    if not m:
        p.kill()
        sys.exit(f"server did not start: {line!r} {p.stderr.read()}")
    return p, m.group(1)


def call(base, method, path, body=None, ctype="application/json", headers=None):
    data = None
    if body is not None:
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method)
    if data is not None:
        req.add_header("Content-Type", ctype)
    for k, v in (headers or {}).items():
        req.add_header(k, v)
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return r.status, r.headers, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers, e.read()


def order(name="sim-1-same-rigid.json"):
    return json.load(open(os.path.join(src, "examples/paper", name)))


def wait_job(base, jid, states, timeout=120):
    t0 = time.time()
    while time.time() - t0 < timeout:
        code, _, body = call(base, "GET", f"/v1/jobs/{jid}")
        if code == 200:
            j = json.loads(body)
            if j["state"] in states:
                return j
        time.sleep(0.02)
    fail(f"job {jid} did not reach {states} within {timeout} s")
    return None


def check_openapi():
    spec = json.load(open(os.path.join(src, "schemas/openapi.json")))
    store = {}
    for name in ("order.schema.json", "plan.schema.json"):
        s = json.load(open(os.path.join(src, "schemas", name)))
        store[s["$id"]] = s
    base_uri = "https://robopack.invalid/schemas/openapi.json"
    resolver = jsonschema.RefResolver(base_uri, spec, store=store)

    def deref(obj):
        while "$ref" in obj:
            obj = resolver.resolve(obj["$ref"])[1]
        return obj

    templates = []
    for path in spec["paths"]:
        templates.append((re.compile("^" + re.sub(r"\{[^}]+\}", "[^/]+", path) + "$"), path))
    called = set()

    def checked(base, method, path, body=None, ctype="application/json", headers=None, expect=None):
        code, hdrs, raw = call(base, method, path, body, ctype, headers)
        route = next((t for rx, t in templates if rx.match(path.split("?")[0])), None)
        label = f"{method} {path} -> {code}"
        if expect is not None and code != expect:
            fail(f"{label}: expected {expect}: {raw[:300]!r}")
        if route is None:
            # Not a documented route: must still be a JSON error.
            schema = spec["components"]["schemas"]["Error"]
            jsonschema.Draft202012Validator(schema, resolver=resolver).validate(json.loads(raw))
            return code, hdrs, raw
        op = spec["paths"][route].get(method.lower())
        if op is None:
            if code != 405:
                fail(f"{label}: undocumented method should be 405")
            return code, hdrs, raw
        called.add((route, method.lower(), str(code)))
        resp = op["responses"].get(str(code))
        if resp is None:
            fail(f"{label}: status not documented for {method} {route}")
            return code, hdrs, raw
        resp = deref(resp)
        ctype_got = hdrs.get("Content-Type", "").split(";")[0].strip()
        content = resp.get("content", {})
        if ctype_got not in content:
            fail(f"{label}: content type {ctype_got!r} not documented ({list(content)})")
            return code, hdrs, raw
        if ctype_got == "application/json":
            schema = content[ctype_got]["schema"]
            errs = list(jsonschema.Draft202012Validator(schema, resolver=resolver).iter_errors(json.loads(raw)))
            if errs:
                fail(f"{label}: response does not match the schema: {errs[0].message} at {list(errs[0].path)}")
        for h in resp.get("headers", {}):
            if h not in hdrs:
                fail(f"{label}: header {h} missing")
        return code, hdrs, raw

    data = os.path.join(work, "data")
    p, base = start(data, "--workers", "1", "--max-body", "65536", "--max-items", "40", "--max-queued", "2")
    try:
        o = order()
        checked(base, "GET", "/healthz", expect=200)
        checked(base, "GET", "/metrics", expect=200)
        _, _, raw = checked(base, "POST", "/v1/plan?seed=3", o, expect=200)
        plan = json.loads(raw)
        checked(base, "POST", "/v1/plan", {"order": o, "options": {"seed": 2, "clearance": 0.001}}, expect=200)
        checked(base, "POST", "/v1/evaluate", {"order": o, "plan": plan}, expect=200)
        bad = json.loads(json.dumps(o))
        bad["items"][1]["size"] = [1, 2]
        _, _, raw = checked(base, "POST", "/v1/plan", bad, expect=400)
        if json.loads(raw)["path"] != "items[1].size":
            fail(f"400 path: {raw!r}")
        checked(base, "POST", "/v1/plan", b"{nope", expect=400)
        checked(base, "POST", "/v1/plan?seed=-1", o, expect=400)
        checked(base, "POST", "/v1/evaluate", {"order": o}, expect=400)
        checked(base, "POST", "/v1/jobs", {"order": o, "options": {"stages": 1}}, expect=400)
        checked(base, "POST", "/v1/plan", b" " * 70000, expect=413)
        many = json.loads(json.dumps(o))
        many["items"][0]["quantity"] = 50
        checked(base, "POST", "/v1/plan", many, expect=413)
        checked(base, "POST", "/v1/evaluate", {"order": many, "plan": plan}, expect=413)
        checked(base, "POST", "/v1/jobs", {"order": many}, expect=413)
        for route in ("/v1/plan", "/v1/evaluate", "/v1/jobs"):
            checked(base, "POST", route, json.dumps(o).encode(), ctype="text/plain", expect=415)
        checked(base, "GET", "/v1/plan", expect=405)
        checked(base, "PUT", "/v1/jobs", {}, expect=405)
        checked(base, "GET", "/nothing/here", expect=404)
        checked(base, "GET", "/v1/jobs/feedfeed", expect=404)
        checked(base, "DELETE", "/v1/jobs/feedfeed", expect=404)
        for r in ("plan", "trajectories", "report", "pictures/top.png"):
            checked(base, "GET", f"/v1/jobs/feedfeed/{r}", expect=404)

        light = {"motion": False, "execute": False, "verify": False, "candidates": 1, "feedback_rounds": 0}
        _, hdrs, raw = checked(base, "POST", "/v1/jobs", {"order": o, "options": light}, expect=202)
        job = json.loads(raw)
        if hdrs.get("Location") != job["url"]:
            fail(f"Location {hdrs.get('Location')} is not the job's url {job['url']}")
        done = wait_job(base, job["id"], ("done", "failed"))
        if done and done["state"] != "done":
            fail(f"job failed: {done}")
        checked(base, "GET", job["url"], expect=200)
        checked(base, "GET", job["url"] + "/plan", expect=200)
        _, _, raw = checked(base, "GET", job["url"] + "/report")
        checked(base, "GET", job["url"] + "/trajectories", expect=404)
        checked(base, "DELETE", job["url"], expect=409)
        # Queue: a job that plans for a while, then two queued; a third gets 503. The queued
        # ones are cancelled (200); the running one is asked to stop (202), or was done (409).
        slow = {"order": order("order.json"), "options": dict(light, planner="pso", iterations=100000, particles=100, time_limit_s=3)}
        _, _, raw = checked(base, "POST", "/v1/jobs", slow, expect=202)
        first = json.loads(raw)
        wait_job(base, first["id"], ("running",))
        ids = [json.loads(checked(base, "POST", "/v1/jobs", {"order": o, "options": light}, expect=202)[2])["id"]
               for _ in range(2)]
        checked(base, "POST", "/v1/jobs", {"order": o, "options": light}, expect=503)
        checked(base, "GET", f"/v1/jobs/{ids[0]}/plan", expect=409)
        for jid in ids:
            checked(base, "DELETE", f"/v1/jobs/{jid}", expect=200)
        checked(base, "DELETE", first["url"])
        end = wait_job(base, first["id"], ("cancelled", "done", "failed"))
        checked(base, "GET", first["url"], expect=200)
        print("slow job ended:", end and end["state"])
        checked(base, "GET", "/metrics", expect=200)
    finally:
        p.send_signal(signal.SIGTERM)
        rc = p.wait(timeout=60)
        if rc != 0:
            fail(f"SIGTERM: exit code {rc}: {p.stderr.read()}")

    # 401: a server with a token.
    token = os.path.join(work, "token")
    open(token, "w").write("t0k3n\n")
    p, base = start(os.path.join(work, "data-token"), "--token-file", token)
    try:
        checked(base, "GET", "/healthz", expect=200)
        checked(base, "GET", "/metrics", expect=401)
        checked(base, "POST", "/v1/plan", order(), expect=401)
        checked(base, "POST", "/v1/evaluate", {}, expect=401)
        checked(base, "POST", "/v1/jobs", {}, expect=401)
        for r in ("", "/plan", "/trajectories", "/report", "/pictures/top.png"):
            checked(base, "GET", "/v1/jobs/x" + r, expect=401)
        checked(base, "DELETE", "/v1/jobs/x", expect=401)
        checked(base, "POST", "/v1/plan", order(), headers={"Authorization": "Bearer t0k3n"}, expect=200)
    finally:
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=60)

    documented = {(route, m) for route, ops in spec["paths"].items() for m in ops if m != "parameters"}
    for route, m in sorted(documented):
        if not any(c[0] == route and c[1] == m for c in called):
            fail(f"{m.upper()} {route} was never called")
        for code in spec["paths"][route][m]["responses"]:
            if (route, m, code) not in called:
                print(f"note: {m.upper()} {route} {code} not exercised here")
    print(f"checked {len(called)} route/method/code combinations")


def check_kill9():
    data = os.path.join(work, "data")
    p, base = start(data, "--workers", "1")
    light = {"motion": False, "execute": False, "verify": False, "candidates": 1, "feedback_rounds": 0}
    accepted = []
    for k in range(12):
        # Every fourth job plans for about a second (PSO with a time budget): one is running when killed.
        opts = dict(light, seed=k + 1)
        if k % 4 == 1:
            opts.update(planner="pso", iterations=100000, particles=100, time_limit_s=1)
        code, _, raw = call(base, "POST", "/v1/jobs", {"order": order(), "options": opts})
        if code != 202:
            fail(f"job {k}: {code} {raw!r}")
            continue
        accepted.append(json.loads(raw)["id"])
    # Kill it while a slow job runs, after at least one job is done.
    running = None
    t0 = time.time()
    while time.time() - t0 < 60 and running is None:
        states = {jid: json.loads(call(base, "GET", f"/v1/jobs/{jid}")[2]) for jid in accepted}
        done_before = [jid for jid, j in states.items() if j["state"] == "done"]
        busy = [jid for jid, j in states.items() if j["state"] == "running"]
        if done_before and busy and busy[0] in accepted[1::4]:
            running = busy[0]
        else:
            time.sleep(0.01)
    p.send_signal(signal.SIGKILL)
    p.wait()
    if running is None:
        fail("no slow job was seen running with one done before it")
        return
    print(f"killed with job {running} running and {len(done_before)} done")

    p, base = start(data, "--workers", "1")
    try:
        for jid in accepted:
            code, _, raw = call(base, "GET", f"/v1/jobs/{jid}")
            if code != 200:
                fail(f"job {jid} accepted before the kill is missing after the restart: {code}")
                continue
            j = json.loads(raw)
            if jid in done_before:
                if j["state"] != "done":
                    fail(f"job {jid} was done, now {j['state']}")
                elif call(base, "GET", f"/v1/jobs/{jid}/plan")[0] != 200:
                    fail(f"job {jid}: its plan is gone")
            if jid == running and not ((j["note"] or "").startswith("re-queued") or j["state"] == "failed"):
                fail(f"the running job {jid} was neither re-queued nor failed with a reason: {j}")
        for jid in accepted:
            j = wait_job(base, jid, ("done", "failed", "cancelled"))
            if j and j["state"] != "done":
                fail(f"job {jid} ended {j['state']}: {j['error']}")
        r = json.loads(call(base, "GET", f"/v1/jobs/{running}")[2])
        if r["attempts"] != 2:
            fail(f"the job running at the kill should have been started twice: {r}")
    finally:
        p.send_signal(signal.SIGTERM)
        rc = p.wait(timeout=60)
    if rc != 0:
        fail(f"SIGTERM: exit code {rc}")
    print(f"{len(accepted)} jobs accepted, all present and done after kill -9 and a restart")


{"openapi": check_openapi, "kill9": check_kill9}[mode]()
if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
