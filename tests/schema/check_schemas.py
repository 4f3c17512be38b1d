#!/usr/bin/python3
"""Keeps schemas/order.schema.json and schemas/plan.schema.json honest.

Every bundled order must satisfy the order schema and be accepted by robopack; every bad
order that the schema can express must be rejected by both; plans and metrics that robopack
writes must satisfy the plan schema.

usage: check_schemas.py SOURCE_DIR ROBOPACK_EXE WORK_DIR
"""
import glob
import json
import os
import subprocess
import sys

import jsonschema

src, exe, work = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
order_schema = json.load(open(os.path.join(src, "schemas/order.schema.json")))
plan_schema = json.load(open(os.path.join(src, "schemas/plan.schema.json")))
jsonschema.Draft202012Validator.check_schema(order_schema)
jsonschema.Draft202012Validator.check_schema(plan_schema)
order_v = jsonschema.Draft202012Validator(order_schema)
plan_v = jsonschema.Draft202012Validator(plan_schema)
failures = []
checked = 0


def fail(msg):
    failures.append(msg)
    print("FAIL:", msg)


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True)


# 1. Bundled orders: valid by the schema, accepted by robopack, and their plans valid too.
orders = sorted(glob.glob(os.path.join(src, "examples/**/*.json"), recursive=True))
orders = [o for o in orders if (lambda d: isinstance(d, dict) and d.get("format") == "robopack.order/1")(json.load(open(o)))]
# The external orders (examples/external/, not robopack's format) as `import-order` converts them.
for name in ("order_0100.json", "order_0150.json", "order_0199.json"):
    converted = os.path.join(work, "external-" + name)
    r = run("import-order", os.path.join(src, "examples/external", name), "-o", converted)
    if r.returncode != 0:
        fail(f"robopack import-order {name} failed: {r.stderr.strip()}")
    else:
        orders.append(converted)
if len(orders) < 10:
    fail(f"expected the paper order and 9 simulation orders, found {len(orders)}")
for path in orders:
    checked += 1
    errs = list(order_v.iter_errors(json.load(open(path))))
    if errs:
        fail(f"{path}: schema rejects a bundled order: {errs[0].message}")
    plan = os.path.join(work, os.path.basename(path).replace(".json", ".plan.json"))
    r = run("plan", path, "-o", plan, "--quiet")
    if r.returncode != 0:
        fail(f"robopack plan {path} failed: {r.stderr.strip()}")
        continue
    errs = list(plan_v.iter_errors(json.load(open(plan))))
    if errs:
        fail(f"{plan}: plan schema rejects robopack's plan: {errs[0].message} at {list(errs[0].path)}")
    r = run("evaluate", path, plan, "--json")
    if r.returncode != 0:
        fail(f"robopack evaluate {path} failed: {r.stderr.strip()}")
        continue
    metrics_schema = dict(plan_schema["properties"]["metrics"])
    metrics_schema["$defs"] = plan_schema["$defs"]
    errs = list(jsonschema.Draft202012Validator(metrics_schema).iter_errors(json.loads(r.stdout)))
    if errs:
        fail(f"evaluate --json of {path} breaks the metrics schema: {errs[0].message}")

# 2. Bad orders: robopack rejects all; the schema rejects those it can express.
bad_dir = os.path.join(src, "tests/data/bad-orders")
for case in json.load(open(os.path.join(bad_dir, "cases.json"))):
    checked += 1
    path = os.path.join(bad_dir, case["file"])
    try:
        doc = json.load(open(path))
        schema_ok = order_v.is_valid(doc)
    except json.JSONDecodeError:
        schema_ok = False
    if case["schema_rejects"] and schema_ok:
        fail(f"{path}: the schema accepts a bad order")
    if not case["schema_rejects"] and not schema_ok:
        fail(f"{path}: the schema rejects an order that only robopack's checks should catch")
    out = os.path.join(work, "bad.plan.json")
    if os.path.exists(out):
        os.remove(out)
    r = run("plan", path, "-o", out, "--quiet")
    if r.returncode == 0:
        fail(f"{path}: robopack accepted a bad order")
    if os.path.exists(out):
        fail(f"{path}: robopack wrote a plan for a bad order")

print(f"{checked - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
