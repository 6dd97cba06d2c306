"""Run directories → a pandas table → a Markdown report with PNG plots; generic over experiments.

The engine knows no paper by name: a paper's published values, claims with their checks, figure choices and
notes live in its registry file ``reports/papers/<paper>.yaml`` (read by :mod:`fsmc_lab.report.registry`, below
this package). One module per step, imports pointing one way:

- :mod:`~fsmc_lab.report.common` — missing values, cell normalisation, grouping, selection, formatting;
- :mod:`~fsmc_lab.report.load` — run directories → one row per run (:func:`load_runs`);
- :mod:`~fsmc_lab.report.tables` — the published comparison and the robustness table;
- :mod:`~fsmc_lab.report.checks` — claim rows → verdicts, and ``{{ ... }}`` note placeholders → numbers;
- :mod:`~fsmc_lab.report.plots`, :mod:`~fsmc_lab.report.contours` — the figures;
- :mod:`~fsmc_lab.report.sections` — the Markdown sections;
- :mod:`~fsmc_lab.report.write` — :func:`write_report`, which picks the sections from the paper's data.

Example (from a notebook or a script)::

    from fsmc_lab.report import load_runs, write_report
    df = load_runs(["multirun/2025-01-01/12-00-00-000000"])
    df[df.attrs["varying"] + ["status", "force_sse", "chattering_index"]]
    write_report(df, Path("reports/m99.md"), paper="marques1999")
"""

from fsmc_lab.report.checks import evaluate_check, evaluate_row, evaluate_rows, fill_template
from fsmc_lab.report.common import format_number
from fsmc_lab.report.contours import contour_laps_plot, contour_plot
from fsmc_lab.report.load import find_run_dirs, load_runs
from fsmc_lab.report.tables import compare_published, robustness_table
from fsmc_lab.report.write import write_report

_contour_laps_plot = contour_laps_plot  # the name tests/test_ellipse.py imports

__all__ = [
    "compare_published", "contour_laps_plot", "contour_plot", "evaluate_check", "evaluate_row", "evaluate_rows",
    "fill_template", "find_run_dirs", "format_number", "load_runs", "robustness_table", "write_report",
]
