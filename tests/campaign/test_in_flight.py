"""The dry run's progress: which unfinished jobs a live process runs, how far they are and how long they have
left."""

from __future__ import annotations

import os

import pytest

from cone_mj import rundir
from cone_mj.campaign import in_flight
from cone_mj.campaign import queue as cq
from cone_mj.core.progress import spoken
from tests.campaign.test_queue import SPEC, fake_run

linux = pytest.mark.skipif(
    not in_flight.PROC_LOCKS.is_file(), reason="needs the kernel's lock table (/proc/locks)"
)


@linux
def test_a_run_counts_as_running_only_while_a_process_holds_its_lock(tmp_path):
    d = fake_run(tmp_path / "run", "cne", 0, 2)
    assert not in_flight.running(d)  # no lock file yet
    with rundir.lock(d):
        assert in_flight.running(d)
        assert not in_flight.running(fake_run(tmp_path / "other", "cne", 1, 2))
    # the file stays, the lock went with its holder
    assert (d / rundir.LOCK).is_file() and not in_flight.running(d)


def test_the_lock_table_is_matched_by_device_and_inode_not_by_the_pid_in_the_file(tmp_path):
    d = fake_run(tmp_path / "run", "cne", 0, 2)
    (d / rundir.LOCK).write_text("1\n")  # a pid written by a process long gone
    st = (d / rundir.LOCK).stat()
    table = tmp_path / "locks"
    device = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}"
    table.write_text(f"1: FLOCK  ADVISORY  WRITE 77 {device}:{st.st_ino + 1} 0 EOF\n")
    assert not in_flight.running(d, table)
    table.write_text(f"1: FLOCK  ADVISORY  WRITE 77 {device}:{st.st_ino} 0 EOF\n")
    assert in_flight.running(d, table)
    assert not in_flight.running(d, tmp_path / "no-such-table")


def test_the_summary_reads_generations_pace_and_time_left(tmp_path):
    d = fake_run(tmp_path / "run", "cne", 0)  # protocol.generations=1 in fake_run's config
    config = rundir.read_config(d)
    config["protocol"]["generations"] = 10
    (d / rundir.CONFIG).unlink()
    rundir.write_config(d, config)
    (d / rundir.METRICS).write_text("generation,seconds\n0,90\n1,100\n2,130\n")
    assert in_flight.summary(d) == (
        "3 of 10 generations done; 100 s a generation, median of the last 3; about 12 min left"
    )
    (d / rundir.METRICS).write_text("generation,seconds\n0,90\n1,x\n")  # a damaged cell is left out
    assert (
        in_flight.summary(d)
        == "2 of 10 generations done; 90 s a generation, median of the last 1; about 12 min left"
    )
    # a test suite shared the machine, then it had it alone
    slow_then_quiet = [400] * 5 + [60] * in_flight.RECENT
    (d / rundir.METRICS).write_text(
        "generation,seconds\n" + "".join(f"{g},{s}\n" for g, s in enumerate(slow_then_quiet))
    )
    config["protocol"]["generations"] = 25
    (d / rundir.CONFIG).unlink()
    rundir.write_config(d, config)
    assert (
        in_flight.summary(d)
        == "15 of 25 generations done; 60 s a generation, median of the last 10; about 10 min left"
    )
    (d / rundir.METRICS).write_text("")
    assert in_flight.summary(d) == "no generation done"
    (d / rundir.CONFIG).write_text("a: [")
    (d / rundir.METRICS).write_text("generation\n0\n")
    assert in_flight.summary(d) == "1 generation done"


@pytest.mark.parametrize(
    ("seconds", "text"),
    [
        (40, "40 s"),
        (700, "12 min"),
        (7800, "2 h 10 min"),
        (3599, "1 h 0 min"),
        (float("nan"), "unknown"),
        (-1, "unknown"),
    ],
)
def test_durations_read_as_a_person_writes_them(seconds, text):
    assert spoken(seconds) == text


@linux
def test_the_dry_run_marks_the_job_another_process_runs_and_says_how_far_it_is(tmp_path, capsys):
    spec = tmp_path / "campaign.yaml"
    spec.write_text(SPEC)
    work = tmp_path / "work"
    live = fake_run(work / "tiny" / "cne_team2_seed0", "cne", 0, 0)
    fake_run(work / "tiny" / "ccga_team2_seed0", "ccga", 0, 0)  # interrupted, nobody runs it
    with rundir.lock(live):
        assert cq.main([str(spec), "--work", str(work), "--dry-run"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("running  tiny/cne_team2_seed0") and out[0].endswith(
        "(0 of 1 generations done)"
    ), out
    assert out[1].startswith("resume   tiny/ccga_team2_seed0"), out
    assert out[-1].endswith("4 to collect, resume or run (1 of them running now)"), out
