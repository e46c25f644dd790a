"""The study's executors: a scheduler address checked before any work, a pool no larger
than the usable CPUs."""

from __future__ import annotations

import pytest

from bopreport.errors import InputError
from bopreport.studies import executors
from tests.conftest import THESIS


@pytest.mark.parametrize(
    "address",
    [
        "tcp://10.0.0.5:8786",
        "10.0.0.5:8786",
        "tls://sched.example:8786",
        "[::1]:8786",
        "inproc://10.0.0.5/1234/1",  # LocalCluster(processes=False), tests/test_uncertainty.py
    ],
)
def test_a_dask_address_is_accepted(address):
    assert executors.check_scheduler(f" {address} ") == address


@pytest.mark.parametrize(
    "address", ["garbage", "tcp://host", "http://host:8786", "tcp://host:0", "tcp://h:99999", ""]
)
def test_a_malformed_address_is_invalid_input(address):
    with pytest.raises(InputError, match="is not a Dask scheduler address"):
        executors.study_executor(None, address)


def test_a_garbage_scheduler_is_exit_2_before_any_work(run_cli, tmp_path, monkeypatch):
    """Before the fix the build ran its scenarios and then stopped at the first sample
    with 'internal error: ValueError: missing port number', exit 3."""
    monkeypatch.setenv("BOPREPORT_SCHEDULER", "garbage")
    out = tmp_path / "out"
    done = run_cli("build", THESIS, "-o", out)
    assert done.returncode == 2, done.stderr
    assert "'garbage' is not a Dask scheduler address" in done.stderr
    assert "internal error" not in done.stderr and "Traceback" not in done.stderr
    assert not out.exists()  # refused before the work: nothing was made


def test_the_pool_is_capped_by_the_usable_cpus(monkeypatch):
    monkeypatch.setattr(executors, "usable_cpus", lambda: 2)
    assert executors.pool_size(None) == 2
    assert executors.pool_size(1) == 1
    assert executors.pool_size(1000) == 2  # not 1000 forked processes for a 10-run study
