#!/usr/bin/env python3
"""clang-tidy over the project's translation units, in parallel, with a cache of clean results.

Usage: tidy.py BUILD_DIR SOURCE_ROOT CLANG_TIDY JOBS CACHE_DIR LOG

Checks every file of BUILD_DIR/compile_commands.json under SOURCE_ROOT/{generator,runtime,tests}
with CLANG_TIDY (the configuration is the .clang-tidy files of the source tree), JOBS at a time,
largest first. A file is skipped when CACHE_DIR holds a clean result for its key: the SHA-256 of
the clang-tidy version, every .clang-tidy file, the file's compile command and its preprocessed
text with comments (`-E -C`: every header it includes, and its NOLINT comments). A file with a
finding is never cached. Prints one line per finding file and a summary; exits 1 on any finding.
"""
import concurrent.futures
import hashlib
import json
import os
import pathlib
import re
import shlex
import subprocess
import sys
import time


def preprocess_command(entry):
    """The entry's compile command with -E -C in place of -c and the output to stdout."""
    args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a == "-c":
            continue
        out.append(a)
    return out + ["-E", "-C", "-o", "-"]


def main():
    build, root, tidy, jobs, cache, log = sys.argv[1:7]
    jobs = int(jobs)
    root = pathlib.Path(root).resolve()
    cache = pathlib.Path(cache)
    cache.mkdir(parents=True, exist_ok=True)
    own = re.compile("^" + re.escape(str(root)) + "/(generator|runtime|tests)/")
    entries = [e for e in json.load(open(pathlib.Path(build) / "compile_commands.json"))
               if own.match(str(pathlib.Path(e["directory"], e["file"]).resolve()))]
    version = subprocess.run([tidy, "--version"], capture_output=True, text=True,
                             check=True).stdout
    configs = [root / ".clang-tidy"] + sorted(
        p for d in ("generator", "runtime", "tests") for p in (root / d).glob("**/.clang-tidy"))
    config = "".join(str(p) + p.read_text() for p in configs if p.exists())

    def key(entry):
        pre = subprocess.run(preprocess_command(entry), cwd=entry["directory"],
                             capture_output=True, check=True).stdout
        h = hashlib.sha256()
        for part in (version.encode(), config.encode(), json.dumps(entry).encode(), pre):
            h.update(hashlib.sha256(part).digest())
        return h.hexdigest(), len(pre)

    start = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        keys = list(pool.map(key, entries))
    todo = [(e, k, size) for e, (k, size) in zip(entries, keys) if not (cache / k).exists()]
    todo.sort(key=lambda t: -t[2])  # the largest first: the shortest tail
    hashed = time.monotonic() - start

    def check(item):
        entry, k, _ = item
        path = str(pathlib.Path(entry["directory"], entry["file"]).resolve())
        r = subprocess.run([tidy, "-p", build, "--quiet", path], capture_output=True, text=True)
        clean = r.returncode == 0
        if clean:
            (cache / k).touch()
        return path, clean, r.stdout + r.stderr

    findings = []
    with open(log, "w") as out, concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        for path, clean, text in pool.map(check, todo):
            out.write(f"== {path}: {'clean' if clean else 'FINDINGS'}\n{text}\n")
            if not clean:
                findings.append(path)
                print(f"tidy: {path}:", file=sys.stderr)
                for line in text.splitlines():
                    if "warning:" in line or "error:" in line:
                        print("  " + line, file=sys.stderr)
    print(f"tidy: {len(entries)} files, {len(entries) - len(todo)} clean in the cache "
          f"({cache}), {len(todo)} analysed, {len(findings)} with findings; "
          f"{hashed:.0f} s to hash, {time.monotonic() - start:.0f} s in all")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
