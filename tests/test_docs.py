"""The documentation builds without a warning and shows no reST or MyST markup as text.

One Sphinx build (the API reference, the Markdown pages and the executed
gallery) in a temporary copy of ``docs/``, so that generated pages never land
in the source tree; every check reads its output.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import hybrid

ROOT = Path(__file__).resolve().parents[1]

# Markup that a renderer which does not understand it leaves as text: reST
# roles and directives, cross-reference targets with their "~", MyST roles and
# $$ math, MkDocs admonitions and mkdocstrings' "::: module" blocks.
RAW_MARKUP = re.compile(
    r":(?:class|func|meth|attr|mod|obj|data|exc|math|ref|doc|term):[`~\w]"
    r"|\.\. [a-z][a-z-]*::"
    r"|`~?(?:hybrid|models|analysis)\.[\w.]+`"
    r"|\{(?:class|func|meth|attr|mod|obj|data|math|ref|doc)\}[`~\w]"
    r"|\$\$"
    r"|^!!! |^::: "
)
HTML_TAG = re.compile(r"<[^>]+>")


def _text_lines(html: str) -> list[str]:
    """The page's text, line by line, without tags and entities decoded for ``<``/``>``."""
    text = HTML_TAG.sub("", html).replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
    return [line.strip() for line in text.splitlines()]


def test_documentation_builds_without_warnings_and_renders_all_markup(tmp_path):
    pytest.importorskip("sphinx", reason="Sphinx is not installed (pip install '.[docs]')")
    source, out = tmp_path / "docs", tmp_path / "html"
    shutil.copytree(
        ROOT / "docs",
        source,
        ignore=shutil.ignore_patterns("_build", "generated", "auto_examples", "__pycache__"),
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", source, out],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr[-6000:]

    pages = [p for p in out.rglob("*.html") if not {"_sources", "_downloads"} & set(p.parts)]
    raw = [
        f"{page.relative_to(out)}: {line[:160]}"
        for page in pages
        for line in _text_lines(page.read_text(encoding="utf-8"))
        if RAW_MARKUP.search(line)
    ]
    assert not raw, "raw markup in the built pages:\n" + "\n".join(raw[:40])

    # every public name of the framework has its page, and its math is typeset
    api = out / "api" / "generated"
    missing = [name for name in hybrid.__all__ if not (api / f"hybrid.{name}.html").is_file()]
    assert not missing, f"no API page for hybrid.{missing}"
    assert '<div class="math' in (api / "hybrid.HybridSystem.html").read_text(encoding="utf-8")
    # the Markdown pages' $...$ math and figures
    started = (out / "getting-started.html").read_text(encoding="utf-8")
    assert '<span class="math' in started and '<div class="math' in started
    figures = re.findall(r'<img[^>]+src="([^"]+)"', started)
    assert figures and all((out / f).is_file() for f in figures), figures
    # the gallery ran every example and kept its figures
    examples = sorted(p.stem for p in (ROOT / "docs" / "examples").glob("plot_*.py"))
    assert len(examples) >= 4
    for name in examples:
        page = (out / "auto_examples" / f"{name}.html").read_text(encoding="utf-8")
        assert "sphx-glr-single-img" in page or "sphx-glr-multi-img" in page, name
