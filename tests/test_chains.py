"""List ranking of chains and cycles (core.chains) against a plain Python walk."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core.chains import order_chains


def _walk(successor: np.ndarray) -> dict[int, tuple[int, bool]]:
    """(distance to the end, on a cycle) of every element, by following pointers."""
    n = successor.shape[0]
    result = {}
    for start in range(n):
        seen = {start}
        steps, node = 0, start
        while successor[node] >= 0 and successor[node] not in seen:
            node = successor[node]
            seen.add(node)
            steps += 1
        result[start] = (steps, successor[node] >= 0)
    return result


def test_one_open_chain_by_hand():
    # 3 -> 0 -> 2 -> 1 (end)
    order = order_chains(np.array([2, -1, 1, 0]))
    np.testing.assert_array_equal(order.distance_to_end, [2, 0, 1, 3])
    assert not order.in_cycle.any()
    assert len(set(order.chain.tolist())) == 1


def test_a_cycle_is_cut_before_its_smallest_element():
    # 4 -> 2 -> 5 -> 4 is a cycle: cut before 2, so 2 comes first and 4 is its end
    successor = np.array([-1, -1, 5, -1, 2, 4])
    order = order_chains(successor)
    cycle = [2, 5, 4]
    assert order.in_cycle[cycle].all() and not order.in_cycle[[0, 1, 3]].any()
    np.testing.assert_array_equal(order.distance_to_end[cycle], [2, 1, 0])


@pytest.mark.parametrize("seed", range(5))
def test_random_chains_and_cycles_match_a_walk(seed):
    rng = np.random.default_rng(seed)
    n = 300
    perm = rng.permutation(n)
    successor = np.full(n, -1)
    cuts = np.sort(rng.choice(np.arange(1, n), size=25, replace=False))
    for k, part in enumerate(np.split(perm, cuts)):
        successor[part[:-1]] = part[1:]
        if k % 3 == 0 and part.size > 1:
            successor[part[-1]] = part[0]  # close every third piece into a cycle
    order = order_chains(successor, max_length=n)
    walked = _walk(successor)
    for i in range(n):
        steps, cyclic = walked[i]
        assert bool(order.in_cycle[i]) == cyclic
        if not cyclic:
            assert order.distance_to_end[i] == steps
    # every cycle's first element (largest distance) is its smallest
    for label in np.unique(order.chain[order.in_cycle]):
        members = np.flatnonzero(order.chain == label)
        first = members[np.argmax(order.distance_to_end[members])]
        assert first == members.min()
