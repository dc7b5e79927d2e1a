#!/usr/bin/env python3
"""cpu_quota.usable_cpus (render threads and compile jobs) against fake cgroup trees: cgroup v2's cpu.max, v1's
cfs_quota_us/cfs_period_us, a quota on a parent cgroup, and no cgroup files at all.

    test_cpu_quota.py --work DIR [unittest arguments]
"""
import os
import shutil
import sys
import tempfile
import unittest
from pathlib import Path

import project_paths  # noqa: E402  (puts the grader and casework on sys.path)
from cpu_quota import usable_cpus  # noqa: E402

WORK = None  # --work: the build tree's folder for these tests


class RenderThreadsTests(unittest.TestCase):
    def setUp(self):
        self.root = Path(tempfile.mkdtemp(dir=WORK))
        self.addCleanup(shutil.rmtree, self.root, True)
        self.proc = self.root / "proc-self-cgroup"
        self.proc.write_text("0::/\n")

    def v2(self, text: str, path: str = "") -> None:
        folder = self.root / "sys" / path
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "cpu.max").write_text(text + "\n")

    def threads(self, affinity: int = 8) -> int:
        return usable_cpus(self.root / "sys", self.proc, affinity=affinity)

    def test_no_quota_is_every_cpu_the_process_may_use(self):
        self.v2("max 100000")
        self.assertEqual(self.threads(affinity=8), 8)
        self.assertEqual(self.threads(affinity=3), 3)

    def test_half_a_cpu_is_one_thread(self):
        self.v2("50000 100000")
        self.assertEqual(self.threads(), 1)

    def test_two_and_a_half_cpus_are_two_threads(self):
        self.v2("250000 100000")
        self.assertEqual(self.threads(), 2)

    def test_a_quota_above_the_affinity_is_the_affinity(self):
        self.v2("800000 100000")
        self.assertEqual(self.threads(affinity=2), 2)

    def test_missing_files_are_the_affinity_count(self):
        self.assertEqual(self.threads(affinity=5), 5)
        self.assertEqual(usable_cpus(self.root / "nothing", self.root / "no-proc-file", affinity=4), 4)
        real = usable_cpus(self.root / "nothing", self.root / "no-proc-file")
        self.assertEqual(real, len(os.sched_getaffinity(0)))

    def test_the_tightest_quota_of_the_process_s_cgroup_and_its_parents_counts(self):
        self.proc.write_text("0::/container/grader\n")
        self.v2("max 100000", "container/grader")
        self.v2("150000 100000", "container")
        self.assertEqual(self.threads(), 1)
        self.v2("400000 100000", "container")
        self.v2("300000 100000", "container/grader")
        self.assertEqual(self.threads(), 3)

    def test_cgroup_v1_quota_and_period(self):
        self.proc.write_text("4:memory:/x\n2:cpu,cpuacct:/docker/abc\n0::/\n")
        folder = self.root / "sys" / "cpu,cpuacct" / "docker" / "abc"
        folder.mkdir(parents=True)
        (folder / "cpu.cfs_period_us").write_text("100000\n")
        (folder / "cpu.cfs_quota_us").write_text("-1\n")
        self.assertEqual(self.threads(affinity=6), 6)  # -1: no quota
        (folder / "cpu.cfs_quota_us").write_text("250000\n")
        self.assertEqual(self.threads(affinity=6), 2)

    def test_cgroup_v1_mounted_at_the_container_s_own_cgroup(self):
        # Without a cgroup namespace /proc/self/cgroup names the host's path; the container's
        # /sys/fs/cgroup/cpu is its own cgroup, so the mount's root holds the quota.
        self.proc.write_text("3:cpu:/docker/0123456789\n")
        folder = self.root / "sys" / "cpu"
        folder.mkdir(parents=True)
        (folder / "cpu.cfs_period_us").write_text("100000\n")
        (folder / "cpu.cfs_quota_us").write_text("50000\n")
        self.assertEqual(self.threads(), 1)

    def test_unreadable_text_is_no_quota(self):
        self.v2("garbage")
        self.assertEqual(self.threads(affinity=4), 4)
        self.v2("100000 0")
        self.assertEqual(self.threads(affinity=4), 4)


if __name__ == "__main__":
    WORK = project_paths.command_line_folders("work", required=False).get("work")
    unittest.main(verbosity=2)
