# Stubs of marine._core.parallel (crates/marine-py/src/parallel.rs): the seed rule of a batch and the
# progress display of long calls.

from collections.abc import Callable

def run_seed(root_seed: int, index: int) -> int: ...
def set_progress(callback: Callable[[int, int], object] | None) -> None: ...
