#!/usr/bin/env python3
"""Hostile-input sweep of the real `mien`: every command and file kind, and `mien serve`.

    tests/hostile/sweep.py --mien build/ci/mien [--work DIR] [--jobs 2] [--only SUBSTRING] [--no-serve]

Makes the corpus (tests/hostile/corpus.py) in --work, runs each case under a timeout and an
address-space limit, and classifies what happened:

    crash     the process died of a signal
    hang      it ran past its timeout
    memory    it took more than 1 GiB of resident memory, or ran out of its address space
    accepted  a bad input exited 0 (silent acceptance)
    exit      a bad input exited with a code other than 2
    wording   the last line on stderr is not `mien: [PLACE: ]module::function(): what, expected X
              but got Y` (or `...(): cannot ...`), does not name the file or field, or carries a
              library's own text
    control   a good input (each kind has one) did not exit 0

`mien serve` is attacked over a real socket and over --stdio (tests/hostile/serve_abuse.py).
Prints the cases tried per kind and the findings per class; exits 1 when there is any finding.
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import corpus  # noqa: E402

RSS_LIMIT = 1 << 30  # bytes of resident memory a bad input may cost
AS_LIMIT = 8 << 30  # address space (llvmpipe and ffmpeg reserve more than they use)
LEAKS = ("vector::", "json.exception", "yaml-cpp", "YAML::", "basic_string", "stoi", "stod", "stoul",
         "what():", "terminate called", "internal error", "std::", "bad_alloc", "tinygltf",
         "Run with --help", "The following argument", "_M_")


def limit_child() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (AS_LIMIT, AS_LIMIT))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def run(mien: str, args: list[str], env: dict[str, str], timeout: float, stdin: bytes | None = None):
    """(status, stdout, stderr, max RSS bytes, seconds); status 'hang' or a return code (-N: signal N)."""
    full_env = dict(os.environ, **env)
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.monotonic()
        process = subprocess.Popen([mien, *args], stdout=out, stderr=err,
                                   stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
                                   env=full_env, preexec_fn=limit_child, start_new_session=True)
        timed_out = threading.Event()

        def kill():
            timed_out.set()
            try:
                os.killpg(process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

        timer = threading.Timer(timeout, kill)
        timer.start()
        if stdin is not None:
            try:
                process.stdin.write(stdin)
                process.stdin.close()
            except BrokenPipeError:
                pass
        _, status, usage = os.wait4(process.pid, 0)
        timer.cancel()
        process.returncode = os.waitstatus_to_exitcode(status)
        seconds = time.monotonic() - start
        out.seek(0)
        err.seek(0)
        return ("hang" if timed_out.is_set() else process.returncode, out.read(), err.read(),
                usage.ru_maxrss * 1024, seconds)


def classify(case: corpus.Case, status, stderr: bytes, rss: int) -> tuple[str, str]:
    """(class, detail); class '' when the case behaved."""
    text = stderr.decode("utf-8", "replace")
    lines = [line for line in text.splitlines() if line.strip()]
    last = lines[-1] if lines else ""
    if status == "hang":
        return "hang", f"killed after {case.timeout:g} s"
    if status < 0:
        return "crash", f"signal {-status} ({signal.Signals(-status).name}); stderr: {last[:300]}"
    if rss > RSS_LIMIT or "out of memory" in text:
        return "memory", f"{rss / 2**20:.0f} MiB resident; exit {status}; {last[:300]}"
    if case.expect_ok:
        return ("", "") if status == 0 else ("control", f"exit {status}: {last[:400]}")
    if status == 0:
        return "accepted", "exit 0 on a bad input"
    if status != 2:
        return "exit", f"exit {status}: {last[:400]}"
    problems = []
    if not last.startswith("mien: "):
        problems.append("no `mien: ` line")
    worded = (" expected " in last and " but got " in last) or "(): cannot " in last
    if not worded:
        problems.append("not in the one wording")
    for name in case.names:
        # An option may be named as the field it sets: --rate as "rate", --fps as "frame rate".
        names = [name] + ([name.lstrip("-"), name.lstrip("-").replace("fps", "frame rate")] if name.startswith("-") else [])
        if name and not any(n in last for n in names):
            problems.append(f"does not name {name!r}")
    for leak in LEAKS:
        if leak in last:
            problems.append(f"library text {leak!r}")
    return ("wording", "; ".join(problems) + f": {last[:500]}") if problems else ("", "")


def dumps_of(mien: str) -> dict[str, str]:
    result = {}
    for kind in ("behaviour", "serve", "influence-overrides"):
        result[kind] = subprocess.run([mien, "config", "dump", kind], check=True, capture_output=True,
                                      text=True).stdout
    with tempfile.TemporaryDirectory() as folder:
        table = Path(folder) / "procedural.influence"
        subprocess.run([mien, "face", "influence", "procedural", "-o", str(table)], check=True, capture_output=True)
        result["influence-table"] = table.read_text()
    return result


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mien", required=True)
    parser.add_argument("--repo", default=str(Path(__file__).resolve().parents[2]))
    parser.add_argument("--work", default=None, help="scratch folder (default: a new temporary one, removed)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--only", default=None, help="run the cases whose kind contains this")
    parser.add_argument("--no-serve", action="store_true")
    parser.add_argument("--verbose", action="store_true", help="print every case's outcome")
    options = parser.parse_args()
    mien = str(Path(options.mien).resolve())
    work = Path(options.work) if options.work else Path(tempfile.mkdtemp(prefix="mien-hostile-"))
    if work.exists() and options.work:
        shutil.rmtree(work / "corpus", ignore_errors=True)
    work.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    tools = {"sox": shutil.which("sox") is not None}
    cases = corpus.build(Path(options.repo), work, dumps_of(mien), tools)
    if options.only:
        cases = [c for c in cases if options.only in c.kind]
    # Controls first (later cases may read what a control wrote), then the rest in parallel.
    env = {"MIEN_SHARED_DATA": os.environ.get("MIEN_SHARED_DATA", "")}
    results = []

    def one(case):
        status, _, err, rss, seconds = run(mien, case.args, {**env, **case.env}, case.timeout)
        return case, classify(case, status, err, rss), seconds

    controls = [c for c in cases if c.expect_ok]
    with concurrent.futures.ThreadPoolExecutor(options.jobs) as pool:
        results += list(pool.map(one, controls))
        results += list(pool.map(one, [c for c in cases if not c.expect_ok]))
    if not options.no_serve and (not options.only or "serve" in options.only):
        import serve_abuse

        results += serve_abuse.run_all(mien, work)

    tried = collections.Counter(case.kind.split(":")[0] for case, _, _ in results)
    findings = collections.Counter()
    known = []
    for case, (klass, detail), seconds in results:
        if klass and case.known:
            known.append(f"KNOWN {klass} [{case.kind}] {case.name}: {case.known}\n    {detail}")
        elif klass:
            findings[klass] += 1
            print(f"FINDING {klass} [{case.kind}] {case.name}: mien {' '.join(a[:80] for a in case.args)[:400]}\n    {detail}")
        elif options.verbose:
            print(f"ok [{case.kind}] {case.name} ({seconds:.2f} s)")
    print("\ninputs tried per kind:")
    for kind, count in sorted(tried.items()):
        print(f"  {kind:<16} {count}")
    print(f"  {'total':<16} {sum(tried.values())} ({sum(1 for c, _, _ in results if c.expect_ok)} of them good controls)")
    print("findings per class:")
    for klass in ("crash", "hang", "memory", "accepted", "exit", "wording", "control"):
        print(f"  {klass:<16} {findings[klass]}")
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    for line in known:
        print(line)
    print(f"known findings left (not failing the sweep): {len(known)}")
    print(f"sweep took {time.monotonic() - started:.1f} s of wall time, "
          f"{children.ru_utime + children.ru_stime:.1f} s of CPU in mien (user + system)")
    if not options.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
