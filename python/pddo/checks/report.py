"""What every check of ``pddo.checks`` ends with: ``report.json`` and ``report.md`` in the report
directory, the tables on stderr and the exit status of the verdict."""

from __future__ import annotations

import json
import sys
from pathlib import Path


def write_report(out: Path, report: dict, text: str, quiet: bool) -> int:
    """Write report.json and report.md (``text``), print the tables; the exit status."""
    (out / "report.json").write_text(json.dumps(report, indent=2))
    (out / "report.md").write_text(text)
    if not quiet:
        print(text.split("![")[0], file=sys.stderr)
        print(f"crosscheck: report in {out}", file=sys.stderr)
    return 0 if report["passed"] else 1
