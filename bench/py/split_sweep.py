"""sspc's sweep on the tuning and checking halves of bench/clouds-split.txt,
without the peers: lighter than bench/run.sh, for judging a change to the
defaults on both halves.

  split_sweep.py run --sspc BIN --out rows.csv [--half tuning|checking] [--only a,b]
  split_sweep.py report BEFORE.csv AFTER.csv
  split_sweep.py peers ROWS.csv [ROWS.csv ...] [--peers peers.csv]
  split_sweep.py targets ROWS.csv [ROWS.csv ...] [--peers peers.csv]

`run` measures, per cloud, the default, --error 4x and 8x the noise the
default measured (the range near the noise floor), --error 16x, 32x and 64x
(the low-rate end) and --max-error 2, 1, 0.5 and 0.25 times the default's
direct coding distance (the rest of the bench's sweep); every distortion figure comes from `sspc compare --json`.
`report` prints, per cloud and half, the BD-rate of AFTER against BEFORE on
D2 and D1 PSNR over both ranges, the default's bytes and D2, and the decoded
point count over the input's at every setting.
`peers` prints, per cloud of the rows that peers.csv has G-PCC trisoup rows
for, the lowest D2 PSNR sspc and trisoup reach and sspc's BD-rate on D2
against G-PCC trisoup and octree over the range they share (rows of several
files are pooled: a sweep and a run of extra settings).
`targets` prints, per cloud that peers.csv has, sspc's BD-rate against each
peer the rate targets name: D2 against G-PCC octree near the noise floor and
over the whole sweep, D2 against G-PCC trisoup and Draco, and D1 against
G-PCC octree (over the range each pair shares; "—" with the reason where
they share none)."""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

import bdrate

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
FIELDS = ["half", "cloud", "setting", "points_in", "points_out", "bytes", "d1_psnr", "d2_psnr", "error",
          "radius", "direct_error", "seeds", "direct_points"]
ERROR_FACTORS = [4.0, 8.0, 16.0, 32.0, 64.0]
MAX_ERROR_FACTORS = [2.0, 1.0, 0.5, 0.25]
NEAR_FLOOR = ("default", "error 4x", "error 8x")


def read_list(path):
    entries = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if line:
                half, name, source = line
                entries.append((half, name, source))
    return entries


def run(argv, capture=True):
    done = subprocess.run(argv, capture_output=capture, text=True)
    if done.returncode != 0:
        raise SystemExit(f"failed ({done.returncode}): {' '.join(argv)}\n{done.stderr if capture else ''}")
    return done.stdout


def cloud_path(sspc, source, data, cache):
    kind, _, rest = source.partition(":")
    if kind == "data":
        return os.path.join(data, rest)
    if kind != "synth":
        raise SystemExit(f"unknown source {source}")
    parts = rest.split(":", 3)
    scene, points, seed = parts[:3]
    variants = parts[3].split(",") if len(parts) > 3 else []
    path = os.path.join(cache, source.replace(":", "_").replace(",", "+") + ".ply")
    if not os.path.exists(path):
        plain = path + ".plain.ply"
        run([sspc, "synth", "-o", plain, "--points", points, "--kind", scene, "--seed", seed, "-f"])
        if variants:
            run([sys.executable, os.path.join(HERE, "variants.py"), plain, path, *variants, "--seed", seed])
            os.remove(plain)
        else:
            os.replace(plain, path)
    return path


def measure(sspc, path, args, scratch):
    encoded, decoded = os.path.join(scratch, "c.sspc"), os.path.join(scratch, "d.ply")
    run([sspc, "compress", path, "-o", encoded, "-f", "-q", "--attributes", "none", *args])
    run([sspc, "decompress", encoded, "-o", decoded, "-f", "-q"])
    info = json.loads(run([sspc, "info", encoded, "--json"]))
    m = json.loads(run([sspc, "compare", path, decoded, "--json"]))
    return {"points_in": m["points_ref"], "points_out": m["points_test"], "bytes": info["file_bytes"],
            "d1_psnr": m["d1_psnr"], "d2_psnr": m["d2_psnr"], "error": info["error"], "radius": info["radius"],
            "direct_error": info["direct_error"], "seeds": info["seeds"], "direct_points": info["direct_points"]}


