#!/usr/bin/python3
"""Lists the C++ functions of N lines or more (default 80), longest first.

The house rule is "functions under 80 lines"; this is the tool that checks it. It scans the
.cpp and .h files under the given folders (default: plugin averaging periodic linalg apps) with
a brace matcher rather than a compiler: comments, string and character literals (raw strings
too) and preprocessor lines are blanked first, so braces inside them do not count. A `{` opens
a function body when the text before it at namespace or class scope has a parameter list and
no `=` before it (which would make it a variable's initializer); everything inside a function
body, lambdas included, counts towards that function.

The length of a function is the number of lines from the line that names it to the line of its
closing brace, both included, so a one-line `int f() { return 1; }` has length 1.

Usage:
  scripts/long_functions.py [--min N] [--fail] [FOLDER_OR_FILE ...]

Prints `file:line name length` per function, sorted by length (longest first). With --fail the
exit status is 1 when any function is listed (for a check in CI).
"""

import argparse
import os
import re
import sys

DEFAULT_FOLDERS = ["plugin", "averaging", "periodic", "linalg", "apps"]
SOURCE_SUFFIXES = (".cpp", ".cc", ".cxx", ".h", ".hpp")


def blank(text, start, end):
    """Replaces text[start:end] by spaces, keeping newlines so line numbers stay right."""
    return re.sub(r"[^\n]", " ", text[start:end])


def strip_noise(text):
    """Blanks comments, literals and preprocessor lines, keeping every newline in place."""
    out = []
    i = 0
    n = len(text)
    at_line_start = True
    while i < n:
        c = text[i]
        if at_line_start and c == "#":
            # A preprocessor directive runs to the end of the line, with backslash continuations.
            j = i
            while j < n:
                if text[j] == "\n" and text[j - 1] != "\\":
                    break
                j += 1
            out.append(blank(text, i, j))
            i = j
            continue
        if c == "/" and text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(blank(text, i, j))
            i = j
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(blank(text, i, j))
            i = j
            continue
        raw = re.match(r'(?:u8|u|U|L)?R"([^()\\ \n]{0,16})\(', text[i:i + 24])
        if raw and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            close = ")" + raw.group(1) + '"'
            j = text.find(close, i + raw.end())
            j = n if j < 0 else j + len(close)
            out.append(" " + blank(text, i + 1, j))
            i = j
            continue
        if c in "\"'":
            # A digit separator (1'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(" " + blank(text, i + 1, j))
            i = j
            continue
        out.append(c)
        if c == "\n":
            at_line_start = True
        elif not c.isspace():
            at_line_start = False
        i += 1
    return "".join(out)


def classify(head):
    """Says what a `{` at namespace or class scope opens, from the text before it."""
    words = head.split()
    if not words:
        return "other", None
    if re.search(r"\bnamespace\b", head) or re.match(r'\s*extern\s*$', head):
        return "namespace", None
    paren = head.find("(")
    before_paren = head if paren < 0 else head[:paren]
    if re.search(r"\benum\b", before_paren):
        return "other", None
    if re.search(r"\b(class|struct|union)\b", before_paren) and not re.search(r"\boperator\b",
                                                                               before_paren):
        return "class", None
    if paren < 0:
        return "other", None
    if "=" in before_paren.replace("operator=", "").replace("operator==", ""):
        return "other", None
    name = re.search(r"((?:[A-Za-z_~][\w]*\s*(?:<[^()]*>)?\s*::\s*)*"
                     r"(?:operator\s*[^\s(]+|~?[A-Za-z_]\w*))\s*$", before_paren)
    if not name:
        return "other", None
    return "function", re.sub(r"\s+", "", name.group(1))


def scan(path):
    """Yields (line, name, length) for every function body in one file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = strip_noise(f.read())
    line_of = [0] * (len(text) + 1)
    line = 1
    for k, ch in enumerate(text):
        line_of[k] = line
        if ch == "\n":
            line += 1
    line_of[len(text)] = line

    # Each scope entry: (kind, name, start line). The text since the last `;`, `{` or `}` at a
    # namespace or class scope is the head of the next declaration.
    stack = []
    head_start = 0
    depth_in_function = 0
    i = 0
    while i < len(text):
        c = text[i]
        if depth_in_function:
            if c == "{":
                depth_in_function += 1
            elif c == "}":
                depth_in_function -= 1
                if depth_in_function == 0:
                    kind, name, start = stack.pop()
                    yield start, name, line_of[i] - start + 1
                    head_start = i + 1
            i += 1
            continue
        if c in ";":
            head_start = i + 1
        elif c == "{":
            head = text[head_start:i]
            # A brace initializer in a constructor's initializer list (`x_{a}`) is not a body.
            init = re.search(r"\)\s*(?:const\s*|noexcept\s*)*:(.*)$", head, re.S)
            if init and re.search(r"[\w>]\s*$", init.group(1)) and not re.search(
                    r"\)\s*$", init.group(1)):
                j = match_brace(text, i)
                i = j + 1
                continue
            kind, name = classify(head)
            if kind == "function":
                # The function starts at the line that names it, not at a template<> line or a
                # return type on the line before.
                m = re.search(re.escape(name.split("::")[0]) + r"\s*(?:<[^()]*>)?\s*(?:::|\()",
                              head)
                start = line_of[head_start + (m.start() if m else 0)]
                full = "::".join(p for p in (class_prefix(stack), name) if p)
                stack.append(("function", full, start))
                depth_in_function = 1
            elif kind == "class":
                m = re.search(r"\b(?:class|struct|union)\s+(?:\w+\s+)*?([A-Za-z_]\w*)\s*(?:final\s*)?"
                              r"(?::|$)", head)
                stack.append(("class", m.group(1) if m else "", line_of[i]))
            elif kind == "namespace":
                stack.append(("namespace", "", line_of[i]))
            else:
                j = match_brace(text, i)
                i = j + 1
                head_start = i
                continue
            head_start = i + 1
        elif c == "}":
            if stack:
                stack.pop()
            head_start = i + 1
        i += 1


def class_prefix(stack):
    return "::".join(name for kind, name, _ in stack if kind == "class" and name)


def match_brace(text, i):
    depth = 0
    for j in range(i, len(text)):
        if text[j] == "{":
            depth += 1
        elif text[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(text) - 1


def source_files(paths):
    for p in paths:
        if os.path.isfile(p):
            yield p
            continue
        for root, dirs, files in os.walk(p):
            dirs.sort()
            for f in sorted(files):
                if f.endswith(SOURCE_SUFFIXES):
                    yield os.path.join(root, f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--min", type=int, default=80, help="shortest length listed (80)")
    parser.add_argument("--fail", action="store_true", help="exit 1 when any function is listed")
    parser.add_argument("paths", nargs="*", help="folders or files (default: %s)" %
                        " ".join(DEFAULT_FOLDERS))
    args = parser.parse_args()
    paths = args.paths or [p for p in DEFAULT_FOLDERS if os.path.exists(p)]
    found = []
    for path in source_files(paths):
        for line, name, length in scan(path):
            if length >= args.min:
                found.append((length, path, line, name))
    found.sort(key=lambda r: (-r[0], r[1], r[2]))
    for length, path, line, name in found:
        print("%s:%d %s %d" % (path, line, name, length))
    return 1 if (args.fail and found) else 0


if __name__ == "__main__":
    sys.exit(main())
