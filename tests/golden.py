"""Golden files: results.json and the CSVs of the three shipped examples, frozen.

A refactor must leave them unchanged (the README's Layout: "a refactor is proved by a
golden diff"). ``created``, the input's path-dependent fields and solver wall times are
dropped because they change on every run; everything else is compared to 1e-9 relative
(a change in the sixth digit is a behaviour change, well above the 1e-15 that a
reordered floating-point sum can move a value).

Regenerate, only for an intended behaviour change said in the commit message:
``python -m tests.golden``.
"""

from __future__ import annotations

import csv
import functools
import io
import json
import math
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "data" / "golden"
EXAMPLES = ("thesis_case", "surface_13_5_8_10k", "subsea_18_3_4_15k")
RTOL = 1e-9
ATOL = 1e-12  # values that are zero up to round-off (a flow at rest) [SI]


def _strip(value: Any) -> Any:
    """results.json without the fields that differ between two runs of the same build."""
    if isinstance(value, dict):
        return {k: _strip(v) for k, v in value.items() if k not in ("created", "wall_time_s")}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


@functools.cache
def example_build(stem: str):
    """One shipped example built by the pipeline, once per process: tests/test_golden.py
    and tests/test_report.py read the same thesis build (conftest.py keeps the two on one
    xdist worker). Readers must not modify it (its types are frozen dataclasses)."""
    from bopreport import pipeline

    return pipeline.build(ROOT / "input_sheets" / f"{stem}.xlsx")


def build_documents(stem: str, build=None) -> dict[str, str]:
    """``{file name: text}`` of one example's results.json and CSVs, as a build writes them
    (``build``: that example's BuildResult, else a fresh build)."""
    from bopreport import pipeline
    from bopreport.outputs import csv_bytes
    from bopreport.results_json import results_json

    if build is None:
        build = pipeline.build(ROOT / "input_sheets" / f"{stem}.xlsx")
    docs = {"results.json": json.dumps(_strip(results_json(build)), indent=1)}
    for sid, result in build.scenarios.items():
        header, rows = result.table()
        docs[f"{sid}.csv"] = csv_bytes(header, rows).decode()
    return docs


def _close(a: Any, b: Any) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a == b
    if isinstance(a, int | float) and isinstance(b, int | float):
        return math.isclose(a, b, rel_tol=RTOL, abs_tol=ATOL)
    return a == b


def diff_json(new: Any, old: Any, path: str = "") -> list[str]:
    """Every place where ``old`` is missing from ``new`` or differs beyond the tolerance."""
    if isinstance(old, dict) and isinstance(new, dict):
        # results.json may gain fields (docs/contract.md); none may change or disappear
        out = [f"{path}.{k}: missing" for k in old if k not in new]
        for k in old.keys() & new.keys():
            out += diff_json(new[k], old[k], f"{path}.{k}")
        return out
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{path}: {len(new)} items, golden {len(old)}"]
        return [
            d
            for i, (n, o) in enumerate(zip(new, old, strict=True))
            for d in diff_json(n, o, f"{path}[{i}]")
        ]
    return [] if _close(new, old) else [f"{path}: {new!r}, golden {old!r}"]


def diff_csv(new: str, old: str) -> list[str]:
    a, b = list(csv.reader(io.StringIO(new))), list(csv.reader(io.StringIO(old)))
    if a[:1] != b[:1] or len(a) != len(b):
        return [f"header or row count differ ({len(a)} vs {len(b)} rows)"]
    out = []
    for i, (ra, rb) in enumerate(zip(a[1:], b[1:], strict=True), start=2):
        for col, x, y in zip(a[0], ra, rb, strict=True):
            xv = float(x) if x else math.nan
            yv = float(y) if y else math.nan
            same = (math.isnan(xv) and math.isnan(yv)) or _close(xv, yv)
            if not same:
                out.append(f"row {i} {col}: {x}, golden {y}")
    return out


def main() -> None:
    for stem in EXAMPLES:
        folder = GOLDEN / stem
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.iterdir():
            old.unlink()
        for name, text in build_documents(stem).items():
            (folder / name).write_text(text, newline="")
        print(f"wrote {folder}")


if __name__ == "__main__":
    main()
