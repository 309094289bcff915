"""The entry points turn numpy's huge-page advice off where the kernel would stall on it
(app.huge_pages)."""

from __future__ import annotations

import json

import pytest

from mesh_duality.app import huge_pages
from tests.cli_process import headless_env, python_output

# the settings' text as the kernel prints it (Documentation/admin-guide/mm/transhuge.rst)
ENABLED = {
    "always": "[always] madvise never",
    "madvise": "always [madvise] never",
    "never": "always madvise [never]",
}
DEFRAG = {
    "always": "[always] defer defer+madvise madvise never",
    "defer": "always [defer] defer+madvise madvise never",
    "defer+madvise": "always defer [defer+madvise] madvise never",
    "madvise": "always defer defer+madvise [madvise] never",
    "never": "always defer defer+madvise madvise [never]",
}


@pytest.mark.parametrize("mode", sorted(DEFRAG))
def test_the_selected_mode_is_the_bracketed_word(mode):
    assert huge_pages.selected(DEFRAG[mode]) == mode


def test_no_bracketed_word_selects_nothing():
    assert huge_pages.selected("always madvise never") is None


@pytest.mark.parametrize("enabled", sorted(ENABLED))
@pytest.mark.parametrize("defrag", sorted(DEFRAG))
def test_advice_stalls_only_where_a_fault_may_compact(enabled, defrag):
    # a madvised fault reclaims and compacts synchronously in these three modes; "defer"
    # wakes kcompactd and takes a small page, "never" never waits; with huge pages off
    # ("never") the advice does nothing at all
    expected = enabled != "never" and defrag in ("always", "madvise", "defer+madvise")
    assert huge_pages.advice_stalls(ENABLED[enabled], DEFRAG[defrag]) is expected


def test_unreadable_settings_leave_numpy_alone():
    assert not huge_pages.advice_stalls(None, DEFRAG["madvise"])
    assert not huge_pages.advice_stalls(ENABLED["madvise"], None)


CHILD = """
    import json, numpy as np
    try:
        from numpy._core.multiarray import _get_madvise_hugepage  # numpy >= 2
    except ImportError:
        from numpy.core.multiarray import _get_madvise_hugepage  # numpy 1.26 (the floor)
    from mesh_duality.app import huge_pages
    huge_pages.kernel_setting = lambda name: {{"enabled": {enabled!r}, "defrag": {defrag!r}}}[name]
    before = _get_madvise_hugepage()
    turned_off = huge_pages.avoid_compaction_stalls()
    print(json.dumps([before, turned_off, _get_madvise_hugepage()]))
"""


def _child(defrag: str, env_value: str | None) -> list[bool]:
    env = headless_env("NUMPY_MADVISE_HUGEPAGE")
    if env_value is not None:
        env["NUMPY_MADVISE_HUGEPAGE"] = env_value
    code = CHILD.format(enabled=ENABLED["madvise"], defrag=DEFRAG[defrag])
    return json.loads(python_output(code, env=env).splitlines()[-1])


def test_a_stalling_kernel_turns_the_advice_off():
    before, turned_off, after = _child("madvise", None)
    assert before is True  # numpy's own default on a kernel ≥ 4.6
    assert turned_off is True and after is False


def test_a_kernel_that_does_not_stall_keeps_the_advice():
    assert _child("defer", None) == [True, False, True]


@pytest.mark.parametrize("value", ["1", "0"])
def test_the_users_choice_is_kept(value):
    before, turned_off, after = _child("madvise", value)
    assert turned_off is False
    assert after is before is (value == "1")


def test_the_command_line_applies_the_policy():
    """``app.cli.main`` decides before any command runs: after ``--version`` (which exits
    in the parser) numpy's advice is what the kernel's settings call for."""
    settings = {"enabled": ENABLED["madvise"], "defrag": DEFRAG["madvise"]}
    code = f"""
        import json
        try:
            from numpy._core.multiarray import _get_madvise_hugepage
        except ImportError:
            from numpy.core.multiarray import _get_madvise_hugepage
        from mesh_duality.app import cli, huge_pages
        huge_pages.kernel_setting = {settings!r}.get
        try:
            cli.main(["--version"])
        except SystemExit:
            pass
        print(json.dumps(_get_madvise_hugepage()))
    """
    out = python_output(code, env=headless_env("NUMPY_MADVISE_HUGEPAGE"))
    assert json.loads(out.splitlines()[-1]) is False
