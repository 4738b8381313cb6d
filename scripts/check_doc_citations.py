#!/usr/bin/python3
"""Checks that what the code and the docs cite inside the repository exists.

    /usr/bin/python3 scripts/check_doc_citations.py [--list]

Scans every tracked source and doc file (git ls-files: *.h *.cpp *.md *.py *.cmake
CMakeLists.txt *.urdf *.json *.js *.sh) for citations and fails (exit status 1), listing each
one whose target does not exist. ctest runs it as `docs.citations`. --list prints every
citation checked, with the file it resolves to.

What counts as a citation, and when it exists:
  - a path under a top-level folder of the repository ("docs/FLOQUET.md", "tests/data/",
    "plugin/flap_model.{h,cpp}", "averaging/core/trim" for trim.h and trim.cpp): a tracked
    file, a folder holding one, or a module stem of one. Globs ("tests/apps/*.cpp") must match
    a tracked file; placeholders ("urdf/<name>.urdf") and build outputs ("build/...": build is
    not tracked) are not checked, nor is anything inside a URL.
  - a relative Markdown link in a .md file ("[FLOQUET.md](../FLOQUET.md)"), from that file.
  - a numbered section, "docs/theory/AVERAGING.md §9.5" (also "AVERAGING.md §9.5", lists such
    as "§7 and §5.3" or "§9.3-§9.4", and a bare section number in a file with § headings,
    which cites itself): a heading of that file holds the number.
  - an equation number, "(A12)" of docs/theory/AVERAGING.md and "(M7)" of docs/theory/MODEL.md:
    a line of that file ends with the label (the equation's own line).
  - an item, "docs/theory/SIMBODY_ON_DEBIAN.md item 6" or "items 8, 10": that file has the
    numbered list entry "6. ".
  - a quoted section title right after a doc path, 'docs/FLOQUET.md, "Frequency study"' or
    'docs/SWEEP.md ("Parallelism")': a heading of that file contains the title (any case).
A comment line's leader (//, #, *) is dropped first, so a citation may wrap to the next
comment line; a bare § or item belongs to the file cited just before it in the same paragraph.

Known broken citations that this branch must not fix (code being edited elsewhere) are listed,
each with its reason, in scripts/doc_citations_known_broken.txt; they are reported but do not
fail the check, and an entry that no longer matches a broken citation fails it (remove it)."""
import fnmatch
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KNOWN_BROKEN = os.path.join("scripts", "doc_citations_known_broken.txt")
SCANNED_SUFFIXES = (".h", ".cpp", ".md", ".py", ".cmake", ".urdf", ".json", ".js", ".sh")
THEORY = "docs/theory/"
EQUATION_FILES = {"A": THEORY + "AVERAGING.md", "M": THEORY + "MODEL.md"}

# A section number after §: "9.5", "10", "A12" (trailing sentence dots are not part of it).
SECTION = r"§\s?([A-Z]?\d+(?:\.\d+)*)"
EQUATION = r"\(([AM])(\d+)\)"
ITEMS = r"\bitems?\s+(\d+(?:\s*(?:,|-|and)\s*\d+)*)"
# Text between two parts of one citation ("§7 and §5.3", "(A13), §5.5", "§9.3-§9.4").
CHAIN_GAP = re.compile(r"^[\s,;:()\-]*(?:and\s+|or\s+|also\s+)?[\s(]*$")
QUOTE_GAP = re.compile(r"^,?\s*\(?\s*$")


def list_files():
    """Tracked files (repository-relative); without git, the files outside build folders."""
    try:
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, check=True, capture_output=True,
                             text=True).stdout
        return [f for f in out.splitlines() if f]
    except (OSError, subprocess.CalledProcessError):
        found = []
        for d, dirs, names in os.walk(ROOT):
            dirs[:] = [x for x in dirs if not x.startswith(("build", ".git"))]
            found += [os.path.relpath(os.path.join(d, n), ROOT) for n in names]
        return found


def is_scanned(path):
    return path.endswith(SCANNED_SUFFIXES) or os.path.basename(path) == "CMakeLists.txt"


def strip_comment_leaders(path, text):
    """The text with each line's comment leader removed (Markdown keeps its # headings)."""
    if path.endswith(".md"):
        return text
    if path.endswith((".py", ".sh", ".cmake")) or os.path.basename(path) == "CMakeLists.txt":
        leader = re.compile(r"^[ \t]*#+ ?", re.M)
    else:
        leader = re.compile(r"^[ \t]*(?:/{2,3}!?<? ?|\*+ ?(?!/))", re.M)
    return leader.sub("", text)


