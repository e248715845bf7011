"""The codecs a run compares, each as an encoder command and a decoder
command over files, and the settings each is swept over.

A sweep calls measure(codec, setting) for each setting, which runs the two
commands, measures them and returns the row (see sweep.py)."""
import json
import os
import shutil
from dataclasses import dataclass, field

from measure import run_checked

# Settings per sweep plan (clouds.sweep_plan): every setting costs one
# `sspc compare`, about 3 s per million points on one core, which is what the
# plans for the large clouds are cut to.
# Draco's quantization bits, and PCL's octree on the same grids. PCL stops at
# 2^14 cells per side: its encoder slows down with the octree depth, and the
# finer grids lie far above the D2 PSNR range sspc reaches.
DRACO_QP = {"full": list(range(8, 17)), "medium": [8, 9, 10, 12, 14, 16], "large": [10, 12, 14],
            "smoke": [8, 11]}
PCL_QP = {"full": list(range(8, 15)), "medium": [8, 9, 10, 12, 14], "large": [10, 12], "smoke": [8, 11]}
# sspc: --error as multiples of the noise sspc measures itself (its default;
# coarser steps trade D2 for rate; 16x to 64x reach the low rates of G-PCC
# trisoup on the small clouds), then smaller patch radii at that noise
# (more seeds), then --max-error at powers of two of the distance beyond which
# the default file codes points directly (the direct layer: every input point
# within it, outliers included), a step of about 6 dB like one Draco qp; the
# top of sspc's quality and rate range, which on LiDAR scans the radius does
# not reach (kitti: D2 PSNR falls with a smaller radius).
SSPC_ERROR_FACTORS = {"full": [4.0, 8.0, 16.0, 32.0, 64.0], "medium": [4.0, 8.0], "large": [4.0], "smoke": [4.0]}
SSPC_RADIUS_FACTORS = {"full": [0.7, 0.5], "medium": [0.7, 0.5], "large": [0.7], "smoke": []}
SSPC_MAX_ERROR_FACTORS = {"full": [2.0, 1.0, 0.5, 0.25], "medium": [], "large": [], "smoke": []}


@dataclass
class Setting:
    label: str
    args: list = field(default_factory=list)


class Codec:
    name = ""
    extension = ""

    def missing(self):
        """Why the codec cannot run here, or None."""
        return None

    def settings(self, cloud, plan):
        return []

    def sweep(self, cloud, plan, measure):
        return [measure(self, s) for s in self.settings(cloud, plan)]


class Sspc(Codec):
    name, extension = "sspc", ".sspc"

    def __init__(self, binary, extra_args=()):
        self.binary = binary
        self.extra_args = list(extra_args)  # given to every compress, before the setting's own

    def missing(self):
        return None if os.access(self.binary, os.X_OK) else f"no sspc executable at {self.binary}"

    def encode_argv(self, setting, src, dst):
        return [self.binary, "compress", src, "-o", dst, "-f", "-q", *self.extra_args, *setting.args]

    def decode_argv(self, src, dst):
        return [self.binary, "decompress", src, "-o", dst, "-f", "-q"]

    def sweep(self, cloud, plan, measure):
        """The default first; its file says which noise, radius and direct
        coding distance sspc chose, and the other settings are multiples of
        those."""
        default = measure(self, Setting("default"))
        info = json.loads(run_checked([self.binary, "info", default["encoded"], "--json"], "sspc info"))
        noise, radius, direct = info["error"], info["radius"], info["direct_error"]
        default["setting"] = f"error={noise:.3g} radius={radius:.3g} (default)"
        rows = [default]
        for f in SSPC_ERROR_FACTORS[plan]:
            rows.append(measure(self, Setting(f"error={f * noise:.3g} ({f:g}x noise)",
                                              ["--error", repr(f * noise)])))
        for f in SSPC_RADIUS_FACTORS[plan]:
            rows.append(measure(self, Setting(f"radius={f * radius:.3g} ({f:g}x default)",
                                              ["--error", repr(noise), "--radius", repr(f * radius)])))
        for f in SSPC_MAX_ERROR_FACTORS[plan]:
            rows.append(measure(self, Setting(f"max-error={f * direct:.3g} ({f:g}x direct distance)",
                                              ["--max-error", repr(f * direct)])))
        return rows


class Draco(Codec):
    name, extension = "draco", ".drc"

    def __init__(self):
        self.encoder, self.decoder = shutil.which("draco_encoder"), shutil.which("draco_decoder")

    def missing(self):
        if self.encoder and self.decoder:
            return None
        return "draco_encoder / draco_decoder not on PATH (Debian package `draco`)"

    def settings(self, cloud, plan):
        return [Setting(f"qp{qp} cl10", ["-qp", str(qp), "-cl", "10"]) for qp in DRACO_QP[plan]]

    def encode_argv(self, setting, src, dst):
        return [self.encoder, "-point_cloud", "-i", src, "-o", dst, *setting.args]

    def decode_argv(self, src, dst):
        return [self.decoder, "-i", src, "-o", dst]


class PclOctree(Codec):
    """PCL's OctreePointCloudCompression through bench/pcl/pcl_codec.cpp."""
    name, extension = "pcl_octree", ".pcloct"

    def __init__(self, binary):
        self.binary = binary

    def missing(self):
        if os.access(self.binary, os.X_OK):
            return None
        return f"no {self.binary}: built only when PCL is found (Debian package `libpcl-dev`)"

    def settings(self, cloud, plan):
        return [Setting(f"qp{qp} (step = side/2^{qp})", ["--qp", str(qp)]) for qp in PCL_QP[plan]]

    def encode_argv(self, setting, src, dst):
        return [self.binary, "encode", src, dst, *setting.args]

    def decode_argv(self, src, dst):
        return [self.binary, "decode", src, dst]


def make_codecs(names, sspc, pcl_codec, sspc_args=()):
    known = {"sspc": lambda: Sspc(sspc, sspc_args), "draco": Draco, "pcl": lambda: PclOctree(pcl_codec)}
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ValueError(f"unknown codec(s) {', '.join(unknown)}; known: {', '.join(known)}")
    return [known[n]() for n in names]


def describe_plans(clouds_of_plan):
    """The settings of each plan, in words, for the page; clouds_of_plan:
    plan -> which clouds get it."""
    def qps(values):
        return ", ".join(str(v) for v in values)
    lines = []
    for plan, who in clouds_of_plan.items():
        errors = ", ".join(f"{f:g}x" for f in SSPC_ERROR_FACTORS[plan])
        radii = ", ".join(f"{f:g}x" for f in SSPC_RADIUS_FACTORS[plan])
        bounds = ", ".join(f"{f:g}x" for f in SSPC_MAX_ERROR_FACTORS[plan])
        lines.append(f"{who}: sspc default, --error {errors} the measured noise"
                     + (f", --radius {radii} the default" if radii else "")
                     + (f", --max-error {bounds} the default's direct coding distance" if bounds else "")
                     + f"; Draco -qp {qps(DRACO_QP[plan])}; PCL qp {qps(PCL_QP[plan])}")
    return lines
