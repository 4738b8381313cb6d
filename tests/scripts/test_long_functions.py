#!/usr/bin/python3
"""Checks the house rule "functions under 80 lines" with scripts/long_functions.py.

    /usr/bin/python3 tests/scripts/test_long_functions.py

First the script itself, on a file written here whose function lengths are known by
construction: a function of 80 lines (name line, 78 body lines, closing brace) is listed with
length 80, one of 79 lines is not, and braces inside comments, strings, raw strings and a lambda
do not change either count. Then the library and the front end (plugin, averaging, periodic,
linalg, apps): every function listed there is a failure. Exit status 1 with the failures, 0
when all hold.
"""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "long_functions.py")
FOLDERS = ["plugin", "averaging", "periodic", "linalg", "apps"]


def function(name, lines):
    """A C++ function of exactly `lines` lines whose body holds braces the scan must ignore."""
    body = ['  // a comment with a brace {',
            '  const char* s = "}";',
            '  const char* r = R"x({{)x";',
            '  auto f = [](int a) { return a + 1; };',
            '  /* { */ int v = f(1);']
    body += ["  v += %d;" % i for i in range(lines - 2 - len(body))]
    return ["int %s() {" % name] + body + ["}"]


def run(args):
    p = subprocess.run([sys.executable, SCRIPT] + args, cwd=ROOT, capture_output=True, text=True)
    return p.returncode, p.stdout.split("\n")[:-1]


def main():
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "sample.cpp")
        lines = ["namespace n {", ""] + function("atEighty", 80) + [""] + function("below", 79)
        lines += ["", "}  // namespace n", ""]
        with open(path, "w") as f:
            f.write("\n".join(lines))
        code, out = run(["--fail", path])
        expected = ["%s:3 atEighty 80" % path]
        if out != expected or code != 1:
            failures.append("sample: expected %s with exit status 1, got %s with %d" %
                            (expected, out, code))
        code, out = run(["--min", "79", path])
        if len(out) != 2 or not out[1].endswith(" below 79") or code != 0:
            failures.append("sample with --min 79: expected both functions, got %s" % out)
    code, out = run(["--fail"] + FOLDERS)
    failures += ["function of 80 lines or more: " + line for line in out]
    if code != (1 if out else 0):
        failures.append("exit status %d with %d functions listed" % (code, len(out)))
    for f in failures:
        print("FAIL " + f)
    if not failures:
        print("no function of 80 lines or more in " + ", ".join(FOLDERS))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
