"""Google Benchmark JSON of sspc_micro_bench -> micro.csv, one row per stage."""
import csv
import json
import sys

COLUMNS = ("stage", "points", "ms_per_run", "s_per_million_points", "reached")
# Fields of every benchmark entry; the other numbers are the stage's own
# counters, which say what it reached.
COMMON = {"family_index", "per_family_instance_index", "repetitions", "repetition_index", "threads",
          "iterations", "real_time", "cpu_time", "points", "s_per_Mpt"}


def rows_from_json(path):
    with open(path, encoding="utf-8") as f:
        report = json.load(f)
    rows = []
    for b in report["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        reached = "; ".join(f"{k} {v:.4g}" for k, v in sorted(b.items())
                            if k not in COMMON and isinstance(v, (int, float)))
        rows.append({"stage": b["name"].split("/")[0], "points": int(b["points"]),
                     "ms_per_run": f"{b['real_time'] * unit:.4g}",
                     "s_per_million_points": f"{b['s_per_Mpt']:.4g}", "reached": reached})
    return rows


def write_csv(path, rows):
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, COLUMNS)
        writer.writeheader()
        writer.writerows(rows)


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: micro.py BENCHMARK.json OUT.csv")
    write_csv(sys.argv[2], rows_from_json(sys.argv[1]))
