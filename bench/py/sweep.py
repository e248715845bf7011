"""Runs every codec at its sweep of settings on every cloud, pinned to the
bench cores, and writes rate_distortion.csv and run-info.json.

Every distortion figure comes from `sspc compare REF TEST --json`, the same
code for every codec; the encoder and decoder are each one timed process."""
import argparse
import concurrent.futures
import json
import os
import re
import shlex
import shutil
import signal
import sys
import tempfile
import time

import clouds as cloud_sources
import codec_commands
import results_csv
import run_info
from measure import BenchError, PinnedRunner, run_checked

GENERATED = {"full": [("relief", 1_000_000), ("city", 1_000_000), ("relief", 10_000_000),
                      ("city", 10_000_000)],
             "smoke": [("relief", 60_000)]}


def log(message):
    print(message, file=sys.stderr, flush=True)


class CloudMeasurer:
    """measure(codec, setting) for one cloud times the encoder and the
    decoder one after the other on the pinned cores; the comparisons, which
    are untimed and single threaded, run afterwards two at a time."""

    COMPARE_WORKERS = 2

    def __init__(self, cloud, runner, sspc, scratch):
        self.cloud, self.runner, self.sspc, self.scratch = cloud, runner, sspc, scratch
        self.count = 0

    def __call__(self, codec, setting):
        self.count += 1
        stem = os.path.join(self.scratch, re.sub(r"[^\w.-]", "_", f"{self.cloud.name}-{codec.name}-{self.count}"))
        encoded, decoded = stem + codec.extension, stem + ".decoded.ply"
        what = f"{self.cloud.name}: {codec.name} {setting.label}"
        enc = self.runner.run(codec.encode_argv(setting, self.cloud.path, encoded), what + ": encode")
        dec = self.runner.run(codec.decode_argv(encoded, decoded), what + ": decode")
        log(f"  {codec.name:10} {setting.label:40} {os.path.getsize(encoded):>10} bytes  "
            f"enc {enc.seconds:6.2f} s  dec {dec.seconds:6.2f} s")
        return {"cloud": self.cloud.name, "codec": codec.name, "setting": setting.label,
                "bytes": os.path.getsize(encoded), "encoded": encoded, "decoded": decoded,
                "costs": (enc, dec)}

    def _compare(self, pending):
        what = f"{pending['cloud']}: {pending['codec']} {pending['setting']}: compare"
        metrics = json.loads(run_checked([self.sspc, "compare", self.cloud.path, pending["decoded"], "--json"],
                                         what))
        os.remove(pending["decoded"])
        return make_row(pending, metrics)

    def complete(self, pending_rows):
        started = time.monotonic()
        with concurrent.futures.ThreadPoolExecutor(self.COMPARE_WORKERS) as pool:
            rows = list(pool.map(self._compare, pending_rows))
        log(f"  compared {len(rows)} outputs with the reference in {time.monotonic() - started:.0f} s")
        return rows


def make_row(pending, m):
    n_in, n_out, size = m["points_ref"], m["points_test"], pending["bytes"]
    enc, dec = pending["costs"]
    return {
        "cloud": pending["cloud"], "codec": pending["codec"], "setting": pending["setting"],
        "points_in": n_in, "points_out": n_out, "bytes": size,
        "bpp": 8.0 * size / n_in,
        "encode_s": enc.seconds, "decode_s": dec.seconds,
        "encode_points_per_s": n_in / enc.seconds, "decode_points_per_s": n_out / dec.seconds,
        "encode_peak_rss_mib": enc.peak_rss_kib / 1024.0, "decode_peak_rss_mib": dec.peak_rss_kib / 1024.0,
        "d1_rmse": m["d1_rmse"], "d2_rmse": m["d2_rmse"], "d1_psnr": m["d1_psnr"], "d2_psnr": m["d2_psnr"],
        "hausdorff": m["hausdorff"], "hausdorff_trimmed": m["hausdorff_trimmed"], "spacing": m["threshold"],
        "share_d1_above_spacing": m["share_d1_above_threshold"],
        "share_d2_above_spacing": m["share_d2_above_threshold"],
    }