class Repository:
    def __init__(self, files):
        self.files = set(files)
        self.dirs = set()
        self.stems = set()
        for f in files:
            parts = f.split("/")
            for k in range(1, len(parts)):
                self.dirs.add("/".join(parts[:k]))
            self.stems.add(os.path.splitext(f)[0])
        self.top = sorted(d for d in self.dirs if "/" not in d)
        self._headings = {}
        self._text = {}

    def text(self, path):
        if path not in self._text:
            try:
                with open(os.path.join(ROOT, path), encoding="utf-8") as f:
                    self._text[path] = f.read()
            except (OSError, UnicodeDecodeError):
                self._text[path] = ""
        return self._text[path]

    def headings(self, path):
        if path not in self._headings:
            self._headings[path] = [
                line for line in self.text(path).splitlines() if re.match(r"#{1,6} ", line)
            ]
        return self._headings[path]

    def has_sections(self, path):
        return path in self.files and any("§" in h for h in self.headings(path))

    def path_exists(self, p):
        p = p.rstrip("/")
        if "*" in p or "?" in p:
            return any(fnmatch.fnmatch(f, p) for f in self.files)
        return p in self.files or p in self.dirs or p in self.stems

    def section_exists(self, path, number):
        token = re.compile("§" + re.escape(number) + r"(?![\d.]*\d)")
        return any(token.search(h) for h in self.headings(path))

    def equation_exists(self, path, label):
        return re.search(r"\(" + re.escape(label) + r"\)[ \t]*$", self.text(path), re.M) is not None

    def item_exists(self, path, number):
        return re.search(r"^" + number + r"\. ", self.text(path), re.M) is not None

    def title_exists(self, path, title):
        t = title.lower()
        return any(t in h.lower() for h in self.headings(path))


def expand_braces(p):
    m = re.search(r"\{([^{}]*)\}", p)
    if not m:
        return [p]
    out = []
    for alt in m.group(1).split(","):
        out += expand_braces(p[: m.start()] + alt + p[m.end():])
    return out


def expand_numbers(text):
    """'8, 10' -> [8, 10]; '1-14' -> [1, 14] (the ends of a range)."""
    return re.findall(r"\d+", text)


class Citation:
    def __init__(self, source, line, text, target, exists):
        self.source, self.line, self.text, self.target, self.exists = (source, line, text, target,
                                                                       exists)


def find_events(repo, path, text):
    """Every file, section, equation and item mention in text, in order: (start, end, kind, value)."""
    top = "|".join(re.escape(d) for d in repo.top)
    path_re = re.compile(r"(?<![\w./~$@<-])((?:" + top + r")/[\w./{},*<>+-]*[\w/*}>])")
    short_re = re.compile(r"(?<![\w/.-])((?:MODEL|AVERAGING|SIMBODY_ON_DEBIAN)\.md)\b")
    events = []
    for m in path_re.finditer(text):
        p = m.group(1)
        while p.endswith((".", "**")):  # a sentence's full stop, Markdown's bold
            p = p[:-1] if p.endswith(".") else p[:-2]
        word = re.search(r"\S*$", text[max(0, m.start() - 300): m.start()]).group(0)
        if "://" in word:
            continue  # inside a URL
        events.append((m.start(), m.start() + len(p), "path", p))
    for m in short_re.finditer(text):
        events.append((m.start(), m.end(), "short", THEORY + m.group(1)))
    if path.endswith(".md"):
        for m in re.finditer(r"\]\(([^)\s#]+)(?:#[^)]*)?\)", text):
            target = m.group(1)
            if re.match(r"^[a-z]+:", target) or not re.match(r"^[\w./-]+$", target):
                continue
            if "." not in target and "/" not in target:
                continue
            resolved = os.path.normpath(os.path.join(os.path.dirname(path), target))
            events.append((m.start(1), m.end(1), "link", resolved))
    for m in re.finditer(SECTION, text):
        events.append((m.start(), m.end(), "section", m.group(1)))
    for m in re.finditer(EQUATION, text):
        events.append((m.start(), m.end(), "equation", m.group(1) + m.group(2)))
    for m in re.finditer(ITEMS, text):
        events.append((m.start(), m.end(), "items", m.group(1)))
    events.sort()
    # A path found by both patterns (docs/theory/MODEL.md and its tail MODEL.md): keep the first.
    kept = []
    for e in events:
        if kept and e[2] == "short" and kept[-1][2] == "path" and e[0] < kept[-1][1]:
            continue
        kept.append(e)
    return kept


