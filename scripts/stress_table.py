#!/usr/bin/env python3
"""Rewrites the results table of docs/numerics.md (between its BEGIN/END
markers) from `whitted stress --json` files: the default build's value, the
native (-march=native, FMA on) build's value, the threshold and the verdict.
usage: stress_table.py DOC DEFAULT.json[,MORE.json] NATIVE.json[,MORE.json]"""
import json
import sys

BEGIN = "<!-- BEGIN stress table (scripts/stress.sh) -->"
END = "<!-- END stress table -->"


def number(v):
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return f"{v:.3g}"


def esc(text):
    return text.replace("|", "\\|")


def load(paths):
    """One or more JSON files (comma-separated) of the same build, merged in
    order: a test a later file ran replaces that test's rows from earlier ones
    (a re-run of a few tests on top of a whole-suite run)."""
    merged = None
    for path in paths.split(","):
        doc = json.load(open(path))
        if merged is None:
            merged = doc
        else:
            if doc.get("software") and doc["software"] not in merged["software"]:
                merged["software"] += " + " + doc["software"]
            rerun = {t["id"] for t in doc["tests"]}
            merged["tests"] = [t for t in merged["tests"] if t["id"] not in rerun] + doc["tests"]
            merged["rows"] = [r for r in merged["rows"] if r["test"] not in rerun] + doc["rows"]
    order = {f"N{i}": i for i in range(1, 19)}
    merged["tests"].sort(key=lambda t: order.get(t["id"], 99))
    merged["rows"].sort(key=lambda r: order.get(r["test"], 99))  # stable: keeps row order
    return merged


def main():
    doc_path, default_json, native_json = sys.argv[1:4]
    default = load(default_json)
    native = load(native_json)
    native_rows = {(r["test"], r["variant"], r["structure"], r["metric"]): r for r in native["rows"]}
    lines = [
        f"Size `{default['size']}`; {default['software']}. "
        "`fail*` marks a baseline row over its threshold (reported, not required); "
        "`FAIL` would be a robust-path row.",
        "",
        "| test | variant | structure | metric | default build | native build | threshold | result | detail |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in default["rows"]:
        key = (r["test"], r["variant"], r["structure"], r["metric"])
        n = native_rows.get(key)
        both_pass = r["pass"] and (n is None or n["pass"])
        verdict = "PASS" if both_pass else ("FAIL" if r["required"] else "fail*")
        lines.append(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                r["test"], r["variant"], r["structure"], esc(r["metric"]), number(r["measured"]),
                number(n["measured"]) if n else "-", number(r["threshold"]), verdict,
                esc(r["detail"])))
    # Tests only the native file has (not run in the default build this time).
    default_keys = {(r["test"], r["variant"], r["structure"], r["metric"]) for r in default["rows"]}
    for r in native["rows"]:
        key = (r["test"], r["variant"], r["structure"], r["metric"])
        if key in default_keys or any(d["test"] == r["test"] for d in default["rows"]):
            continue
        verdict = "PASS" if r["pass"] else ("FAIL" if r["required"] else "fail*")
        lines.append(
            "| {} | {} | {} | {} | - | {} | {} | {} | {} |".format(
                r["test"], r["variant"], r["structure"], esc(r["metric"]), number(r["measured"]),
                number(r["threshold"]), verdict, esc(r["detail"])))
    seconds = {t["id"]: t["seconds"] for t in default["tests"]}
    lines += ["", "Seconds per test (default build): " +
              ", ".join(f"{k} {v:.1f}" for k, v in seconds.items()) + "."]
    doc = open(doc_path).read()
    start, end = doc.index(BEGIN) + len(BEGIN), doc.index(END)
    open(doc_path, "w").write(doc[:start] + "\n" + "\n".join(lines) + "\n" + doc[end:])


if __name__ == "__main__":
    main()
