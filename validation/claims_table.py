"""The README's claims table, written from a report's claims, so that no number in it is
copied by hand.

``python -m validation.claims_table REPORT.json`` prints the table of that report's claims
(Markdown); ``--keep FILE`` also writes the claims themselves (without their tests' details)
as JSON, and ``--readme README.md`` replaces the table between the README's two markers.
The README's table is the paper profile's run, kept in ``docs/claims.json`` (a test checks
that the README's table is the one written from it).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .claims import plain

BEGIN = "<!-- claims table: python -m validation.claims_table, from docs/claims.json -->"
END = "<!-- end of the claims table -->"
KEPT = ("claim", "paper", "regime", "verdict", "measured")
"""What of each claim the table (and docs/claims.json) keeps."""


def load(path) -> dict:
    """``{"profile", "commit", "wall_time_s", "claims"}`` from a report.json or a kept file."""
    d = json.loads(Path(path).read_text())
    return {"profile": d.get("profile"), "commit": d.get("commit"),
            "wall_time_s": d.get("wall_time_s"),
            "claims": [{k: c.get(k) for k in KEPT} for c in d["claims"]]}


def _cell(text) -> str:
    """One table cell: plain text (:func:`validation.claims.plain`), its bars escaped."""
    return plain(str(text)).replace("|", "\\|").replace("\n", " ")


def table(kept: dict) -> str:
    """The Markdown table of ``kept``'s claims: the claim and the paper's statement, the
    verdict (bold where it is decided), what was measured, and where."""
    rows = ["| the paper's claim | the paper | verdict | measured | where |",
            "|---|---|---|---|---|"]
    for c in kept["claims"]:
        v = c["verdict"]
        verdict = f"**{v}**" if v in ("reproduced", "not reproduced") else v
        rows.append(f"| {_cell(c['claim'])} | {_cell(c['paper'])} | {verdict} | "
                    f"{_cell(c['measured'])} | {_cell(c['regime'])} |")
    return "\n".join(rows)


def block(kept: dict) -> str:
    """The table between the README's markers, with the run it comes from."""
    minutes = (kept["wall_time_s"] or 0.0) / 60.0
    return (f"{BEGIN}\n\n{table(kept)}\n\n*The {kept['profile']} profile's report, "
            f"{minutes:.0f} min on 2 cores.*\n\n{END}")


def rewrite(text: str, kept: dict) -> str:
    """``text`` (the README) with its claims table replaced; ``ValueError`` without markers."""
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ValueError(f"the README needs one '{BEGIN}' line and one '{END}' after it")
    head, rest = text.split(BEGIN)
    return head + block(kept) + rest.split(END, 1)[1]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.claims_table",
                                description="The README's claims table from a report.json.")
    p.add_argument("report", help="a report.json (or a file kept with --keep)")
    p.add_argument("--keep", help="also write the claims (no test details) to this JSON file")
    p.add_argument("--readme", help="replace the table between this README's markers")
    args = p.parse_args(argv)
    try:
        kept = load(args.report)
        if args.readme:
            readme = Path(args.readme)
            readme.write_text(rewrite(readme.read_text(), kept))
    except (OSError, ValueError, KeyError) as exc:
        print(f"python -m validation.claims_table: {exc}", file=sys.stderr)
        return 2
    if args.keep:
        Path(args.keep).write_text(json.dumps(kept, indent=1, ensure_ascii=False) + "\n")
    if not args.readme:
        print(table(kept))
    return 0


if __name__ == "__main__":
    sys.exit(main())
