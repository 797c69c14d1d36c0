#!/usr/bin/env python3
"""The length of every function body in C++ sources, and a check.

A function body is a brace block opened at namespace or class scope (not
inside another function) after a closing parenthesis, possibly followed by
qualifiers (const, override, noexcept, a trailing return type, a member
initializer list). Its length is the number of lines from the line of the
opening brace to the line of the closing one. Lambdas and local classes
count toward the function that holds them. Comments, strings and character
literals are skipped.

usage: function_lengths.py [--max N] [--top K] [--allow FILE] DIR...
Exit status 1 when a function is longer than N lines (default 120).

With --allow FILE, a ratchet: FILE lists functions that may stay longer than
N, one a line as "LENGTH PATH NAME" (the path as found under DIR, '#' starts
a comment). A listed function fails when it grows beyond LENGTH, and so does
an entry that no longer matches: one whose function shrank (lower it, or
remove it at N or below) or is gone, so that the list only goes down.
"""
import argparse
import os
import re
import sys


def strip(text):
    """Comments, strings and character literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == '_')):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append("".join(ch if ch == "\n" else " " for ch in text[i:end]))
                i = end
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            if c == "'" and i > 0 and (text[i - 1].isalnum()):  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


HEAD = re.compile(r"\)\s*(const|override|final|noexcept|mutable|volatile|&|&&|->[^{;]*|\s)*$")


def functions(path):
    text = strip(open(path, encoding="utf-8", errors="replace").read())
    results = []
    # Scope stack: 'ns' (namespace / extern / class-like: may hold functions),
    # 'fn' (a function body), 'blk' (anything else).
    stack = []
    line = 1
    start_line = 0
    last = 0  # index after the last ; { or } at the current scope
    i = 0
    while i < len(text):
        c = text[i]
        if c == "\n":
            line += 1
        elif c == "{":
            head = text[last:i]
            in_fn = any(s[0] == "fn" for s in stack)
            kind = "blk"
            if not in_fn:
                h = " ".join(head.split())
                if re.search(r"\b(namespace|extern\s+\"C\")\b", h) or re.search(
                        r"\b(class|struct|union|enum)\b[^()]*$", h):
                    kind = "ns"
                elif HEAD.search(h) or re.search(r"\)\s*:\s*.*$", h) and not re.search(r"[=]\s*$", h):
                    # a function body, or a constructor with an initializer list
                    kind = "fn"
                    m = re.search(r"([A-Za-z_~][\w:<>~]*)\s*\(", h)
                    name = m.group(1) if m else "?"
                    stack.append(("fn", line, name))
                    last = i + 1
                    i += 1
                    continue
            stack.append((kind, line, ""))
            last = i + 1
        elif c == "}":
            if stack:
                kind, begin, name = stack.pop()
                if kind == "fn":
                    results.append((line - begin + 1, name, begin))
            last = i + 1
        elif c == ";":
            last = i + 1
        i += 1
    return results


def read_allowed(path):
    """{(path, name): length} from an allow-list file."""
    allowed = {}
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split()
            if len(parts) != 3 or not parts[0].isdigit():
                sys.exit(f"{path}:{number}: expected LENGTH PATH NAME")
            allowed[(parts[1], parts[2])] = int(parts[0])
    return allowed


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max", type=int, default=120)
    ap.add_argument("--top", type=int, default=0)
    ap.add_argument("--allow", help="file of functions allowed over --max, with their length")
    ap.add_argument("dirs", nargs="+")
    a = ap.parse_args()
    allowed = read_allowed(a.allow) if a.allow else {}
    found = []
    for d in a.dirs:
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if f.endswith((".cc", ".h")):
                    p = os.path.join(root, f)
                    for length, name, begin in functions(p):
                        found.append((length, p, begin, name))
    found.sort(reverse=True)
    for length, p, begin, name in found[: a.top]:
        print(f"{length:5d}  {p}:{begin}  {name}")
    longest = {}  # (path, name): the longest such function (overloads share a name)
    for length, p, begin, name in found:
        key = (p.replace(os.sep, "/"), name)
        if key not in longest or length > longest[key][0]:
            longest[key] = (length, begin)
    bad = 0
    for length, p, begin, name in found:
        if length <= a.max:
            continue
        limit = allowed.get((p.replace(os.sep, "/"), name))
        if limit is None:
            print(f"{p}:{begin}: {name} is {length} lines, more than {a.max}", file=sys.stderr)
            bad += 1
        elif length > limit:
            print(f"{p}:{begin}: {name} is {length} lines, more than the {limit} it is allowed "
                  f"({a.allow})", file=sys.stderr)
            bad += 1
    for (p, name), limit in sorted(allowed.items()):
        now = longest.get((p, name))
        if now is None:
            print(f"{p}: {name} is listed in {a.allow} but not found: remove its entry",
                  file=sys.stderr)
            bad += 1
        elif now[0] < limit:
            # The ratchet: an entry follows its function down, so that it
            # cannot grow back unnoticed.
            print(f"{p}:{now[1]}: {name} is {now[0]} lines, listed at {limit}: "
                  + ("remove its entry" if now[0] <= a.max else "lower its entry"),
                  file=sys.stderr)
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
