#!/usr/bin/env python3
"""Summarise a verbose ctest log (ctest -V) into test-case counts.

Each ctest entry is one test program. Its cases are counted from what the program printed:
Check ("NN%: Checks: N, Failures: F, Errors: E"), gtest ("[  PASSED  ] N tests", "[  FAILED  ] N tests"),
rostest ("SUMMARY ... TESTS: N ... ERRORS: E ... FAILURES: F"); a program that prints none of these
(a script test) counts as one case. A program ctest reports as failed always counts at least one
failure, even when its own counters say otherwise (a crash, a timeout).
Prints the closing line "N passed, N failed" (N skipped when ctest skipped any).
"""
import re
import sys

def main(path):
    out = {}
    status = {}
    line_re = re.compile(r'^(\d+): (.*)$')
    res_re = re.compile(r'^\s*\d+/\d+ Test\s+#(\d+): (\S+) \.+\s*(.*)$')
    for raw in open(path, errors='replace'):
        raw = raw.rstrip('\n')
        m = res_re.match(raw)
        if m:
            status[int(m.group(1))] = (m.group(2), m.group(3))
            continue
        m = line_re.match(raw)
        if m:
            out.setdefault(int(m.group(1)), []).append(m.group(2))
    passed = failed = skipped = 0
    for num, (name, st) in sorted(status.items()):
        text = out.get(num, [])
        p = f = None
        checks = [re.search(r'Checks: (\d+), Failures: (\d+), Errors: (\d+)', t) for t in text]
        checks = [c for c in checks if c]
        if checks:
            n = sum(int(c.group(1)) for c in checks)
            f = sum(int(c.group(2)) + int(c.group(3)) for c in checks)
            p = n - f
        else:
            gp = [re.search(r'\[  PASSED  \] (\d+) test', t) for t in text]
            gf = [re.search(r'\[  FAILED  \] (\d+) test', t) for t in text]
            gp = [g for g in gp if g]
            gf = [g for g in gf if g]
            # rostest prints "SUMMARY", then " * TESTS: n", " * ERRORS: e", " * FAILURES: f" lines
            rt = [int(m.group(1)) for m in (re.match(r'^\s*\* TESTS: (\d+)', t) for t in text) if m]
            re_ = [int(m.group(1)) for m in (re.match(r'^\s*\* ERRORS: (\d+)', t) for t in text) if m]
            rf = [int(m.group(1)) for m in (re.match(r'^\s*\* FAILURES: (\d+)', t) for t in text) if m]
            if rt:
                n = sum(rt)
                f = sum(re_) + sum(rf)
                p = max(n - f, 0)
            elif gp or gf:
                p = sum(int(g.group(1)) for g in gp)
                f = sum(int(g.group(1)) for g in gf)
        if 'Skipped' in st or ('Not Run' in st and 'Disabled' in st):
            skipped += 1
            continue
        ok = st.startswith('Passed')
        if p is None:
            p, f = (1, 0) if ok else (0, 1)
        if not ok and f == 0:
            f = 1
        passed += p
        failed += f
    line = f"{passed} passed, {failed} failed"
    if skipped:
        line += f", {skipped} skipped"
    print(line)
    return 0 if (failed == 0 and passed > 0) else 1

if __name__ == '__main__':
    sys.exit(main(sys.argv[1]))
