"""``python -m tmd_design identify FILE``: the dominant growing mode of a recorded signal."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def main_identify(argv: list[str]) -> int:
    from .identify import SignalError, identify_file
    from .report.figures import Figures
    from .report.output import atomic_directory
    from .report.render import identification as render

    p = argparse.ArgumentParser(prog="tmd-design identify",
                                description="Identify frequency [Hz] and growth rate [1/s] of the dominant "
                                "growing mode in a CSV (time column or --sample-rate-hz) or WAV recording.")
    p.add_argument("file", type=Path)
    p.add_argument("--channel", help="column name (CSV) or channel index (WAV)")
    p.add_argument("--sample-rate-hz", type=float, help="for CSV files without a time column")
    p.add_argument("--t-start-s", type=float)
    p.add_argument("--t-end-s", type=float)
    p.add_argument("--out", type=Path, help="write identification.png, summary.json and report.md here")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    channel = int(args.channel) if args.channel is not None and args.channel.isdigit() else args.channel
    try:
        mode = identify_file(args.file, channel=channel, sample_rate_hz=args.sample_rate_hz,
                             t_start_s=args.t_start_s, t_end_s=args.t_end_s)
    except SignalError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    print(f"frequency_hz = {mode.frequency_hz:.6g} +/- {mode.frequency_std_hz:.2g}")
    print(f"growth_rate [1/s] = {mode.growth_rate_per_s:+.6g} +/- {mode.growth_rate_std_per_s:.2g}")
    print(f"damping_ratio_classical = {mode.damping_ratio_classical:+.6g}; damping_ratio_squeal = {mode.damping_ratio_squeal:+.6g}")
    if args.out:
        with atomic_directory(args.out) as tmp:
            text = render.mode_markdown(mode, Figures(tmp, "."), title="## Mode identified from the signal")
            (tmp / "report.md").write_text(f"# Identification: {args.file.name}\n\n" + text, encoding="utf-8")
            summary = {"identification": render.summary(mode)}
            (tmp / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False))
        if not args.quiet:
            print(f"written to {args.out}", file=sys.stderr)
    return 0 if mode.growing else 1
