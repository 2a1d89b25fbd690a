"""The compiled model's disk cache follows every file its compiled code comes from."""

from __future__ import annotations

from pathlib import Path

from mozzi import dynamics, small_linalg, tyre
from mozzi.jit import dependency_digest, refresh_cache


class _Cache:
    def __init__(self, folder: Path) -> None:
        self.cache_path = str(folder)
        self.flushes = 0

    def flush(self) -> None:
        self.flushes += 1


class _Dispatcher:
    __name__ = "derivative"

    def __init__(self, folder: Path) -> None:
        self._cache = _Cache(folder)


def test_cache_flushed_when_a_dependency_changes(tmp_path: Path) -> None:
    source = tmp_path / "tyre_model.py"
    source.write_text("def force(): return 1.0\n")
    compiled = _Dispatcher(tmp_path)
    assert refresh_cache(compiled, [source])  # no digest yet: a cache of unknown origin
    assert not refresh_cache(compiled, [source])  # unchanged: the cache is kept
    assert compiled._cache.flushes == 1
    source.write_text("def force(): return 2.0\n")  # the tyre model edited
    assert refresh_cache(compiled, [source])
    assert compiled._cache.flushes == 2
    assert not refresh_cache(compiled, [source])


def test_without_a_disk_cache_nothing_happens(tmp_path: Path) -> None:
    assert not refresh_cache(lambda x: x, [__file__])


def test_the_state_derivative_cache_carries_the_tyre_digest() -> None:
    folder = getattr(getattr(dynamics.derivative_batch, "_cache", None), "cache_path", None)
    if folder is None:  # numba absent: plain Python, nothing cached
        return
    stamp = Path(folder) / "derivative_batch.dependencies.sha256"
    expected = dependency_digest([tyre.__file__, small_linalg.__file__])
    assert stamp.read_text().strip() == expected
