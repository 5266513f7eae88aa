"""Code and docs cite only files that are in the repository, and docs/command_line.md lists every
`gearcore` command with a link to a section that exists."""

import re
from pathlib import Path

from gear_core.cli import commands

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [*ROOT.glob("gear_core/**/*.py"), *ROOT.glob("pipelines/**/*.py"), *ROOT.glob("docs/*.md"),
           ROOT / "README.md", ROOT / "VALIDATION.md", ROOT / "BENCHMARKS.md"]


def anchor(heading: str) -> str:
    """GitHub's anchor of a Markdown heading."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_every_cited_document_exists():
    cited = re.compile(r"(?<![\w/.])((?:docs/)?[A-Za-z_]+\.md)\b(?!\()")
    missing = []
    for path in SOURCES:
        for name in set(cited.findall(path.read_text())):
            here = path.parent / name if path.parent.name == "docs" else None
            if not (ROOT / name).exists() and not (ROOT / "docs" / name).exists() and not (here and here.exists()):
                missing.append(f"{path.relative_to(ROOT)} cites {name}")
    assert not missing, missing


def test_command_line_page_lists_every_command_and_links_existing_sections():
    page = (ROOT / "docs" / "command_line.md").read_text()
    absent = [c for c in commands() if f"`gearcore {c} " not in page]
    assert not absent, f"docs/command_line.md misses {absent}"
    for doc, section in re.findall(r"\]\((\w+\.md)#([\w-]+)\)", page):
        headings = re.findall(r"^#+ (.+)$", (ROOT / "docs" / doc).read_text(), re.M)
        assert section in {anchor(h) for h in headings}, f"docs/{doc} has no section #{section}"
