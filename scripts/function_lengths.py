#!/usr/bin/env python3
"""Lengths of the C++ functions in the given files or folders, longest first.

A small stand-in for `lizard` (not a Debian package): comments, strings and preprocessor
lines are skipped, braces are matched, and a brace block at namespace or class level whose
head has a parameter list is a function (lambdas and local classes count towards the
function they are written in). Per function: the lines from its head to its closing brace
and the non-blank, non-comment lines among them (lizard's NLOC).

Usage: scripts/function_lengths.py [--top N] [--over LINES] PATH...
  --over LINES: list only functions longer than LINES (exit 1 if there are any).
"""
import argparse
import os
import re
import sys

CONTROL = {"if", "for", "while", "switch", "catch", "do", "else", "try"}
NOT_FUNCTION_HEAD = re.compile(r"^\s*(?:template\s*<[^{]*>\s*)?(namespace|struct|class|union|enum|extern)\b")


def strip(text):
    """Replaces comments, string/char literals and preprocessor lines by spaces (newlines kept);
    also returns, per line, whether code remains on it."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c in " \t":
            out.append(c)
            i += 1
            continue
        if line_start and c == "#":
            # Preprocessor line (with continuations).
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append(" \n")
                    i += 2
                    continue
                out.append(" ")
                i += 1
            continue
        line_start = False
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                out.append(" ")
                i += 1
            continue
        if text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join("\n" if ch == "\n" else " " for ch in text[i:j]))
            i = j
            continue
        m = re.match(r'R"([^(]*)\(', text[i:i + 20]) if c == "R" else None
        if m:
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append("".join("\n" if ch == "\n" else " " for ch in text[i:j]))
            i = j
            continue
        if c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
            continue
        if c == "\n":
            line_start = True
        out.append(c)
        i += 1
    return "".join(out)


def functions(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    code = strip(text)
    code_lines = code.split("\n")
    has_code = [bool(l.strip()) for l in code_lines]
    result = []
    # Stack of open blocks: (kind, start_line, name). kind: "scope" (namespace/class/extern),
    # "function", "other" (initialiser lists, enums, blocks inside functions).
    stack = []
    head_start = 0  # index where the current statement/head started
    line = 1
    line_of = []
    for ch in code:
        line_of.append(line)
        if ch == "\n":
            line += 1
    for i, ch in enumerate(code):
        if ch in ";":
            head_start = i + 1
        elif ch == "{":
            head = code[head_start:i]
            in_function = any(k == "function" for k, _, _ in stack)
            kind = "other"
            name = ""
            if not in_function:
                flat = " ".join(head.split())
                flat = re.sub(r"__attribute__\s*\(\(.*?\)\)\s*", "", flat)
                if NOT_FUNCTION_HEAD.match(flat) and "(" not in flat.split("{")[0].split("=")[0]:
                    kind = "scope"
                elif "(" in flat and not flat.rstrip().endswith("=") and "=" not in flat.split("(")[0]:
                    first = re.match(r"\s*(\w+)", flat)
                    if not (first and first.group(1) in CONTROL):
                        kind = "function"
                        m = re.search(r"([\w:~]+(?:operator\s*[^\s(]+)?)\s*\(", flat)
                        name = m.group(1) if m else flat[:40]
                elif flat == "" or flat.endswith(")"):
                    kind = "other"
                else:
                    kind = "scope" if not flat.endswith("=") else "other"
            start = line_of[head_start + len(head) - len(head.lstrip())] if head.strip() else line_of[i]
            stack.append((kind, start, name))
            head_start = i + 1
        elif ch == "}":
            if not stack:
                continue
            kind, start, name = stack.pop()
            if kind == "function":
                end = line_of[i]
                nloc = sum(1 for k in range(start - 1, end) if has_code[k])
                result.append((end - start + 1, nloc, name, path, start))
            head_start = i + 1
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--top", type=int, default=15)
    ap.add_argument("--over", type=int, default=None)
    a = ap.parse_args()
    files = []
    for p in a.paths:
        if os.path.isdir(p):
            for root, _, names in os.walk(p):
                files += [os.path.join(root, x) for x in names if x.endswith((".cc", ".h", ".cpp", ".hpp"))]
        else:
            files.append(p)
    fns = []
    for f in sorted(files):
        fns += functions(f)
    fns.sort(reverse=True)
    shown = [x for x in fns if a.over is None or x[0] > a.over]
    if a.over is None:
        shown = shown[:a.top]
    print(f"{'lines':>6} {'nloc':>5}  function (file:line)")
    for lines, nloc, name, path, start in shown:
        print(f"{lines:6d} {nloc:5d}  {name} ({path}:{start})")
    print(f"{len(fns)} functions in {len(files)} files" + (f", {len(shown)} over {a.over} lines" if a.over else ""))
    return 1 if a.over is not None and shown else 0


if __name__ == "__main__":
    sys.exit(main())
