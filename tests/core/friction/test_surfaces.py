"""The surface memory (escher_core.friction.surfaces): SQLite round trip, inverse-variance
combination of agreeing estimates, replacement when the surface changed, confirmations counted,
forget, bad names refused."""
import math

import pytest

from escher_core.friction.surfaces import SurfaceMemory, check_surface_id, default_path, inverse_variance


def test_store_combine_replace_confirm_forget(tmp_path):
    memory = SurfaceMemory(tmp_path / "sub" / "surfaces.sqlite")
    assert memory.surfaces() == [] and memory.get("table") is None
    first = memory.store("table", 0.47, 0.004, 0.35, 0.01, 10.0)
    assert (first.mu_s, first.estimates) == (0.47, 1)
    again = memory.store("table", 0.474, 0.004, 0.36, 0.01, 20.0)     # agrees: combined
    assert again.mu_s == pytest.approx(0.472) and again.mu_s_sigma == pytest.approx(0.004 / math.sqrt(2))
    assert again.mu_k == pytest.approx(0.355) and again.estimates == 2
    changed = memory.store("table", 0.30, 0.004, 0.2, 0.01, 30.0)     # 30 sigma off: replaced
    assert changed.mu_s == 0.30 and changed.estimates == 1
    assert memory.confirm("table", 40.0).confirmations == 1
    assert memory.get("table").mu_s == 0.30
    # a second store object on the same file sees the same surfaces
    assert [s.id for s in SurfaceMemory(memory.path).surfaces()] == ["table"]
    assert memory.forget("table") and not memory.forget("table") and memory.get("table") is None
    with pytest.raises(ValueError, match="not known"):
        memory.confirm("table", 50.0)
    with pytest.raises(ValueError, match="mu_s_sigma"):
        memory.store("table", 0.4, 0.0, 0.3, 0.01, 0.0)


@pytest.mark.parametrize("name", ["", " table", "a" * 101, "tab\nle", 3])
def test_bad_surface_names_are_refused(name):
    with pytest.raises(ValueError, match="surface_id"):
        check_surface_id(name)


def test_inverse_variance_and_default_path(monkeypatch, tmp_path):
    assert inverse_variance(1.0, 1.0, 2.0, 1.0) == pytest.approx((1.5, 1 / math.sqrt(2)))
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    assert default_path() == tmp_path / "escher" / "surfaces.sqlite"
