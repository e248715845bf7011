"""Checks of the BD-rate against cases with a known answer."""
import math
import unittest

from bdrate import MonotoneCubic, bd_rate, pareto_front

CURVE = [(0.5, 60.0), (1.0, 64.0), (2.0, 67.0), (4.0, 69.0), (8.0, 70.5)]


def scaled(points, factor):
    return [(r * factor, q) for r, q in points]


class BdRateTest(unittest.TestCase):
    def test_identical_curves_give_zero(self):
        self.assertAlmostEqual(bd_rate(CURVE, CURVE).percent, 0.0, places=9)

    def test_constant_rate_factor_is_recovered(self):
        self.assertAlmostEqual(bd_rate(scaled(CURVE, 2.0), CURVE).percent, 100.0, places=6)
        self.assertAlmostEqual(bd_rate(scaled(CURVE, 0.75), CURVE).percent, -25.0, places=6)

    def test_only_the_overlap_counts(self):
        # Both on one log-linear curve; the anchor's point above 67 dB lies
        # outside the test's range and the test's rate there is never guessed.
        test = [(1.0, 60.0), (2.0, 67.0)]
        anchor = [(1.0, 60.0), (2.0, 67.0), (4.0, 74.0)]
        result = bd_rate(test, anchor)
        self.assertAlmostEqual(result.percent, 0.0, places=9)
        self.assertEqual((result.lo, result.hi), (60.0, 67.0))

    def test_disjoint_ranges_have_no_value(self):
        result = bd_rate([(1.0, 50.0), (2.0, 55.0)], [(1.0, 60.0), (2.0, 65.0)])
        self.assertIsNone(result.percent)
        self.assertIn("overlap", result.reason)

    def test_one_point_has_no_value(self):
        result = bd_rate([(1.0, 65.0)], CURVE)
        self.assertIsNone(result.percent)
        self.assertIn("fewer than two", result.reason)

    def test_a_sliver_of_overlap_has_no_value(self):
        result = bd_rate([(1.0, 70.2), (2.0, 75.0)], CURVE)
        self.assertIsNone(result.percent)
        self.assertIn("only 0.30 dB", result.reason)

    def test_dominated_points_are_dropped(self):
        front = pareto_front([(1.0, 60.0), (2.0, 59.0), (3.0, 65.0), (float("nan"), 70.0)])
        self.assertEqual(front, [(1.0, 60.0), (3.0, 65.0)])

    def test_interpolant_is_exact_at_knots_and_monotone(self):
        xs = [q for _, q in CURVE]
        ys = [math.log10(r) for r, _ in CURVE]
        curve = MonotoneCubic(xs, ys)
        for x, y in zip(xs, ys):
            self.assertAlmostEqual(curve(x), y, places=12)
        samples = [curve(60.0 + 0.01 * i) for i in range(1051)]
        self.assertTrue(all(b >= a for a, b in zip(samples, samples[1:])))

    def test_linear_data_is_reproduced_between_knots(self):
        curve = MonotoneCubic([0.0, 1.0, 3.0], [1.0, 3.0, 7.0])
        self.assertAlmostEqual(curve(2.0), 5.0, places=12)


if __name__ == "__main__":
    unittest.main()
