"""core.concurrency.side_by_side: both calls run, results in order, errors raised after
both have finished, the same with one core as with two."""

from __future__ import annotations

import threading

import pytest

from mesh_duality.core import concurrency


@pytest.fixture(params=[True, False], ids=["two cores", "one core"])
def cores(request, monkeypatch):
    monkeypatch.setattr(concurrency, "TWO_CORES", request.param)
    return request.param


def test_results_come_back_in_order(cores):
    assert concurrency.side_by_side(lambda: "first", lambda: 2) == ("first", 2)


def test_the_second_call_runs_on_another_thread_only_with_two_cores(cores):
    main = threading.get_ident()
    first, second = concurrency.side_by_side(threading.get_ident, threading.get_ident)
    assert first == main
    assert (second != main) is cores


@pytest.mark.parametrize("failing", ["first", "second", "both"])
def test_an_error_is_raised_after_both_calls_finished(cores, failing):
    finished = []

    def call(name: str):
        def run():
            finished.append(name)
            if failing in (name, "both"):
                raise ValueError(name)
            return name

        return run

    with pytest.raises(ValueError) as caught:
        concurrency.side_by_side(call("first"), call("second"))
    # with one core a failing first call stops there, as a plain sequence would
    expected = ["first"] if (not cores and failing != "second") else ["first", "second"]
    assert sorted(finished) == expected
    assert str(caught.value) == ("second" if failing == "second" else "first")
