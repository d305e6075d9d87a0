# Type stub for alhazen.dask (docs/python.md).
from os import PathLike
from typing import Any, Iterable, Sequence, Union

import numpy as np

RESULT_DTYPE: np.dtype

def solve(S: Any, L: Any, center: Any = ..., radius: Any = ..., *, path: str = ..., bits: int = ...,
          threads: int = ...) -> dict[str, Any]: ...
def generate_to_files(directory: Union[str, PathLike], families: Union[str, Iterable[str], None] = ...,
                      count: int = ..., seed: int = ..., shards: int = ..., *, client: Any = ..., format: str = ...,
                      path: str = ..., bits: int = ..., threads: int = ..., prefix: str = ...) -> list[dict[str, Any]]: ...
def concatenate_files(paths: Sequence[Union[str, PathLike]], out: Union[str, PathLike]) -> int: ...
