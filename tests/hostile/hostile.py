#!/usr/bin/env python3
"""Runs the hostile cases of cases.py against a whitted binary.

  python3 tests/hostile/hostile.py --whitted BIN [--filter REGEX] [--list] [--keep DIR]
                                   [--no-memory-cap] [--markdown] [--jobs N]

Each case gets a fresh directory, its generated inputs, and one run of BIN there, in
its own process group, under a 1 GiB address-space cap and a 10 s wall clock; then
the exit code, the messages and the case's invariants are checked. Exit 0 iff every
selected case passes."""

from __future__ import annotations

import argparse
import concurrent.futures
import fnmatch
import os
import re
import select
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
from cases import CASES, Case, Run, is_exr, is_png  # noqa: E402

TIMEOUT = 10.0
MEMORY_CAP = 1 << 30
KEEP_BYTES = 64 << 10  # of each output stream: the first and the last this many
SANITIZER = ["ERROR: AddressSanitizer", "runtime error:", "ERROR: LeakSanitizer"]

# Runs in the child between fork and the binary: limits, signal dispositions, exec.
LAUNCHER = """
import os, resource, signal, sys
cap, fsize = int(sys.argv[1]), int(sys.argv[2])
if cap:
    resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
if fsize:
    resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
signal.signal(signal.SIGPIPE, signal.SIG_DFL)
signal.signal(signal.SIGXFSZ, signal.SIG_IGN if fsize else signal.SIG_DFL)
try:
    os.execv(sys.argv[3], sys.argv[3:])
except OSError as e:
    sys.exit(f"cannot run {sys.argv[3]}: {e}")
"""


class Stream(threading.Thread):
    """Reads a pipe to its end, keeping its head and tail (a flood fills no memory)."""

    def __init__(self, pipe):
        super().__init__(daemon=True)
        self.pipe, self.head, self.tail, self.dropped = pipe, b"", b"", False
        self.start()

    def run(self):
        while chunk := self.pipe.read1(1 << 16):
            if len(self.head) < KEEP_BYTES:
                self.head += chunk
            else:
                self.tail = (self.tail + chunk)[-KEEP_BYTES:]
                self.dropped = True

    def text(self) -> str:
        join = "\n[...]\n" if self.dropped else ""
        return (self.head + join.encode() + self.tail).decode("utf-8", "replace")


class Drain(threading.Thread):
    """Keeps a FIFO open for reading while the binary runs and collects what comes."""

    def __init__(self, path: Path):
        super().__init__(daemon=True)
        self.fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        self.data, self.stop = b"", threading.Event()
        self.start()

    def run(self):
        while True:
            stopping = self.stop.is_set()
            if select.select([self.fd], [], [], 0.05)[0]:
                try:
                    chunk = os.read(self.fd, 1 << 16)
                except BlockingIOError:
                    chunk = b""
                self.data = (self.data + chunk)[: 1 << 20]
                if chunk:
                    continue
                time.sleep(0.01)  # no writer yet, or it closed
            if stopping:
                break
        os.close(self.fd)

    def finish(self) -> bytes:
        self.stop.set()
        self.join()
        return self.data


def kind(path: Path) -> str:
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return "missing"
    for test, name in [
        (stat.S_ISLNK, "symlink"),
        (stat.S_ISFIFO, "fifo"),
        (stat.S_ISCHR, "char device"),
        (stat.S_ISBLK, "block device"),
        (stat.S_ISDIR, "directory"),
        (stat.S_ISREG, "regular file"),
    ]:
        if test(mode):
            return name
    return "socket"


def temporaries(root: Path) -> set[str]:
    """Hidden temporary files (.NAME.tmp...) anywhere under root."""
    found = set()
    for folder, _, names in os.walk(root):
        for n in names:
            if fnmatch.fnmatch(n, ".*.tmp*"):
                found.add(os.path.relpath(os.path.join(folder, n), root))
    return found


def stragglers(pgid: int, root: Path) -> list[int]:
    """Live processes of the run's group, or working in its directory."""
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            if fields[0] == "Z":
                continue
            if int(fields[2]) == pgid:
                pids.append(int(entry))
            elif Path(os.readlink(f"/proc/{entry}/cwd")).is_relative_to(root):
                pids.append(int(entry))
        except (OSError, IndexError, ValueError):
            continue
    return pids


def has_handler(pid: int, sig: int, launcher: str) -> bool:
    """Whether `pid` runs the binary (not the launcher) and catches `sig`."""
    try:
        if os.readlink(f"/proc/{pid}/exe") == launcher:
            return False
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("SigCgt:"):
                return bool(int(line.split()[1], 16) & (1 << (sig - 1)))
    except OSError:
        pass
    return False


def matches(text: str, wanted) -> bool:
    options = wanted if isinstance(wanted, tuple) else (wanted,)
    return any(w.lower() in text.lower() for w in options)


