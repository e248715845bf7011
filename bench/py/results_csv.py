"""The columns of bench/results/rate_distortion.csv, one row per (cloud,
codec, setting), and reading them back with their types."""
import csv
import math

TEXT_COLUMNS = ("cloud", "codec", "setting")
INT_COLUMNS = ("points_in", "points_out", "bytes")
COLUMNS = TEXT_COLUMNS + INT_COLUMNS + (
    "bpp",                       # 8 * bytes / points_in
    "encode_s", "decode_s",      # wall seconds of the encoder / decoder process
    "encode_points_per_s",       # points_in / encode_s
    "decode_points_per_s",       # points_out / decode_s
    "encode_peak_rss_mib", "decode_peak_rss_mib",
    "d1_rmse", "d2_rmse", "d1_psnr", "d2_psnr",  # from `sspc compare --json`
    "hausdorff", "hausdorff_trimmed",
    "spacing",                   # compare's threshold: the reference's median spacing
    "share_d1_above_spacing", "share_d2_above_spacing",
)
# How many significant digits a column keeps in the file.
DIGITS = {"bpp": 5, "encode_s": 4, "decode_s": 4, "encode_points_per_s": 4, "decode_points_per_s": 4,
          "encode_peak_rss_mib": 4, "decode_peak_rss_mib": 4}


def format_value(column, value):
    if column in TEXT_COLUMNS or column in INT_COLUMNS:
        return str(value)
    if value is None or not math.isfinite(value):
        return "inf" if value == math.inf else "nan"
    return f"{value:.{DIGITS.get(column, 6)}g}"


def write_rows(path, rows):
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(COLUMNS)
        for row in rows:
            writer.writerow([format_value(c, row[c]) for c in COLUMNS])


def parse_row(raw):
    row = {}
    for column in COLUMNS:
        text = raw[column]
        if column in TEXT_COLUMNS:
            row[column] = text
        elif column in INT_COLUMNS:
            row[column] = int(text)
        else:
            row[column] = float(text)
    return row


def read_rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: columns missing: {', '.join(missing)}")
        return [parse_row(raw) for raw in reader]
