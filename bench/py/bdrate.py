"""Bjontegaard delta rate: the average rate difference of two rate-distortion
curves at equal quality, over the quality range both curves cover.

Each curve is log10(rate) as a function of PSNR, interpolated by a monotone
piecewise cubic (Fritsch-Carlson PCHIP) through its Pareto-optimal points, so
that a dominated operating point cannot bend the curve backwards. The two
interpolants are integrated exactly (two-point Gauss-Legendre is exact for
cubics) between the breakpoints of both curves."""
import math

GAUSS_NODES = (0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0))
# A narrower common range would make the average rest on a sliver of curve.
MIN_OVERLAP_DB = 0.5


def pareto_front(points):
    """(rate, psnr) pairs -> the points no other point beats on both, sorted
    by psnr. Non-finite or non-positive rates are left out."""
    usable = [(r, q) for r, q in points if r > 0 and math.isfinite(r) and math.isfinite(q)]
    usable.sort(key=lambda p: (p[0], -p[1]))
    front = []
    for rate, psnr in usable:
        if not front or psnr > front[-1][1]:
            front.append((rate, psnr))
    return front


class MonotoneCubic:
    """PCHIP interpolant through (x, y) with strictly increasing x."""

    def __init__(self, xs, ys):
        if len(xs) < 2:
            raise ValueError("a curve needs at least two points")
        self.xs, self.ys = list(xs), list(ys)
        self.slopes = self._slopes()

    def _slopes(self):
        xs, ys = self.xs, self.ys
        n = len(xs)
        secants = [(ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]) for i in range(n - 1)]
        if n == 2:
            return [secants[0], secants[0]]
        slopes = [0.0] * n
        for i in range(1, n - 1):
            s0, s1 = secants[i - 1], secants[i]
            if s0 * s1 <= 0:
                continue  # local extremum: a flat tangent keeps the curve monotone
            h0, h1 = xs[i] - xs[i - 1], xs[i + 1] - xs[i]
            w0, w1 = 2 * h1 + h0, h1 + 2 * h0
            slopes[i] = (w0 + w1) / (w0 / s0 + w1 / s1)
        slopes[0] = self._end_slope(xs[1] - xs[0], xs[2] - xs[1], secants[0], secants[1])
        slopes[-1] = self._end_slope(xs[-1] - xs[-2], xs[-2] - xs[-3], secants[-1], secants[-2])
        return slopes

    @staticmethod
    def _end_slope(h0, h1, s0, s1):
        """One-sided three-point slope, clipped so the end stays monotone."""
        slope = ((2 * h0 + h1) * s0 - h0 * s1) / (h0 + h1)
        if slope * s0 <= 0:
            return 0.0
        if s0 * s1 <= 0 and abs(slope) > 3 * abs(s0):
            return 3 * s0
        return slope

    def __call__(self, x):
        xs = self.xs
        i = 0
        while i < len(xs) - 2 and x > xs[i + 1]:
            i += 1
        h = xs[i + 1] - xs[i]
        t = (x - xs[i]) / h
        t2, t3 = t * t, t * t * t
        return ((2 * t3 - 3 * t2 + 1) * self.ys[i] + (t3 - 2 * t2 + t) * h * self.slopes[i]
                + (-2 * t3 + 3 * t2) * self.ys[i + 1] + (t3 - t2) * h * self.slopes[i + 1])


def _integral(curve, lo, hi, breaks):
    cuts = sorted({lo, hi, *[b for b in breaks if lo < b < hi]})
    total = 0.0
    for a, b in zip(cuts, cuts[1:]):
        total += (b - a) * sum(curve(a + g * (b - a)) for g in GAUSS_NODES) / 2
    return total


class BdRate:
    """Result: percent (None without an overlap), the overlap, and why not."""

    def __init__(self, percent, lo, hi, reason=""):
        self.percent, self.lo, self.hi, self.reason = percent, lo, hi, reason


def bd_rate(test_points, anchor_points):
    """Average rate change of test against anchor at equal PSNR, in percent
    (negative: test needs fewer bits). Points are (rate, psnr) pairs."""
    test, anchor = pareto_front(test_points), pareto_front(anchor_points)
    if not test or not anchor:
        return BdRate(None, None, None, "no usable operating point")
    lo = max(test[0][1], anchor[0][1])
    hi = min(test[-1][1], anchor[-1][1])
    if hi < lo:
        return BdRate(None, None, None, "the PSNR ranges do not overlap")
    if len(test) < 2 or len(anchor) < 2:
        return BdRate(None, None, None, "fewer than two Pareto-optimal operating points")
    if hi - lo < MIN_OVERLAP_DB:
        return BdRate(None, lo, hi, f"the PSNR ranges overlap by only {hi - lo:.2f} dB")
    curves = []
    for front in (test, anchor):
        curves.append(MonotoneCubic([q for _, q in front], [math.log10(r) for r, _ in front]))
    breaks = curves[0].xs + curves[1].xs
    mean_diff = (_integral(curves[0], lo, hi, breaks) - _integral(curves[1], lo, hi, breaks)) / (hi - lo)
    return BdRate(100.0 * (10.0 ** mean_diff - 1.0), lo, hi)
