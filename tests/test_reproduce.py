"""No drift: the committed results/ is what ``python -m harness reproduce`` writes."""

from __future__ import annotations

import csv
import json
import struct
from pathlib import Path

import numpy as np
import pytest

from harness.report.markdown import write_report
from harness.report.reproduce import FIGURES, TABLES, VIDEO, Results, write_tables

RESULTS = Path(__file__).resolve().parents[1] / "results"


@pytest.fixture(scope="module")
def regenerated_results(tmp_path_factory) -> tuple[Path, Results]:
    out = tmp_path_factory.mktemp("results")
    return out, write_tables(out)


@pytest.fixture(scope="module")
def regenerated(regenerated_results) -> Path:
    return regenerated_results[0]


def _rows(path: Path) -> list[list[str]]:
    with path.open() as fh:
        return list(csv.reader(fh))


def _same_table(new: Path, old: Path) -> None:
    a, b = _rows(new), _rows(old)
    assert a[0] == b[0], f"{old.name}: header changed"
    assert len(a) == len(b), f"{old.name}: {len(a) - 1} rows, committed {len(b) - 1}"
    for ra, rb in zip(a[1:], b[1:], strict=True):
        for va, vb in zip(ra, rb, strict=True):
            try:
                fa, fb = float(va), float(vb)
            except ValueError:
                assert va == vb, f"{old.name}: {va!r} != {vb!r}"
                continue
            assert np.isclose(fa, fb, rtol=1e-9, atol=1e-9), f"{old.name}: {fa!r} != {fb!r}"


@pytest.mark.parametrize("name", TABLES)
def test_committed_table_matches_the_code(regenerated: Path, name: str) -> None:
    old = RESULTS / name
    assert old.is_file(), f"results/{name} is missing: run python -m harness reproduce"
    new = regenerated / name
    if name.endswith(".json"):
        a = json.loads(new.read_text())["checks"]
        b = json.loads(old.read_text())["checks"]
        assert [c["name"] for c in a] == [c["name"] for c in b]
        for ca, cb in zip(a, b, strict=True):
            assert ca["passed"] == cb["passed"], ca["name"]
            assert ca["tolerance"] == pytest.approx(cb["tolerance"]), ca["name"]
            assert np.isclose(ca["value"], cb["value"], rtol=1e-6, atol=1e-9), ca["name"]
    else:
        _same_table(new, old)


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path.name} is not a PNG"
    return struct.unpack(">II", head[16:24])


@pytest.mark.parametrize("name", FIGURES)
def test_committed_figures_exist(name: str) -> None:
    png = RESULTS / name
    w, h = _png_size(png)
    assert w >= 1200 and h >= 800, f"{name}: {w}x{h} px"
    assert png.with_suffix(".svg").stat().st_size > 10_000
    assert name in (RESULTS / "REPORT.md").read_text()


def test_committed_video_is_small_and_linked() -> None:
    video = RESULTS / VIDEO
    assert 20_000 < video.stat().st_size < 1_000_000
    assert VIDEO in (RESULTS / "REPORT.md").read_text()


def test_committed_report_matches_the_code(regenerated_results) -> None:
    """REPORT.md's text (claims, measured summary, prose) is regenerated too. The validation
    rows are compared number by number through validation.json above (their last printed
    digit of a 1e-17 residual may differ between machines), and the relative link to
    docs/seed-notes.md depends on the output folder."""
    out, res = regenerated_results
    new = write_report(out, res).read_text().splitlines()
    old = (RESULTS / "REPORT.md").read_text().splitlines()
    checks = {f"| {c.name} |" for c in res.checks}
    assert len(new) == len(old)
    for a, b in zip(new, old, strict=True):
        if "seed-notes.md](" in b or any(b.startswith(c) for c in checks):
            continue
        assert a == b