def check_file(repo, path):
    raw = repo.text(path)
    text = strip_comment_leaders(path, raw)
    # Line of each offset (the stripped text keeps every newline).
    line_starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def line_of(pos):
        lo, hi = 0, len(line_starts)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if line_starts[mid] <= pos:
                lo = mid
            else:
                hi = mid
        return lo + 1

    def same_paragraph(a, b):
        return re.search(r"\n[ \t]*\n", text[a:b]) is None

    out = []
    last_file = None  # (end, path) of the last cited file
    chain = None  # (end, path) of the last part of the current citation
    self_sections = repo.has_sections(path)
    for start, end, kind, value in find_events(repo, path, text):
        line = line_of(start)
        shown = text[start:end]
        if kind in ("path", "short", "link"):
            if "<" in value or ">" in value:
                chain = None
                continue  # a placeholder
            targets = expand_braces(value)
            for t in targets:
                out.append(Citation(path, line, t, t, repo.path_exists(t)))
            t = targets[0].rstrip("/")
            last_file = (end, t) if t.endswith(".md") else None
            chain = last_file
            if last_file and kind != "short":  # titles only after a full path
                q = re.compile(r'"([^"\n]{3,80})"').match
                rest = text[end:end + 120]
                gap = re.match(r'^[^"]*', rest).group(0)
                m = q(rest, len(gap)) if QUOTE_GAP.match(gap) else None
                if m and t in repo.files:
                    title = m.group(1)
                    out.append(Citation(path, line, '%s "%s"' % (t, title), t,
                                        repo.title_exists(t, title)))
            continue
        chained = chain and CHAIN_GAP.match(text[chain[0]:start]) and same_paragraph(chain[0], start)
        if kind == "equation":
            target = EQUATION_FILES[value[0]]
            out.append(Citation(path, line, "%s (%s)" % (target, value), target,
                                repo.equation_exists(target, value)))
            chain = (end, target) if chained and chain[1] == target else chain if chained else None
            continue
        if kind == "items":
            if not chained or not chain[1].endswith("SIMBODY_ON_DEBIAN.md"):
                continue  # "item" in its English sense
            for n in expand_numbers(value):
                out.append(Citation(path, line, "%s item %s" % (chain[1], n), chain[1],
                                    repo.item_exists(chain[1], n)))
            chain = (end, chain[1])
            continue
        # A section: the file of the citation it continues, else this file when it has
        # sections, else the last file cited in this paragraph.
        if chained:
            target = chain[1]
        elif self_sections:
            target = path
        elif last_file and same_paragraph(last_file[0], start):
            target = last_file[1]
        else:
            target = None
        if target is None:
            out.append(Citation(path, line, shown + " (names no file)", None, False))
            chain = None
            continue
        out.append(Citation(path, line, "%s §%s" % (target, value), target,
                            repo.has_sections(target) and repo.section_exists(target, value)))
        chain = (end, target)
    return out


def read_known_broken():
    """Entries 'SOURCE | CITATION | reason' (comments start with #)."""
    known = {}
    try:
        with open(os.path.join(ROOT, KNOWN_BROKEN), encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                line = line.strip()
                if not line or line.startswith("#"):
                    continue
                parts = [p.strip() for p in line.split("|")]
                if len(parts) != 3 or not all(parts):
                    sys.exit("%s:%d: expected 'SOURCE | CITATION | reason'" % (KNOWN_BROKEN, n))
                known[(parts[0], parts[1])] = parts[2]
    except FileNotFoundError:
        pass
    return known


def main():
    files = list_files()
    repo = Repository(files)
    citations = []
    scanned = [f for f in sorted(files) if is_scanned(f)]
    for f in scanned:
        citations += check_file(repo, f)
    if "--list" in sys.argv[1:]:
        for c in citations:
            print("%s:%d: %s -> %s" % (c.source, c.line, c.text, "ok" if c.exists else "MISSING"))
    known = read_known_broken()
    broken = [c for c in citations if not c.exists]
    unknown = [c for c in broken if (c.source, c.text) not in known]
    listed = [c for c in broken if (c.source, c.text) in known]
    stale = sorted(set(known) - {(c.source, c.text) for c in broken})
    for c in unknown:
        print("%s:%d: cites %s, which does not exist" % (c.source, c.line, c.text))
    for c in listed:
        print("%s:%d: cites %s (known broken: %s)" % (c.source, c.line, c.text,
                                                       known[(c.source, c.text)]))
    for source, text in stale:
        print("%s: '%s | %s' is not a broken citation (any more): remove it"
              % (KNOWN_BROKEN, source, text))
    print("check_doc_citations: %d citations in %d files, %d broken (%d known)"
          % (len(citations), len(scanned), len(broken), len(listed)))
    return 1 if unknown or stale else 0


if __name__ == "__main__":
    sys.exit(main())
