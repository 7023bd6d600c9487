#!/usr/bin/env python3
"""Lists function bodies longer than a limit in C++ sources (a rough brace matcher: a
body starts at a line ending in '{' whose text looks like a function head, at namespace
or class depth). Used to keep src/dem and include/sagmill/dem within the developer
guide's limits: python3 scripts/dev/long_functions.py [--limit 120] FILE..."""
import re
import sys


def functions(path):
    text = open(path, encoding="utf-8").read()
    # Blank out comments and string literals so that their braces do not count.
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    lines = text.split("\n")
    stack = []  # (kind, start line, head)
    for no, line in enumerate(lines, 1):
        for ch_i, ch in enumerate(line):
            if ch == "{":
                head = line[:ch_i].strip()
                k = no - 1
                while not head and k > 0:  # brace on its own line
                    k -= 1
                    head = lines[k].strip()
                is_fn = bool(re.search(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->[^{]*)?$", head)) and not re.match(
                    r"(if|for|while|switch|catch|else)\b", head) and not any(
                    s[0] == "fn" for s in stack)
                stack.append(("fn" if is_fn else "block", no, head))
            elif ch == "}":
                if stack:
                    kind, start, head = stack.pop()
                    if kind == "fn":
                        yield start, no, head


def main():
    args = sys.argv[1:]
    limit = 120
    if args[:1] == ["--limit"]:
        limit = int(args[1])
        args = args[2:]
    found = 0
    for path in args:
        for start, end, head in functions(path):
            if end - start + 1 > limit:
                found += 1
                print(f"{path}:{start}: {end - start + 1} lines: {head[:90]}")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
