"""Every relative link of README.md and docs/*.md resolves: the file exists and, for a link into a
Markdown page, the anchor names one of its headings (GitHub's heading slugs)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
CODE_BLOCK = re.compile(r"```.*?```", flags=re.S)


def heading_anchors(page: Path) -> set[str]:
    """The anchors GitHub gives the headings of ``page`` (repeated slugs get -1, -2, ...)."""
    anchors: set[str] = set()
    counts: dict[str, int] = {}
    for line in CODE_BLOCK.sub("", page.read_text(encoding="utf-8")).splitlines():
        heading = re.match(r"#+\s+(.*)", line)
        if heading is None:
            continue
        slug = re.sub(r"[^\w\- ]", "", heading.group(1).strip().lower()).replace(" ", "-")
        seen = counts.get(slug, 0)
        counts[slug] = seen + 1
        anchors.add(slug if seen == 0 else f"{slug}-{seen}")
    return anchors


def broken_links(page: Path, root: Path = ROOT) -> list[str]:
    """The links of ``page`` that do not resolve, named with the page (relative to ``root``)."""
    broken = []
    for link in LINK.findall(CODE_BLOCK.sub("", page.read_text(encoding="utf-8"))):
        if re.match(r"[a-z][a-z0-9+.-]*:", link):  # http:, https:, mailto:
            continue
        path, _, anchor = link.partition("#")
        target = (page.parent / path).resolve() if path else page
        if not target.exists():
            broken.append(f"{page.relative_to(root)}: {link} (no such file)")
        elif anchor and target.suffix == ".md" and anchor not in heading_anchors(target):
            broken.append(f"{page.relative_to(root)}: {link} (no such heading)")
    return broken


def test_every_relative_link_of_the_docs_resolves() -> None:
    assert len(PAGES) > 1
    broken = [problem for page in PAGES for problem in broken_links(page)]
    assert not broken, broken


def test_the_link_check_sees_a_broken_link(tmp_path: Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("# Title\n\n[ok](#title) [gone](missing.md) [bad](#nowhere)\n",
                    encoding="utf-8")
    assert broken_links(page, tmp_path) == ["page.md: missing.md (no such file)",
                                            "page.md: #nowhere (no such heading)"]
