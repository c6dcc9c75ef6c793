#!/usr/bin/env python3
"""Fails on a dangling documentation reference (ctest docs_fast).

Usage: check_doc_links.py [SOURCE_DIR]

Checks, in the source tree (build directories and .git skipped):
  - every `docs/NAME.md`, `docs/DIR/NAME.md` and `docs/NAME.md#anchor` in source, scripts and docs: the file exists
    and the anchor is a heading of it (GitHub's anchor rule: the heading's text lowercased,
    everything but letters, digits, '_', '-' and spaces dropped, spaces turned into '-', and
    -1, -2, ... appended to repeated anchors);
  - every relative Markdown link and image in README.md and docs/**/*.md (`[text](target)`,
    `[text](#anchor)`), likewise;
  - that no citation of the private reference files the project was planned with remains (the
    names OLD_CITATION matches): they are not part of the repository, so nobody can follow
    them; docs/formulas.md, docs/rendering.md and docs/design.md replace them.
Prints FILE:LINE: reference: problem for each failure and exits 1; exits 0 when all resolve.
Standard library only.
"""

import os
import re
import sys

SOURCE_SUFFIXES = (".cpp", ".h", ".c", ".md", ".py", ".sh", ".txt", ".json", ".in", ".inc",
                   ".cmake")
SOURCE_NAMES = {"Makefile", "CMakeLists.txt", ".clang-format", "run"}
SKIP_DIRS = {".git", "corpus"}

DOC_REF = re.compile(r"(?<![\w./-])docs/((?:[A-Za-z0-9_.-]+/)*[A-Za-z0-9_.-]+\.md)(#[A-Za-z0-9_-]*)?")
MD_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
OLD_CITATION = re.compile(r"\bFORMULAS\b|\bRENDERING(?:\.md)?\b|\bDESIGN\.md\b|\bSTYLE\.md\b")
HEADING = re.compile(r"^ {0,3}(#{1,6})[ \t]+(.*?)[ \t]*#*[ \t]*$")
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")


def github_anchor(text):
    """The anchor GitHub generates for a heading's text."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)  # links and images: their text
    text = re.sub(r"<[^>]+>", "", text)                      # inline HTML tags
    text = text.replace("`", "")
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)  # \w is Unicode-aware: letters, digits, '_'
    return text.replace(" ", "-")


def markdown_lines(lines):
    """(line number, line, in_code_block) for each line, tracking fenced code blocks."""
    fence = None
    for number, line in enumerate(lines, 1):
        m = FENCE.match(line)
        if m:
            marker = m.group(1)
            if fence is None:
                fence = marker[0] * 3
                yield number, line, True
                continue
            if marker.startswith(fence):
                fence = None
                yield number, line, True
                continue
        yield number, line, fence is not None


_anchor_cache = {}


def anchors_of(path):
    """The set of GitHub anchors of a Markdown file's headings."""
    if path not in _anchor_cache:
        anchors, seen = set(), {}
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
        for _, line, in_code in markdown_lines(lines):
            if in_code:
                continue
            m = HEADING.match(line)
            if not m:
                continue
            base = github_anchor(m.group(2))
            count = seen.get(base, 0)
            seen[base] = count + 1
            anchors.add(base if count == 0 else f"{base}-{count}")
        _anchor_cache[path] = anchors
    return _anchor_cache[path]


def check_target(target_path, anchor, shown):
    """None when the file (and anchor) exist, else the problem."""
    if not os.path.exists(target_path):
        return f"{shown}: no such file"
    if anchor:
        if not target_path.endswith(".md") or os.path.isdir(target_path):
            return None  # anchors into non-Markdown files are not checked
        if anchor not in anchors_of(target_path):
            return f"{shown}: no heading with anchor '#{anchor}' in {os.path.basename(target_path)}"
    return None


def source_files(root):
    for directory, dirs, files in os.walk(root):
        rel = os.path.relpath(directory, root)
        dirs[:] = sorted(d for d in dirs
                         if d not in SKIP_DIRS and not d.startswith("build")
                         and not (rel == "." and d.startswith(".") and d != ".ci"))
        for name in sorted(files):
            if name.endswith(SOURCE_SUFFIXES) or name in SOURCE_NAMES:
                yield os.path.join(directory, name)


def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(
        os.path.abspath(__file__)), os.pardir))
    self_path = os.path.abspath(__file__)
    failures = []
    checked = 0
    for path in source_files(root):
        if os.path.abspath(path) == self_path:
            continue
        rel = os.path.relpath(path, root)
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.read().splitlines()
        except (UnicodeDecodeError, OSError):
            continue
        is_doc = rel == "README.md" or (rel.startswith("docs" + os.sep) and rel.endswith(".md"))
        for number, line, in_code in markdown_lines(lines) if rel.endswith(".md") else (
                (n, l, False) for n, l in enumerate(lines, 1)):
            for m in OLD_CITATION.finditer(line):
                failures.append(f"{rel}:{number}: {m.group(0)}: citation of a reference that is "
                                "not in the repository; cite docs/formulas.md, "
                                "docs/rendering.md or docs/design.md")
            for m in DOC_REF.finditer(line):
                checked += 1
                anchor = (m.group(2) or "#")[1:]
                problem = check_target(os.path.join(root, "docs", m.group(1)), anchor, m.group(0))
                if problem:
                    failures.append(f"{rel}:{number}: {problem}")
            if not is_doc or in_code:
                continue
            for m in MD_LINK.finditer(line):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):
                    continue  # http:, https:, mailto:, ...
                checked += 1
                file_part, _, anchor = target.partition("#")
                target_path = (os.path.normpath(os.path.join(os.path.dirname(path), file_part))
                               if file_part else path)
                problem = check_target(target_path, anchor, target)
                if problem:
                    failures.append(f"{rel}:{number}: {problem}")
    for failure in failures:
        print(failure)
    if failures:
        print(f"check_doc_links: {len(failures)} dangling reference(s)", file=sys.stderr)
        return 1
    print(f"check_doc_links: {checked} references resolve")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
