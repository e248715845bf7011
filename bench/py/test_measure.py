"""Peak memory of a child process is that process's, by both routes."""
import os
import sys
import tempfile
import unittest

from measure import BenchError, PinnedRunner

# Touches 64 MiB so the resident set certainly exceeds it.
ALLOCATE = [sys.executable, "-c", "b = bytearray(64 << 20); b[::4096] = b'x' * len(b[::4096])"]


class PinnedRunnerTest(unittest.TestCase):
    def setUp(self):
        self.scratch = tempfile.mkdtemp()
        self.runner = PinnedRunner("0", self.scratch)

    def tearDown(self):
        for name in os.listdir(self.scratch):
            os.remove(os.path.join(self.scratch, name))
        os.rmdir(self.scratch)

    def test_wait4_reports_the_child_peak(self):
        cost = self.runner._run_wait4(ALLOCATE, "allocate")
        self.assertGreater(cost.peak_rss_kib, 64 * 1024)
        self.assertGreater(cost.seconds, 0)

    @unittest.skipUnless(os.access("/usr/bin/time", os.X_OK), "no GNU time")
    def test_gnu_time_agrees_with_wait4(self):
        by_time = self.runner._run_gnu_time(ALLOCATE, "allocate").peak_rss_kib
        by_wait4 = self.runner._run_wait4(ALLOCATE, "allocate").peak_rss_kib
        self.assertGreater(by_time, 64 * 1024)
        self.assertLess(abs(by_time - by_wait4), 0.2 * by_wait4)

    def test_failure_names_the_step(self):
        with self.assertRaises(BenchError) as raised:
            self.runner.run([sys.executable, "-c", "import sys; sys.exit(3)"], "cloud x: encode")
        self.assertIn("cloud x: encode", str(raised.exception))
        self.assertIn("exited 3", str(raised.exception))


if __name__ == "__main__":
    unittest.main()