def usable_codecs(args):
    codecs = []
    for codec in codec_commands.make_codecs(args.codecs.split(","), args.sspc, args.pcl_codec,
                                              shlex.split(args.sspc_args)):
        reason = codec.missing()
        if reason:
            log(f"skipping {codec.name}: {reason}")
        else:
            codecs.append(codec)
    if not any(c.name == "sspc" for c in codecs):
        raise BenchError("sspc itself cannot run: nothing to compare")
    return codecs


def cloud_list(args, plan, scratch):
    found = [] if plan == "smoke" else cloud_sources.scan_clouds(args.data)
    if plan != "smoke" and not found:
        log(f"no scans at {args.data}: generated clouds only")
    wanted = set(args.only.split(",")) if args.only else None
    found = [c for c in found if wanted is None or c.name in wanted]
    for kind, points in GENERATED[plan]:
        name = cloud_sources.generated_name(kind, points)
        if wanted is not None and name not in wanted:
            continue
        log(f"generating {kind} cloud of {points} points")
        found.append(cloud_sources.generated_cloud(args.sspc, scratch, kind, points))
    return found


def sweep_cloud(cloud, plan, codecs, measure):
    log(f"{cloud.name}: {cloud.points} points ({cloud.origin}), {plan} sweep")
    pending = []
    for codec in codecs:
        codec_rows = codec.sweep(cloud, plan, measure)
        for row in codec_rows:
            os.remove(row.pop("encoded"))
        pending += codec_rows
    return measure.complete(pending)


def run(args):
    plan = "smoke" if args.smoke else "full"
    os.makedirs(args.out, exist_ok=True)
    scratch = tempfile.mkdtemp(prefix="sspc-bench-", dir=args.work)
    started = time.monotonic()
    try:
        runner = PinnedRunner(args.cores, scratch)
        info = run_info.collect(args.source, args.build, runner.pinned_to, runner.memory_source, plan)
        codecs = usable_codecs(args)
        info["codecs"] = [c.name for c in codecs]
        rows = []
        for cloud in cloud_list(args, plan, scratch):
            rows += sweep_cloud(cloud, "smoke" if plan == "smoke" else cloud.sweep_plan(),
                                codecs, CloudMeasurer(cloud, runner, args.sspc, scratch))
            # Rewritten after every cloud, so an interrupted run keeps what it measured.
            results_csv.write_rows(os.path.join(args.out, "rate_distortion.csv"), rows)
        info["sweep_seconds"] = round(time.monotonic() - started, 1)
        with open(os.path.join(args.out, "run-info.json"), "w", encoding="utf-8") as f:
            json.dump(info, f, indent=2)
            f.write("\n")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def stop_on_sigterm():
    """A terminated run still removes its scratch directory."""
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))


def main():
    stop_on_sigterm()
    here = os.path.dirname(os.path.abspath(__file__))
    source = os.path.dirname(os.path.dirname(here))
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--smoke", action="store_true", help="one small generated cloud, two settings per codec")
    parser.add_argument("--codecs", default="sspc,draco,pcl", help="comma-separated: sspc, draco, pcl")
    parser.add_argument("--source", default=source, help="the sspc source tree")
    parser.add_argument("--build", default=os.path.join(source, "build"), help="its build tree")
    parser.add_argument("--sspc", help="the sspc executable (default BUILD/tools/sspc)")
    parser.add_argument("--pcl-codec", help="sspc_pcl_codec (default BUILD/bench/pcl/sspc_pcl_codec)")
    parser.add_argument("--data", default=os.path.join(source, "..", "shared", "data"), help="scans (*.ply)")
    parser.add_argument("--out", default=os.path.join(source, "bench", "results"), help="CSV directory")
    parser.add_argument("--work", default=None, help="scratch directory parent (default: system temp)")
    parser.add_argument("--cores", default="0,1", help="CPU list for taskset")
    parser.add_argument("--only", default="", help="comma-separated cloud names to run (e.g. kitti-000000,"
                        "synth-relief-1M); default every scan and generated cloud")
    parser.add_argument("--sspc-args", default="", help="extra arguments for every sspc compress, "
                        "e.g. \"--atoms 32\" to sweep another default")
    args = parser.parse_args()
    args.sspc = args.sspc or os.path.join(args.build, "tools", "sspc")
    args.pcl_codec = args.pcl_codec or os.path.join(args.build, "bench", "pcl", "sspc_pcl_codec")
    try:
        run(args)
    except (BenchError, ValueError) as e:
        log(f"bench: error: {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