def describe(wanted) -> str:
    return " or ".join(map(repr, wanted)) if isinstance(wanted, tuple) else repr(wanted)


def launch(case: Case, whitted: str, root: Path, memory_cap: bool):
    """Runs the binary once for `case` in `root`: (Run, what went wrong, FIFO bytes)."""
    drain = Drain(root / case.drain) if case.drain else None
    argv = [sys.executable, "-c", LAUNCHER, str(MEMORY_CAP if memory_cap else 0)]
    argv += [str(case.fsize), whitted, *case.argv]
    start = time.monotonic()
    proc = subprocess.Popen(
        argv,
        cwd=root,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group, killed as one
    )
    out, err = Stream(proc.stdout), Stream(proc.stderr)
    problems, sent = [], None
    if case.interrupt:
        python = os.path.realpath(sys.executable)
        while proc.poll() is None and time.monotonic() - start < TIMEOUT:
            ready = not case.interrupt_when or (root / case.interrupt_when).exists()
            if ready and has_handler(proc.pid, case.interrupt, python):
                sent = time.monotonic()
                os.kill(proc.pid, case.interrupt)
                break
            time.sleep(0.005)
        if sent is None:
            problems.append(f"never caught {signal.Signals(case.interrupt).name}")
    try:
        code = proc.wait(timeout=max(0.0, TIMEOUT - (time.monotonic() - start)))
    except subprocess.TimeoutExpired:
        kill_group(proc.pid)
        code = proc.wait()
        problems.append(f"did not finish in {TIMEOUT:.0f} s")
    end = time.monotonic()
    if sent is not None and end - sent > case.interrupt_latency:
        limit = case.interrupt_latency
        problems.append(f"exited {end - sent:.2f} s after the signal (> {limit} s)")
    for _ in range(60):  # a child may take a moment to die with its parent (ASan: longer)
        if not (left := stragglers(proc.pid, root)):
            break
        time.sleep(0.05)
    if left:
        problems.append(f"left {len(left)} process(es) running")
        for pid in left:
            kill(pid)
    out.join(2)
    err.join(2)
    drained = drain.finish() if drain else b""
    if code < 0 and -code != case.interrupt and not problems:
        problems.append(f"killed by {signal.Signals(-code).name}")
    code = 128 - code if code < 0 else code  # as a shell reports it
    return Run(code, out.text(), err.text(), end - start), problems, drained


def kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def verify(case: Case, root: Path, run: Run, before: dict, drained: bytes) -> list:
    """What differs from what the case expects after `run` (but the exit code)."""
    problems = []
    text = run.stderr + (run.stdout if case.messages_anywhere else "")
    for wanted in case.stderr:
        if not matches(text, wanted):
            problems.append(f"no {describe(wanted)} in the messages")
    for wanted in case.stdout:
        if not matches(run.stdout, wanted):
            problems.append(f"no {describe(wanted)} on stdout")
    for marker in SANITIZER:
        if marker.lower() in run.stderr.lower():
            problems.append(f"sanitizer report ({marker})")
    for p in case.same_type:
        if (now := kind(root / p)) != before["types"][p]:
            problems.append(f"{p} was a {before['types'][p]}, is a {now}")
    for p in case.same_bytes:
        if kind(root / p) == "missing":
            problems.append(f"{p} was removed")
        elif (root / p).read_bytes() != before["bytes"][p]:
            problems.append(f"{p} was changed")
    for p in case.changed:
        if (root / p).exists() and (root / p).read_bytes() == before["bytes"][p]:
            problems.append(f"{p} was not replaced")
    for p, what in case.exists.items():
        problems += check_exists(root / p, p, what)
    for p in case.absent:
        if os.path.lexists(root / p):
            problems.append(f"{p} exists")
    for p, wanted in case.contains.items():
        f = root / p
        if f.is_file() and not matches(f.read_text(errors="replace"), wanted):
            problems.append(f"no {describe(wanted)} in {p}")
    if left := sorted(temporaries(root) - before["temporaries"]):
        problems.append(f"temporary file left: {', '.join(left)}")
    if case.drain and not drained.startswith(case.drained_starts):
        problems.append(f"the FIFO reader got {drained[:40]!r}")
    if case.check and (msg := case.check(root, run)):
        problems.append(msg)
    return problems


