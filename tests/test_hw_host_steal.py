"""The host's steal time, read from /proc/stat for a deadline stop's reason."""

from __future__ import annotations

import os
import sys

import pytest

from acromonk_bt.hw.host_steal import StealClock, held_s

# /proc/stat as a 2-CPU virtual machine shows it: steal is the 8th number of each cpu line
STAT = """cpu  5921772 3233963 616915 1860952 19776 0 27104 20046 0 0
cpu0 2855277 1613023 294584 1059764 2622 0 13326 10086 0 0
cpu1 3066494 1620940 322331 801187 17154 0 13777 {steal1} 0 0
intr 71341145 0 0 0
ctxt 1
"""


def test_steal_is_read_per_cpu_in_seconds_and_the_longest_hold_reported(tmp_path):
    path = tmp_path / "stat"
    path.write_text(STAT.format(steal1=9960))
    clock = StealClock(path)
    tick_s = 1.0 / os.sysconf("SC_CLK_TCK")
    before = clock.read()
    assert before == pytest.approx((10086 * tick_s, 9960 * tick_s))
    path.write_text(STAT.format(steal1=9963))  # the host held cpu1 for three clock ticks
    after = clock.read()  # the same open file, read again from its start
    clock.close()
    assert held_s(before, after) == pytest.approx(3 * tick_s)
    assert held_s(after, after) == 0.0


def test_no_proc_stat_means_no_reading_and_no_hold(tmp_path):
    clock = StealClock(tmp_path / "missing")
    assert clock.read() is None
    assert held_s(None, (1.0,)) == 0.0
    clock.close()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc/stat is Linux's")
def test_this_machine_reports_one_figure_per_cpu():
    clock = StealClock()
    reading = clock.read()
    clock.close()
    assert reading is not None and len(reading) == os.cpu_count()
    assert all(value >= 0.0 for value in reading)
