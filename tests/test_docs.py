"""The documentation site: every page is in the nav, and the API reference renders every public name.

The site is built once per session with ``mkdocs build --strict`` (any warning fails: a broken link
or anchor, a page missing from the nav, a docstring that does not render). Skipped where the
``docs`` extra (mkdocs, mkdocs-material, mkdocstrings[python]) is not installed.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import naoopt

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
CONFIG = ROOT / "mkdocs.yml"
BUILD_MODULES = ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python")


def _missing_build_modules() -> list[str]:
    missing = []
    for name in BUILD_MODULES:
        try:
            found = importlib.util.find_spec(name) is not None
        except ModuleNotFoundError:  # a parent package is missing
            found = False
        if not found:
            missing.append(name)
    return missing


def _exports(stage: str) -> list[str]:
    """The public names of a stage: its ``__all__``, or for a module without one (``naoopt.codegen``)
    the functions and classes it defines whose names do not start with an underscore."""
    module = importlib.import_module(f"naoopt.{stage}")
    names = getattr(module, "__all__", None)
    if names is not None:
        return list(names)
    return [
        name
        for name, obj in vars(module).items()
        if not name.startswith("_")
        and (inspect.isfunction(obj) or inspect.isclass(obj))
        and obj.__module__ == module.__name__
    ]


def _nav_pages() -> list[str]:
    """Every page the nav of ``mkdocs.yml`` lists, relative to ``docs/``."""
    text = CONFIG.read_text()
    match = re.search(r"^nav:\s*\n((?:[ \t]+.*\n?|\s*\n)*)", text, re.MULTILINE)
    assert match, "mkdocs.yml has no nav"
    return re.findall(r"^\s*-\s*(?:[^:\n]+:\s*)?([\w./-]+\.md)\s*$", match.group(1), re.MULTILINE)


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    missing = _missing_build_modules()
    if missing:
        pytest.skip(f"the docs extra is not installed ({', '.join(missing)} missing): pip install -e '.[docs]'")
    out = tmp_path_factory.mktemp("site")
    run = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet", "-f", str(CONFIG), "-d", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=240,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},  # no banner about MkDocs 2
    )
    assert run.returncode == 0, f"mkdocs build --strict failed:\n{run.stdout[-4000:]}\n{run.stderr[-4000:]}"
    return out


def test_every_page_is_in_the_nav() -> None:
    nav = _nav_pages()
    pages = sorted(p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md"))
    assert sorted(set(nav)) == sorted(nav), (
        f"pages listed twice in the nav: {sorted({p for p in nav if nav.count(p) > 1})}"
    )
    assert not sorted(set(pages) - set(nav)), (
        f"pages missing from the nav of mkdocs.yml: {sorted(set(pages) - set(nav))}"
    )
    assert not sorted(set(nav) - set(pages)), f"nav entries without a page in docs/: {sorted(set(nav) - set(pages))}"


@pytest.mark.parametrize("stage", naoopt.STAGES)
def test_api_reference_renders_every_public_name(site: Path, stage: str) -> None:
    page = site / "api" / stage / "index.html"
    assert page.is_file(), f"no API reference page for naoopt.{stage} (expected docs/api/{stage}.md)"
    html = page.read_text()
    names = _exports(stage)
    assert names, f"naoopt.{stage} exports nothing"
    missing = [n for n in names if f'id="naoopt.{stage}.{n}"' not in html]
    assert not missing, f"naoopt.{stage}: public names not rendered in docs/api/{stage}.md: {missing}"
