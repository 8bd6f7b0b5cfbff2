"""The per-thread memory budget (wr_set_memory_limit) from Python: a grid
over the budget is refused with WrinkleMemoryError naming both numbers, and
allowed again once the budget is lifted."""
import pytest

import wrinkle
from wrinkle import _lib

gl = pytest.importorskip("wrinkle.gl")


def test_grid_over_budget_is_refused():
    _lib.set_memory_limit(1000)
    try:
        assert _lib.memory_limit() == 1000
        with pytest.raises(wrinkle.errors.WrinkleMemoryError) as e:
            gl.Grid(nr=64, ntheta=256)
        assert "more than the memory limit of 1000 bytes" in str(e.value)
    finally:
        _lib.set_memory_limit(0)
    assert _lib.memory_limit() == 0
    gl.Grid(nr=64, ntheta=256)
