"""The tests' own time bounds (tests/limits.py): a bound that runs out says which, how long, and the load."""

import re
import subprocess
import time

import pytest

from limits import Deadline, communicate, run, stretched

SAID = re.compile(r"ran past \d+ s \(load \d+\.\d on \d+ cores\)$")


def test_a_command_past_its_bound_fails_naming_it_the_bound_and_the_load():
    with pytest.raises(AssertionError) as failure:
        run(["sleep", "30"], 0.3)
    assert str(failure.value).startswith("'sleep 30' ran past") and SAID.search(str(failure.value))


def test_a_process_past_its_bound_is_killed_and_named():
    process = subprocess.Popen(["sleep", "30"])
    with pytest.raises(AssertionError, match="the sleeper ran past"):
        communicate(process, 0.3, "the sleeper")
    assert process.poll() is not None  # killed, not left behind


def test_a_deadline_passes_within_its_bound_and_fails_past_it():
    deadline = Deadline(0.2)
    deadline.check("a quick loop")
    time.sleep(stretched(0.2) + 0.1)
    with pytest.raises(AssertionError) as failure:
        deadline.check("a slow loop")
    assert str(failure.value).startswith("a slow loop ran past") and SAID.search(str(failure.value))

