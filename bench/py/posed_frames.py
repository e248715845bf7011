"""Bytes and D2 PSNR of synthetic LiDAR frames at the sensor's origin and
carried to a world pose, for two builds side by side (docs/results.md,
"Sweeps around a sensor anywhere").

  posed_frames.py --before BIN --after BIN [--pose x,y,z,yaw,pitch,roll] [--max-error E ...]

Each frame: `sspc synth --kind lidar --rings N --elevations uneven
--mount-height 1.8 --points N*1875` (about a sensor's columns per turn),
then the same frame with --pose. Prints a Markdown table."""
import argparse
import json
import os
import subprocess
import tempfile


def run(argv):
    done = subprocess.run(argv, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"failed ({done.returncode}): {' '.join(argv)}\n{done.stderr}")
    return done.stdout


def measure(sspc, cloud, args, scratch):
    encoded, decoded = os.path.join(scratch, "c.sspc"), os.path.join(scratch, "d.ply")
    run([sspc, "compress", cloud, "-o", encoded, "-f", "-q", "-T", "1", *args])
    run([sspc, "decompress", encoded, "-o", decoded, "-f", "-q"])
    info = json.loads(run([sspc, "info", encoded, "--json"]))
    m = json.loads(run([sspc, "compare", cloud, decoded, "--json"]))
    return info["file_bytes"], m["d2_psnr"], info["swept_points"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--before", required=True)
    p.add_argument("--after", required=True)
    p.add_argument("--pose", default="512300.5,4181200.25,35.7,0.7,0.02,-0.01")
    p.add_argument("--rings", default="16,32,64,128")
    p.add_argument("--max-error", type=float, action="append", default=None)
    args = p.parse_args()
    settings = [[]] + [["--max-error", repr(e)] for e in (args.max_error or [0.0436])]
    print("| rings | frame | setting | before B | before D2 | after B | after D2 | after swept | change |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="sspc-posed-") as scratch:
        for rings in args.rings.split(","):
            points = str(int(rings) * 1875)
            for frame, extra in (("origin", []), ("world", ["--pose", args.pose])):
                cloud = os.path.join(scratch, f"l{rings}-{frame}.ply")
                run([args.after, "synth", "-q", "-f", "-o", cloud, "--kind", "lidar", "--points", points,
                     "--rings", rings, "--elevations", "uneven", "--mount-height", "1.8", *extra])
                for s in settings:
                    b_bytes, b_d2, _ = measure(args.before, cloud, s, scratch)
                    a_bytes, a_d2, swept = measure(args.after, cloud, s, scratch)
                    label = " ".join(s) or "default"
                    print(f"| {rings} | {frame} | {label} | {b_bytes} | {b_d2:.2f} | {a_bytes} | {a_d2:.2f} | "
                          f"{swept} | {100 * (a_bytes - b_bytes) / b_bytes:+.1f} % |", flush=True)


if __name__ == "__main__":
    main()
