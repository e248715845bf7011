"""Checks that a run produced every number and that each is plausible:
finite, positive sizes and times, PSNR in a sane range, points out, shares
within [0, 1], bpp consistent with bytes. How fast is never checked."""
import argparse
import json
import math
import os
import sys

import micro
import results_csv

PSNR_RANGE_DB = (20.0, 200.0)
POSITIVE = ("points_in", "points_out", "bytes", "bpp", "encode_s", "decode_s", "encode_points_per_s",
            "decode_points_per_s", "encode_peak_rss_mib", "decode_peak_rss_mib", "spacing")
NON_NEGATIVE = ("d1_rmse", "d2_rmse", "hausdorff", "hausdorff_trimmed")
SHARES = ("share_d1_above_spacing", "share_d2_above_spacing")


def row_problems(row):
    name = f"{row['cloud']} / {row['codec']} / {row['setting']}"
    problems = []
    for column in POSITIVE:
        if not (math.isfinite(row[column]) and row[column] > 0):
            problems.append(f"{name}: {column} = {row[column]} is not a finite positive number")
    for column in NON_NEGATIVE:
        if not (math.isfinite(row[column]) and row[column] >= 0):
            problems.append(f"{name}: {column} = {row[column]} is not finite and >= 0")
    for column in SHARES:
        if not 0.0 <= row[column] <= 1.0:
            problems.append(f"{name}: {column} = {row[column]} is not a share in [0, 1]")
    for column in ("d1_psnr", "d2_psnr"):
        lo, hi = PSNR_RANGE_DB
        if not lo <= row[column] <= hi:
            problems.append(f"{name}: {column} = {row[column]} dB outside [{lo:g}, {hi:g}]")
    if row["bytes"] > 0 and abs(row["bpp"] - 8.0 * row["bytes"] / row["points_in"]) > 1e-3 * row["bpp"]:
        problems.append(f"{name}: bpp {row['bpp']} disagrees with {row['bytes']} bytes")
    if row["d2_rmse"] > row["d1_rmse"] * (1 + 1e-9):
        problems.append(f"{name}: D2 RMSE {row['d2_rmse']} above D1 RMSE {row['d1_rmse']}")
    return problems


def coverage_problems(rows, codecs, min_settings):
    problems = []
    for cloud in sorted({r["cloud"] for r in rows}):
        for codec in codecs:
            count = sum(1 for r in rows if r["cloud"] == cloud and r["codec"] == codec)
            if count < min_settings:
                problems.append(f"{cloud}: {codec} has {count} setting(s), expected at least {min_settings}")
    return problems


def micro_problems(results_dir):
    """The stage timings, when the run made them: every stage timed."""
    path = os.path.join(results_dir, "micro.csv")
    if not os.path.isfile(path):
        return []
    rows = micro.read_csv(path)
    problems = [] if rows else ["micro.csv: no stage"]
    for r in rows:
        for column in ("ms_per_run", "s_per_million_points"):
            value = float(r[column])
            if not (math.isfinite(value) and value > 0):
                problems.append(f"micro.csv: {r['stage']}: {column} = {r[column]} is not a finite positive number")
    return problems


def check(results_dir, min_settings):
    rows = results_csv.read_rows(os.path.join(results_dir, "rate_distortion.csv"))
    with open(os.path.join(results_dir, "run-info.json"), encoding="utf-8") as f:
        info = json.load(f)
    problems = [] if rows else ["no rows at all"]
    for row in rows:
        problems += row_problems(row)
    problems += coverage_problems(rows, info["codecs"], min_settings)
    problems += micro_problems(results_dir)
    for key in ("cpu", "cores", "compiler", "commit", "date"):
        if not info.get(key):
            problems.append(f"run-info.json: no {key}")
    return rows, problems


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results", help="directory with rate_distortion.csv and run-info.json")
    parser.add_argument("--min-settings", type=int, default=2, help="rows each codec needs per cloud")
    args = parser.parse_args()
    try:
        rows, problems = check(args.results, args.min_settings)
    except (OSError, ValueError, KeyError) as e:
        print(f"check: {args.results}: {e}", file=sys.stderr)
        return 1
    for p in problems:
        print(f"check: {p}", file=sys.stderr)
    if problems:
        return 1
    print(f"check: {len(rows)} rows, every number present and plausible", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
