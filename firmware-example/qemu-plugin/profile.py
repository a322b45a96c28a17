#!/usr/bin/env python3
"""Where a step's instructions go: reads the `profile=FILE` output of step_count.c (lines
"ADDRESS COUNT", hex address, executions inside the steps) and sums it by function (llvm-nm)
and by source line (llvm-objdump -l: the innermost inlined location of each instruction).

Usage: profile.py ELF PROFILE [STEPS]   (STEPS: divide the counts by it, e.g. 9000)
llvm-nm and llvm-objdump come from `rustup component add llvm-tools`.
"""
import bisect
import collections
import os
import re
import subprocess
import sys


def llvm(tool):
    sysroot = subprocess.run(["rustc", "--print", "sysroot"], capture_output=True, text=True,
                             check=True).stdout.strip()
    return os.path.join(sysroot, "lib/rustlib/x86_64-unknown-linux-gnu/bin", tool)


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    elf, prof = sys.argv[1], sys.argv[2]
    steps = int(sys.argv[3]) if len(sys.argv) == 4 else 1
    syms = []
    nm = subprocess.run([llvm("llvm-nm"), "-S", "-C", elf], capture_output=True, text=True,
                        check=True).stdout
    for line in nm.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[2] in "tTwW":
            syms.append((int(parts[0], 16) & ~1, int(parts[1], 16), parts[3]))
    syms.sort()
    starts = [s[0] for s in syms]
    where = {}
    loc = None
    dis = subprocess.run([llvm("llvm-objdump"), "-d", "-l", "--no-show-raw-insn", elf],
                         capture_output=True, text=True, check=True).stdout
    for line in dis.splitlines():
        m = re.match(r"^; (\S+):(\d+)", line)
        if m:
            loc = f"{m.group(1).split('/src/')[-1]}:{m.group(2)}"
            continue
        m = re.match(r"^\s+([0-9a-f]+):", line)
        if m and loc:
            where[int(m.group(1), 16)] = loc
    by_fn, by_line, total = collections.Counter(), collections.Counter(), 0
    with open(prof) as f:
        for line in f:
            a, c = line.split()
            pc, c = int(a, 16), int(c)
            total += c
            i = bisect.bisect_right(starts, pc) - 1
            name = "?"
            if i >= 0 and pc < syms[i][0] + max(syms[i][1], 1):
                name = syms[i][2]
            by_fn[name] += c
            by_line[where.get(pc, "?")] += c
    print(f"{total / steps:,.0f} instructions per step")
    for title, table in (("by function", by_fn), ("by source line", by_line)):
        print(f"\n{title}:")
        for k, c in table.most_common(20):
            print(f"{c / steps:10,.0f} {100 * c / total:5.1f} %  {k[:100]}")


if __name__ == "__main__":
    main()
