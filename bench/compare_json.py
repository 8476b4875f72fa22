#!/usr/bin/python3
"""Largest relative change between the numbers of two JSON files of the same shape (e.g. two
summary.json of fss report, before and after a change): bench/compare_json.py OLD NEW [N].
Keys naming the run (provenance, git revision, times) are skipped; prints the N largest changes."""
import json
import sys

SKIP = ("provenance", "git", "wall", "elapsed", "time_s", "seconds", "jobs", "ranks", "host")


def walk(a, b, path, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in a:
            if k in b and not any(s in k for s in SKIP):
                walk(a[k], b[k], path + "." + k, out)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, "%s[%d]" % (path, i), out)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if a != b:
            out.append((abs(b - a) / max(abs(a), abs(b)), path, a, b))


def main():
    a, b = (json.load(open(p)) for p in sys.argv[1:3])
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    out = []
    walk(a, b, "", out)
    out.sort(reverse=True)
    print("%d numbers differ" % len(out))
    for r, p, x, y in out[:n]:
        print("  %-70s %.3g  (%r -> %r)" % (p[:70], r, x, y))


if __name__ == "__main__":
    main()
