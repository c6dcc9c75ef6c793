#!/usr/bin/env python3
"""Checks a report.html of sssval (tests: scripts/test_html_reports.sh).

Usage: check_html_report.py REPORT.html [EXPECTED_IMAGES]

Fails (exit 1, one line per problem) unless the page parses as well-formed HTML (every
non-void element closed, in order), every in-page link (#anchor) names an element's id,
every image is embedded (a data: URI holding a PNG) or a file beside the page that exists,
nothing refers to the network (http:, https:, //), and, when EXPECTED_IMAGES is given, the
page holds that many images. Standard library only.
"""

import base64
import html.parser
import os
import sys

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Checker(html.parser.HTMLParser):
    def __init__(self, base):
        super().__init__(convert_charrefs=True)
        self.base, self.stack, self.ids, self.links, self.problems = base, [], set(), [], []
        self.images = 0

    def problem(self, text):
        self.problems.append(f"line {self.getpos()[0]}: {text}")

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag not in VOID:
            self.stack.append(tag)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        for key in ("href", "src"):
            value = attrs.get(key)
            if value is None:
                continue
            if value.startswith(("http:", "https:", "//")):
                self.problem(f"{tag} {key}={value!r} refers to the network")
            elif key == "href" and value.startswith("#"):
                self.links.append((self.getpos()[0], value[1:]))
        if tag == "img":
            self.images += 1
            src = attrs.get("src", "")
            if src.startswith("data:"):
                header, _, data = src.partition(",")
                if header != "data:image/png;base64":
                    self.problem(f"img: unexpected data URI {header!r}")
                elif not base64.b64decode(data, validate=True).startswith(PNG_SIGNATURE):
                    self.problem("img: the embedded data is not a PNG")
            elif not os.path.isfile(os.path.join(self.base, src)):
                self.problem(f"img src={src!r}: no such file beside the page")

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.handle_endtag(tag)

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.problem(f"</{tag}> closes {'<' + self.stack[-1] + '>' if self.stack else 'nothing'}")
            if tag in self.stack:
                while self.stack.pop() != tag:
                    pass
            return
        self.stack.pop()


def main(argv):
    path = argv[1]
    with open(path, encoding="utf-8") as f:
        text = f.read()
    checker = Checker(os.path.dirname(os.path.abspath(path)))
    if not text.startswith("<!DOCTYPE html>"):
        checker.problem("no <!DOCTYPE html>")
    checker.feed(text)
    checker.close()
    if checker.stack:
        checker.problem(f"unclosed at the end: {checker.stack}")
    for line, anchor in checker.links:
        if anchor not in checker.ids:
            checker.problems.append(f"line {line}: link #{anchor}: no element has that id")
    if len(argv) > 2 and checker.images != int(argv[2]):
        checker.problem(f"{checker.images} images, expected {argv[2]}")
    for p in checker.problems:
        print(f"{path}: {p}")
    return 1 if checker.problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
