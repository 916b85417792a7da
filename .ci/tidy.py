#!/usr/bin/env python3
"""clang-tidy over the project's translation units, in parallel, with a cache of clean results.

Usage: tidy.py BUILD_DIR SOURCE_ROOT CLANG_TIDY JOBS CACHE_DIR LOG

Checks every file of BUILD_DIR/compile_commands.json under SOURCE_ROOT/{generator,runtime,tests}
with CLANG_TIDY (the configuration is the .clang-tidy files of the source tree), JOBS at a time,
largest first. A file is skipped when CACHE_DIR holds a clean result for its key: the SHA-256 of
the clang-tidy version, every .clang-tidy file, the extra arguments, the file's compile command
and the text of every file its preprocessing reads (the source and every header it includes,
with their comments and so their NOLINTs). Which files those are comes from the build's own
dependency record (Ninja's `ninja -t deps`, written by the compiler as it built the file);
without one (another generator, an unbuilt file) the key hashes the preprocessed text (`-E -C`)
instead. A file with a finding is never cached. Prints one line per finding and a summary;
exits 1 on any finding.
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


# Two warnings of clang 22's compiler about third-party code under the build's flags, which the
# build itself (GCC 12, -Wall -Wextra -Wpedantic -Werror) still applies to Remora's code:
# libstdc++ 12's std::stable_sort calls std::get_temporary_buffer, which it marks deprecated in
# C++17, and clang 22 reports that use inside the system header; Google Test's and Google
# Benchmark's registration macros use __COUNTER__, which clang 22's -Wpedantic calls a C2y
# extension. And the GCC-only warning flag the AVX-512 programs' commands carry
# (remora_simd_avx512_warnings), which clang does not know.
EXTRA_ARGUMENTS = ["--extra-arg=-Wno-deprecated-declarations", "--extra-arg=-Wno-c2y-extensions",
                   "--extra-arg=-Wno-unknown-warning-option"]


def arguments(entry):
    """The entry's compile command as a list of arguments."""
    return entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])


def source_of(entry):
    """The entry's source file, as an absolute path."""
    return str(pathlib.Path(entry["directory"], entry["file"]).resolve())


def preprocess_command(entry):
    """The entry's compile command with -E -C in place of -c and the output to stdout."""
    out, skip = [], False
    for a in arguments(entry):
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


def object_of(entry):
    """The object file an entry's command writes (its -o argument)."""
    args = arguments(entry)
    return args[args.index("-o") + 1] if "-o" in args else None


def ninja_deps(build):
    """{object: [every file its compilation read]} from `ninja -t deps`; {} without Ninja."""
    try:
        text = subprocess.run(["ninja", "-C", build, "-t", "deps"], capture_output=True,
                              text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return {}
    deps, current = {}, None
    for line in text.splitlines():
        if not line.strip():
            current = None
        elif not line.startswith(" "):
            target, _, status = line.partition(": #deps")
            current = [] if status.rstrip().endswith("(VALID)") else None
            if current is not None:
                deps[target] = current
        elif current is not None:
            current.append(line.strip())
    return deps


def main():
    build, root, tidy, jobs, cache, log = sys.argv[1:7]
    jobs = int(jobs)
    root = pathlib.Path(root).resolve()
    cache = pathlib.Path(cache)
    cache.mkdir(parents=True, exist_ok=True)
    own = re.compile("^" + re.escape(str(root)) + "/(generator|runtime|tests)/")
    entries = [e for e in json.load(open(pathlib.Path(build) / "compile_commands.json"))
               if own.match(source_of(e))]
    version = subprocess.run([tidy, "--version"], capture_output=True, text=True,
                             check=True).stdout
    configs = [root / ".clang-tidy"] + sorted(
        p for d in ("generator", "runtime", "tests") for p in (root / d).glob("**/.clang-tidy"))
    config = "".join(str(p) + p.read_text() for p in configs if p.exists())

    deps = ninja_deps(build)
    contents = {}  # path: SHA-256 of the file's text, read once for every translation unit

    def digest(path):
        if path not in contents:
            contents[path] = hashlib.sha256(pathlib.Path(path).read_bytes()).digest()
        return contents[path]

    def inputs(entry):
        """The digests of what the entry's preprocessing reads and their size, or None."""
        files = deps.get(object_of(entry) or "")
        if not files:
            return None
        try:
            paths = [str(pathlib.Path(build, f)) for f in files]
            return b"".join(path.encode() + digest(path) for path in paths), sum(
                os.path.getsize(path) for path in paths)
        except OSError:  # a file the record names is gone: preprocess instead
            return None

    def key(entry):
        known = inputs(entry)
        if known is None:
            text = subprocess.run(preprocess_command(entry), cwd=entry["directory"],
                                  capture_output=True, check=True).stdout
            known = text, len(text)
        h = hashlib.sha256()
        for part in (version.encode(), config.encode(), " ".join(EXTRA_ARGUMENTS).encode(),
                     json.dumps(entry).encode(), known[0]):
            h.update(hashlib.sha256(part).digest())
        return h.hexdigest(), known[1]

    start = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        keys = list(pool.map(key, entries))
    todo = [(e, k, size) for e, (k, size) in zip(entries, keys) if not (cache / k).exists()]
    todo.sort(key=lambda t: -t[2])  # the largest first: the shortest tail
    hashed = time.monotonic() - start

    def check(item):
        entry, k, _ = item
        path = source_of(entry)
        began = time.monotonic()
        r = subprocess.run([tidy, "-p", build, "--quiet", *EXTRA_ARGUMENTS, path], capture_output=True,
                           text=True)
        clean = r.returncode == 0
        if clean:
            (cache / k).touch()
        return path, clean, r.stdout + r.stderr, time.monotonic() - began

    findings = []
    with open(log, "w") as out, concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        for path, clean, text, seconds in pool.map(check, todo):
            out.write(f"== {path}: {'clean' if clean else 'FINDINGS'} in {seconds:.1f} s\n{text}\n")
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