def sweep(args):
    entries = [e for e in read_list(args.list) if (not args.half or e[0] == args.half)
               and (not args.only or e[1] in args.only.split(","))]
    os.makedirs(args.cache, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory(prefix="sspc-split-") as scratch:
        for half, name, source in entries:
            path = cloud_path(args.sspc, source, args.data, args.cache)
            default = measure(args.sspc, path, [], scratch)
            settings = [("default", default)]
            noise, direct = default["error"], default["direct_error"]
            for f in ERROR_FACTORS:
                settings.append((f"error {f:g}x", measure(args.sspc, path, ["--error", repr(f * noise)], scratch)))
            for f in MAX_ERROR_FACTORS:
                settings.append((f"max-error {f:g}x",
                                 measure(args.sspc, path, ["--max-error", repr(f * direct)], scratch)))
            for label, row in settings:
                rows.append({"half": half, "cloud": name, "setting": label, **row})
                print(f"{half:9} {name:22} {label:16} {row['bytes']:>9} B  D2 {row['d2_psnr']:6.2f}  "
                      f"points {row['points_out'] / row['points_in']:.3f}", file=sys.stderr, flush=True)
            with open(args.out, "w", newline="", encoding="utf-8") as f:
                writer = csv.DictWriter(f, FIELDS)
                writer.writeheader()
                writer.writerows(rows)


def load(path):
    clouds = {}
    with open(path, encoding="utf-8") as f:
        for r in csv.DictReader(f):
            clouds.setdefault((r["half"], r["cloud"]), []).append(r)
    return clouds


def curve(rows, metric, near_floor):
    return [(float(r["bytes"]), float(r[metric])) for r in rows if not near_floor or r["setting"] in NEAR_FLOOR]


def percent(result):
    return f"{result.percent:+.1f} %" if result.percent is not None else "—"


def report(args):
    before, after = load(args.before), load(args.after)
    print("| half | cloud | BD-rate D2, near floor | D2, whole sweep | D1, whole sweep | default bytes | "
          "default D2 dB | points out / in, every setting |")
    print("|---|---|---:|---:|---:|---:|---:|---|")
    for key in sorted(after, key=lambda k: (k[0] != "tuning", k[1])):
        if key not in before:
            continue
        b, a = before[key], after[key]
        near = bdrate.bd_rate(curve(a, "d2_psnr", True), curve(b, "d2_psnr", True))
        whole = bdrate.bd_rate(curve(a, "d2_psnr", False), curve(b, "d2_psnr", False))
        d1 = bdrate.bd_rate(curve(a, "d1_psnr", False), curve(b, "d1_psnr", False))
        bd, ad = b[0], a[0]

        def ratios(rows):
            values = [int(r["points_out"]) / int(r["points_in"]) for r in rows]
            return f"{min(values):.2f}–{max(values):.2f}"
        print(f"| {key[0]} | {key[1]} | {percent(near)} | {percent(whole)} | {percent(d1)} | "
              f"{int(bd['bytes']):,} → {int(ad['bytes']):,} | {float(bd['d2_psnr']):.2f} → {float(ad['d2_psnr']):.2f} | "
              f"{ratios(b)} → {ratios(a)} |")


def read_peer_curves(path, metric="d2_psnr"):
    curves = {}
    with open(path, encoding="utf-8") as f:
        for r in csv.DictReader(f):
            curves.setdefault(r["cloud"], {}).setdefault(r["codec"], []).append(
                (float(r["bpp"]), float(r[metric])))
    return curves


def pooled_rows(paths):
    rows = {}
    for path in paths:
        for key, cloud_rows in load(path).items():
            rows.setdefault(key[1], {}).update({r["setting"]: r for r in cloud_rows})
    return rows


def sspc_curve(rows, metric, near_floor=False):
    return [(8 * float(r["bytes"]) / int(r["points_in"]), float(r[metric])) for r in rows.values()
            if not near_floor or r["setting"] in NEAR_FLOOR]


def bd_cell(ours, theirs):
    if not theirs:
        return "no rows"
    result = bdrate.bd_rate(ours, theirs)
    return percent(result) if result.percent is not None else f"— ({result.reason})"


def targets(args):
    rows = pooled_rows(args.rows)
    d2, d1 = read_peer_curves(args.peers), read_peer_curves(args.peers, "d1_psnr")
    print("| cloud | D2 vs G-PCC octree, near floor | D2 vs G-PCC octree, whole sweep | D2 vs G-PCC trisoup | "
          "D2 vs Draco | D1 vs G-PCC octree |")
    print("|---|---:|---:|---:|---:|---:|")
    for cloud in sorted(c for c in rows if c in d2):
        cells = [bd_cell(sspc_curve(rows[cloud], "d2_psnr", True), d2[cloud].get("gpcc_octree")),
                 bd_cell(sspc_curve(rows[cloud], "d2_psnr"), d2[cloud].get("gpcc_octree")),
                 bd_cell(sspc_curve(rows[cloud], "d2_psnr"), d2[cloud].get("gpcc_trisoup")),
                 bd_cell(sspc_curve(rows[cloud], "d2_psnr"), d2[cloud].get("draco")),
                 bd_cell(sspc_curve(rows[cloud], "d1_psnr"), d1[cloud].get("gpcc_octree"))]
        print(f"| {cloud} | " + " | ".join(cells) + " |")


def peers(args):
    rows = {}
    for path in args.rows:
        for key, cloud_rows in load(path).items():
            rows.setdefault(key[1], {}).update({r["setting"]: r for r in cloud_rows})
    peer = read_peer_curves(args.peers)
    print("| cloud | lowest D2 dB, sspc | lowest D2 dB, trisoup | BD-rate D2 vs trisoup | over dB | "
          "BD-rate D2 vs G-PCC octree | over dB |")
    print("|---|---:|---:|---:|---|---:|---|")
    for cloud in sorted(rows):
        if "gpcc_trisoup" not in peer.get(cloud, {}):
            continue
        ours = [(8 * float(r["bytes"]) / int(r["points_in"]), float(r["d2_psnr"])) for r in rows[cloud].values()]
        cells = [f"{min(d for _, d in ours):.2f}", f"{min(d for _, d in peer[cloud]['gpcc_trisoup']):.2f}"]
        for codec in ("gpcc_trisoup", "gpcc_octree"):
            result = bdrate.bd_rate(ours, peer[cloud].get(codec, []))
            span = f"{result.lo:.1f}–{result.hi:.1f}" if result.lo is not None else result.reason
            cells += [percent(result), span]
        print(f"| {cloud} | " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("--sspc", default=os.path.join(SOURCE, "build", "tools", "sspc"))
    r.add_argument("--out", required=True)
    r.add_argument("--list", default=os.path.join(SOURCE, "bench", "clouds-split.txt"))
    r.add_argument("--data", default=os.path.join(SOURCE, "..", "shared", "data"))
    r.add_argument("--cache", default=os.path.join(tempfile.gettempdir(), "sspc-split-clouds"),
                   help="where generated clouds are kept between runs")
    r.add_argument("--half", choices=["tuning", "checking"])
    r.add_argument("--only", default="")
    p = sub.add_parser("report")
    p.add_argument("before")
    p.add_argument("after")
    q = sub.add_parser("peers")
    q.add_argument("rows", nargs="+")
    q.add_argument("--peers", default=os.path.join(SOURCE, "..", "shared", "peers", "peers.csv"))
    t = sub.add_parser("targets")
    t.add_argument("rows", nargs="+")
    t.add_argument("--peers", default=os.path.join(SOURCE, "..", "shared", "peers", "peers.csv"))
    args = parser.parse_args()
    {"run": sweep, "report": report, "peers": peers, "targets": targets}[args.command](args)


if __name__ == "__main__":
    main()
