"""Every relative link in README.md and docs/*.md resolves to a file inside the repository, and
every #anchor to a heading of that file (GitHub's heading slugs); no document points outside the
repository (a clone has only the repository: no ../shared). Issue 18 item 1.

Usage: check_links.py REPO_DIR
The checker first proves on made-up documents that it catches a missing file, a missing anchor and
a link leaving the repository, then checks the real ones.
"""
import os
import re
import sys
import tempfile

LINK = re.compile(r"!?\[((?:[^\[\]]|\[[^\]]*\])*)\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^(```|~~~)")


def prose(text):
    """The text outside fenced code blocks (a fence closes only with the characters it opened with)."""
    out, fence = [], None
    for line in text.splitlines():
        m = FENCE.match(line.lstrip())
        if fence is None and m and len(line) - len(line.lstrip()) < 4:
            fence = m.group(1)
            continue
        if fence is not None:
            if line.strip().startswith(fence) and line.strip().strip(fence[0]) == "":
                fence = None
            continue
        out.append(line)
    return "\n".join(out)


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    h = heading.strip().lower()
    h = re.sub(r"`", "", h)
    h = "".join(c for c in h if c.isalnum() or c in " -_")
    return h.replace(" ", "-")


def anchors(path):
    seen, out = {}, set()
    for line in prose(open(path, encoding="utf-8").read()).splitlines():
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        s = slug(m.group(1))
        n = seen.get(s, 0)
        seen[s] = n + 1
        out.add(s if n == 0 else f"{s}-{n}")
    return out


def problems(doc, repo):
    """Broken or outside links of one markdown file, as messages."""
    repo = os.path.realpath(repo)
    text = open(doc, encoding="utf-8").read()
    bad = []
    if "../shared" in text:
        bad.append(f"{os.path.relpath(doc, repo)}: mentions ../shared (outside the repository)")
    for m in LINK.finditer(prose(text)):
        target = m.group(2)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
            continue
        path, _, anchor = target.partition("#")
        full = os.path.realpath(os.path.join(os.path.dirname(doc), path)) if path else os.path.realpath(doc)
        where = f"{os.path.relpath(doc, repo)}: ({target})"
        if os.path.commonpath([full, repo]) != repo:
            bad.append(f"{where} leaves the repository")
        elif not os.path.exists(full):
            bad.append(f"{where}: no such file")
        elif anchor and full.endswith(".md") and anchor not in anchors(full):
            bad.append(f"{where}: no heading with the anchor #{anchor}")
    return bad


def self_test():
    with tempfile.TemporaryDirectory() as repo:
        os.makedirs(os.path.join(repo, "docs"))
        good = os.path.join(repo, "docs", "a.md")
        open(good, "w").write("# Title\n## §2 The paper's `x`\n[b](b.md) [c](#title) [d](#2-the-papers-x) "
                              "[web](https://example.org) ![i](a.md)\n```\n~~~ [not a link](nowhere.md)\n```\n"
                              "## After\n[e](#after)\n")
        open(os.path.join(repo, "docs", "b.md"), "w").write("# B\n")
        assert problems(good, repo) == [], problems(good, repo)
        broken = os.path.join(repo, "README.md")
        open(broken, "w").write("[x](docs/missing.md) [y](docs/b.md#nope) [z](../shared/MODEL.md)\n")
        got = problems(broken, repo)
        assert len(got) == 4 and "no such file" in got[1] and "#nope" in got[2] and "leaves" in got[3], got


def main():
    repo = sys.argv[1]
    self_test()
    docs = [os.path.join(repo, "README.md")] + sorted(
        os.path.join(repo, "docs", f) for f in os.listdir(os.path.join(repo, "docs")) if f.endswith(".md"))
    bad, n = [], 0
    for d in docs:
        n += len(LINK.findall(prose(open(d, encoding="utf-8").read())))
        bad += problems(d, repo)
    for b in bad:
        print("FAIL", b)
    print(f"{len(docs)} documents, {n} links, {len(bad)} problems")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