def run_case(
    case: Case, whitted: str, root: Path, memory_cap: bool, keep: bool
) -> tuple[bool, str]:
    """Runs one case in the empty directory `root`: (passed, the line to print). With
    `keep`, its output goes to ROOT.stdout and ROOT.stderr beside the directory."""
    try:
        case.create(root, whitted)
    except Exception as e:  # a setup that cannot be done is a failure, never a skip
        return False, f"  0.00s  setup: {e}"
    before = {
        "types": {p: kind(root / p) for p in case.same_type},
        "bytes": {p: (root / p).read_bytes() for p in case.same_bytes + case.changed},
        # temporaries the case made on purpose, and says it expects to stay
        "temporaries": temporaries(root) & set(case.same_bytes + list(case.exists)),
    }
    run, problems, drained = launch(case, whitted, root, memory_cap)
    if keep:
        root.with_name(root.name + ".stdout").write_text(run.stdout)
        root.with_name(root.name + ".stderr").write_text(run.stderr)
    expected = case.exit if isinstance(case.exit, tuple) else (case.exit,)
    ended = not any(p.startswith(("did not finish", "killed by")) for p in problems)
    if ended and run.code not in expected:
        problems.append(f"exit {run.code}, expected {' or '.join(map(str, expected))}")
    problems += verify(case, root, run, before, drained)
    if not problems:
        return True, f"{run.seconds:6.2f}s"
    tail = [line for line in run.stderr.splitlines() if line.strip()][-3:]
    detail = "; ".join(problems)
    detail += "".join(f"\n        stderr: {line[:300]}" for line in tail)
    return False, f"{run.seconds:6.2f}s  {detail}"


def check_exists(path: Path, name: str, what: str) -> list[str]:
    if not path.exists():
        return [f"{name} missing"]
    if what == "dir":
        return [] if path.is_dir() else [f"{name} is not a directory"]
    if not path.is_file():
        return [f"{name} is not a regular file"]
    if what == "png" and not is_png(path.read_bytes()):
        return [f"{name} is not a complete PNG"]
    if what == "exr" and not is_exr(path.read_bytes()):
        return [f"{name} is not an EXR"]
    return []


def quoted(wanted) -> str:
    options = wanted if isinstance(wanted, tuple) else (wanted,)
    return " or ".join(f"`{w}`" for w in options)


def markdown(cases: list[Case]) -> str:
    rows = ["| case | attack | exit | expected message |", "|---|---|---|---|"]
    for c in cases:
        code = c.exit if isinstance(c.exit, int) else " or ".join(map(str, c.exit))
        said = [quoted(m) for m in c.stderr + c.stdout]
        said += [f"{quoted(m)} in {f}" for f, m in c.contains.items()]
        attack = c.attack.replace("|", "\\|") + (" (as root)" if c.needs_root else "")
        rows.append(f"| `{c.name}` | {attack} | {code} | {', '.join(said) or '—'} |")
    return "\n".join(rows)


def main() -> int:
    global TIMEOUT
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--whitted", help="the binary to attack")
    ap.add_argument("--filter", default="", help="run the cases whose name matches")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("--keep", help="leave each case's directory under this one")
    ap.add_argument(
        "--no-memory-cap", action="store_true", help="no RLIMIT_AS (ASan builds)"
    )
    ap.add_argument("--markdown", action="store_true", help="print the table of cases")
    ap.add_argument("--jobs", type=int, default=2, help="cases at once (default 2)")
    ap.add_argument(
        "--timeout",
        type=float,
        default=TIMEOUT,
        help=f"seconds per case (default {TIMEOUT:.0f}; sanitizer builds need more)",
    )
    args = ap.parse_args()
    TIMEOUT = args.timeout

    cases = [c for c in CASES if re.search(args.filter, c.name)]
    if args.list:
        for c in cases:
            print(f"{c.name:36} {c.attack}{' [root]' if c.needs_root else ''}")
        return 0
    if args.markdown:
        print(markdown(cases))
        return 0
    if not args.whitted:
        ap.error("--whitted BIN is required")

    if not os.access(args.whitted, os.X_OK):
        ap.error(f"{args.whitted}: not an executable file")
    work = Path(tempfile.mkdtemp(prefix="whitted-hostile-")).resolve()
    # A copy, so that a rebuild during the run cannot swap the binary under us.
    whitted = str(work / "whitted")
    shutil.copy2(args.whitted, whitted)
    keep = Path(args.keep).resolve() if args.keep else None

    def one(case: Case) -> tuple[bool, str]:
        root = (keep or work) / case.name
        if root.exists():
            shutil.rmtree(root)
        root.mkdir(parents=True)
        try:
            return run_case(case, whitted, root, not args.no_memory_cap, bool(keep))
        finally:
            if not keep:
                shutil.rmtree(root, ignore_errors=True)

    start, failed = time.monotonic(), []
    with concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as pool:
        for case, (ok, detail) in zip(cases, pool.map(one, cases)):
            print(f"{'PASS' if ok else 'FAIL'}  {case.name:36} {detail}", flush=True)
            if not ok:
                failed.append(case.name)
    shutil.rmtree(work, ignore_errors=True)
    total = time.monotonic() - start
    print(f"\n{len(cases) - len(failed)} passed, {len(failed)} failed of {len(cases)}")
    print(f"({total:.1f} s)" + (": " + " ".join(failed) if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
