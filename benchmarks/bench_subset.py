"""Font subsetting: WeasyPrint with HarfBuzz's subset library against fontTools.

Run (needs libharfbuzz-subset0 installed, else it says so and stops):
``MPLBACKEND=Agg .venv/bin/python benchmarks/bench_subset.py [--repeat 4]``

Builds the thesis case once, then writes its outputs ``--repeat`` times with each
subsetter, alternated in the one process (WeasyPrint picks HarfBuzz when its module-level
``harfbuzz_subset`` handle is set; setting it to None makes it use fontTools), and prints
the PDF stage's CPU seconds (``render_pdf_bytes``), medians. README quotes the figures.
"""

from __future__ import annotations

import argparse
import logging
import statistics
import sys
import tempfile
import time
from pathlib import Path

from bopreport import pipeline
from bopreport.report import render

WORKBOOK = Path(__file__).resolve().parents[1] / "input_sheets" / "thesis_case.xlsx"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=4)
    args = ap.parse_args()
    import weasyprint.pdf.fonts as fonts

    harfbuzz = fonts.harfbuzz_subset
    if harfbuzz is None:
        print("libharfbuzz-subset0 is not installed: nothing to compare")
        return 1
    logging.getLogger("weasyprint").setLevel(logging.ERROR)  # the fontTools notice
    build = pipeline.build(WORKBOOK)
    spent: list[float] = []
    render_pdf_bytes = render.render_pdf_bytes

    def timed(*a, **k):
        t0 = time.process_time()
        pdf = render_pdf_bytes(*a, **k)
        spent.append(time.process_time() - t0)
        return pdf

    render.render_pdf_bytes = timed
    pipeline.write_outputs(build, tempfile.mkdtemp())  # warm: fonts, templates
    figures: dict[str, list[float]] = {"HarfBuzz": [], "fontTools": []}
    for _ in range(args.repeat):
        for name, handle in (("HarfBuzz", harfbuzz), ("fontTools", None)):
            fonts.harfbuzz_subset = handle
            pipeline.write_outputs(build, tempfile.mkdtemp())
            figures[name].append(spent[-1])
    for name, ts in figures.items():
        print(f"{name:9s} PDF stage {statistics.median(ts):6.2f} s CPU (median of {len(ts)})")
    saved = statistics.median(figures["fontTools"]) - statistics.median(figures["HarfBuzz"])
    print(f"HarfBuzz saves {saved:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
