#!/usr/bin/env python3
"""Where the sweep's time goes, by the solver's own inlined functions.

The kernels are inlined into one multiversioned symbol per CPU level, so `perf report` by
symbol sees a single function and by source line sees the standard library's arithmetic. This
script takes a `perf record` file, maps every sample in the chuteflow binary back through its
inlining chain (`addr2line -i`, with the release build's debug info) and charges it to the
innermost frame that lies in `src/solver/` outside the generic arithmetic helpers (`real.rs`,
`dispatch.rs`): the kernel function that did the work, then prints
the shares by term of the sweep (`TERMS`), by function and by source line.

    perf record -F 2000 -o bench.perf target/release/chuteflow bench --cells-x 1200 \
        --cells-y 360 --threads 1 --steps 300
    python3 scripts/kernel_profile.py bench.perf target/release/chuteflow

Hardware counters (cycles, instructions, cache misses) are not exposed to this VM's guest
(`perf stat -e cycles,instructions` reports them as not supported), so this is the sampling
profile of the cpu-clock event.
"""
import collections
import pathlib
import re
import subprocess
import sys


# Generic helpers (the precision's arithmetic, the CPU-level dispatch): charged to their caller.
HELPERS = re.compile(r"/src/solver/(real|dispatch)\.rs:")


# The terms of the sweep, by anchors in the kernel sources: each term runs from the line that
# holds its anchor text to the next anchor of the same file (found at run time, so the table
# follows edits; a missing anchor is an error). Lines before a file's first anchor: set-up.
TERMS = [
    ("kernel/flux.rs", "for f in 0..len {", "reconstruction: limited slopes, face states"),
    ("kernel/flux.rs", "let (hl2, nl2, tl2, hr2, nr2, tr2) = if MASKED", "wall mirror states"),
    ("kernel/flux.rs", "// Desingularised velocities", "desingularised face velocities"),
    ("kernel/flux.rs", "// Face velocities within the two cells' speeds", "face-velocity bound, sound speeds"),
    ("kernel/flux.rs", "// Static-face switch", "static-face switch"),
    ("kernel/flux.rs", "// Viscous stress", "viscous stresses (2.11)"),
    ("kernel/flux.rs", "let (pressure_l, pressure_r)", "the flux formula (KT / central-upwind)"),
    ("kernel/update.rs", "// Mass: conservative flux difference", "mass: stage 2 in f64 (compensated thickness)"),
    ("kernel/update.rs", "let h_raw = hs - lx", "mass: stage 1"),
    ("kernel/update.rs", "// Momentum without friction", "momentum: flux differences, gravity"),
    ("kernel/update.rs", "// Friction threshold", "friction law (2.5)-(2.10) and its projection"),
    ("kernel/update.rs", "// The stored thickness", "mass: stage 2 in f64 (compensated thickness)"),
    ("kernel/update.rs", "let (m_out, n_out) = (keep * mx", "momentum: store, Runge-Kutta average, activity"),
    ("kernel/update.rs", "// Velocities of the stored", "velocities and wave speeds of the new state"),
]
# Whole files charged to one term.
FILE_TERMS = {
    "kernel/limiter.rs": "reconstruction: limited slopes, face states",
    "kernel/friction.rs": "friction law (2.5)-(2.10) and its projection",
    "kernel/velocity.rs": "velocities and wave speeds of the new state",
}


def term_table(src):
    """file -> sorted [(first line, term)] from the anchors in `src` (the src/solver dir)."""
    table = collections.defaultdict(list)
    for file, anchor, term in TERMS:
        lines = open(f"{src}/{file}").read().splitlines()
        hits = [k + 1 for k, line in enumerate(lines) if anchor in line]
        if not hits:
            sys.exit(f"anchor {anchor!r} not found in {file}: update TERMS")
        table[file].append((hits[0], term))
    for rows in table.values():
        rows.sort()
    return table


def term_of(table, loc):
    file, _, line = loc.rpartition(":")
    if file in FILE_TERMS:
        return FILE_TERMS[file]
    rows = table.get(file)
    if not rows:
        return f"other solver code ({file.split('/')[-1]})"
    line = int(line) if line.isdigit() else 0
    found = f"{file.split('/')[-1]}: set-up, row reductions"
    for first, term in rows:
        if line >= first:
            found = term
    return found


def mapping(perf_data, binary):
    """(runtime start, file offset) of the binary's executable mapping."""
    out = subprocess.run(
        ["perf", "script", "-i", perf_data, "--show-mmap-events"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    pat = re.compile(r"\[(0x[0-9a-f]+)\((0x[0-9a-f]+)\) @ (0x[0-9a-f]+) .*\]: r-xp (\S+)")
    for line in out.splitlines():
        m = pat.search(line)
        if m and m.group(4).endswith(binary.split("/")[-1]):
            return int(m.group(1), 16), int(m.group(3), 16)
    sys.exit("no executable mapping of the binary in the perf data")


def samples(perf_data):
    out = subprocess.run(
        ["perf", "script", "-i", perf_data, "-F", "ip,dso"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    counts, total = collections.Counter(), 0
    for line in out.splitlines():
        parts = line.split()
        if len(parts) < 2:
            continue
        total += 1
        if "chuteflow" in parts[1]:
            counts[int(parts[0], 16)] += 1
    return counts, total


def chains(binary, addrs):
    """addr -> [(function, file:line)], innermost first."""
    text = "\n".join(hex(a) for a in addrs) + "\n"
    out = subprocess.run(
        ["addr2line", "-i", "-f", "-C", "-a", "-e", binary],
        input=text,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    result, cur, k = {}, None, 0
    while k < len(out):
        line = out[k]
        if line.startswith("0x"):
            cur = int(line, 16)
            result[cur] = []
            k += 1
            continue
        func, loc = line, out[k + 1] if k + 1 < len(out) else "?"
        result[cur].append((func, loc))
        k += 2
    return result


def short(func):
    func = re.sub(r"<[^<>]*>", "", re.sub(r"<[^<>]*>", "", func))
    return func.replace("chuteflow::solver::", "")


def main():
    perf_data, binary = sys.argv[1], sys.argv[2]
    start, offset = mapping(perf_data, binary)
    counts, total = samples(perf_data)
    addrs = {ip: ip - start + offset for ip in counts}
    info = chains(binary, sorted(set(addrs.values())))
    table = term_table(str(pathlib.Path(__file__).resolve().parent.parent / "src/solver"))
    by_func, by_line, by_term = collections.Counter(), collections.Counter(), collections.Counter()
    for ip, n in counts.items():
        frames = info.get(addrs[ip], [])
        mine = [(f, l) for f, l in frames if "/src/solver/" in l and not HELPERS.search(l)]
        if mine:
            func, loc = mine[0]
            by_func[short(func)] += n
            line = loc.split("/src/")[-1].split(" ")[0]
            by_line[line] += n
            by_term[term_of(table, line.removeprefix("solver/"))] += n
        else:
            by_func["(outside src/solver)"] += n
            by_term["outside src/solver (std, the kernel's page faults)"] += n
    print(f"{total} samples, {sum(counts.values())} in the binary")
    print("\nby term of the sweep:")
    for t, n in by_term.most_common():
        print(f"  {100 * n / total:5.1f} %  {t}")
    print("\nby solver function (innermost inlined frame in src/solver/):")
    for f, n in by_func.most_common(25):
        print(f"  {100 * n / total:5.1f} %  {f}")
    print("\nby source line:")
    for l, n in by_line.most_common(30):
        print(f"  {100 * n / total:5.1f} %  {l}")


if __name__ == "__main__":
    main()
