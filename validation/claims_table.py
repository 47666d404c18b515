"""The README's claims table, written from a report's claims, so that no number in it is
copied by hand.

``python -m validation.claims_table REPORT.json`` prints the table of that report's claims
(Markdown); ``--keep FILE`` also writes the claims themselves (without their tests' details)
as JSON, and ``--readme README.md`` replaces the table between the README's two markers (the
paper profile's claims only: the README's table is that profile's).
The README's table is the paper profile's run, kept in ``docs/claims.json`` (a test checks
that the README's table is the one written from it).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from latticeimpact.interop.io import write_atomic

from .claims import plain

BEGIN = "<!-- claims table: python -m validation.claims_table, from docs/claims.json -->"
END = "<!-- end of the claims table -->"
KEPT = ("claim", "paper", "regime", "verdict", "measured")
"""What of each claim the table (and docs/claims.json) keeps."""


def load(path) -> dict:
    """``{"profile", "commit", "claims"}`` from a report.json or a kept file; ``ValueError``
    (naming the file) for one that is not a report's: not JSON, or without a list of claims
    that each have a claim and a verdict."""
    try:
        d = json.loads(Path(path).read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not JSON ({exc})") from None
    claims = d.get("claims") if isinstance(d, dict) else None
    if not (isinstance(claims, list) and claims and all(
            isinstance(c, dict) and isinstance(c.get("claim"), str)
            and isinstance(c.get("verdict"), str) for c in claims)):
        raise ValueError(f"{path} has no list of claims, each with its claim and verdict: "
                         "give a report.json (python -m validation.report writes one)")
    return {"profile": d.get("profile"), "commit": d.get("commit"),
            "claims": [{k: c.get(k) for k in KEPT} for c in claims]}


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
    """The table between the README's markers, with the profile it comes from."""
    return (f"{BEGIN}\n\n{table(kept)}\n\n*From the {kept['profile']} profile's report "
            f"(its run times: docs/performance.md).*\n\n{END}")


README_PROFILE = "paper"
"""The profile whose claims the README's table gives: the one that decides every claim."""


def rewrite(text: str, kept: dict) -> str:
    """``text`` (the README) with its claims table replaced; ``ValueError`` without markers,
    or for claims of another profile than :data:`README_PROFILE`."""
    if kept["profile"] != README_PROFILE:
        raise ValueError(f"the README's table is the {README_PROFILE} profile's; these claims "
                         f"are the {kept['profile']} profile's (--keep and the printed table "
                         "take any profile)")
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ValueError(f"the README needs one '{BEGIN}' line and one '{END}' after it")
    head, rest = text.split(BEGIN)
    return head + block(kept) + rest.split(END, 1)[1]


def _writable_file(path, name):
    """``ValueError`` naming ``name`` unless ``path`` can be written (its folder exists)."""
    folder = Path(path).resolve().parent
    if not folder.is_dir():
        raise ValueError(f"{name} {str(path)!r}: its folder {folder} does not exist")
    if not os.access(folder, os.W_OK) or (Path(path).exists() and not os.access(path, os.W_OK)):
        raise ValueError(f"{name} {str(path)!r} cannot be written")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation.claims_table",
                                description="The README's claims table from a report.json.")
    p.add_argument("report", help="a report.json (or a file kept with --keep)")
    p.add_argument("--keep", help="also write the claims (no test details) to this JSON file")
    p.add_argument("--readme", help="replace the table between this README's markers")
    args = p.parse_args(argv)
    try:               # everything is checked and written out before any file is changed
        kept = load(args.report)
        text = rewrite(Path(args.readme).read_text(), kept) if args.readme else None
        for name, path in (("--keep", args.keep), ("--readme", args.readme)):
            if path:
                _writable_file(path, name)
        if args.keep:
            write_atomic(args.keep, json.dumps(kept, indent=1, ensure_ascii=False) + "\n")
        if args.readme:
            write_atomic(args.readme, text)
    except (OSError, ValueError) as exc:
        print(f"python -m validation.claims_table: {exc}", file=sys.stderr)
        return 2
    if not args.readme:
        print(table(kept))
    return 0


if __name__ == "__main__":
    sys.exit(main())
