# Type stub for the alhazen package (docs/python.md).
from os import PathLike
from typing import Any, Iterable, Sequence, Union

import numpy as np
import numpy.typing as npt

_Vec = Union[npt.ArrayLike, Sequence[float], Sequence[str]]
_Path = Union[str, PathLike]

REFLECTS: int
SHADOWED: int
INVALID: int
ERROR: int
STATUS: dict[int, str]
STATUS_CODES: dict[str, int]
FLAGS: dict[str, int]
FAMILIES: tuple[str, ...]
MAX_BITS: int

def version() -> str: ...
def flag_names(bits: int) -> list[str]: ...

class SolveResult:
    status: npt.NDArray[np.uint8]
    flags: npt.NDArray[np.uint16]
    n: npt.NDArray[np.float64]
    lo: npt.NDArray[np.float64]
    hi: npt.NDArray[np.float64]
    exact: npt.NDArray[np.bool_]
    errors: list[tuple[int, str]]
    enclosure_text: npt.NDArray[np.object_] | None
    def __len__(self) -> int: ...
    def status_names(self) -> list[str]: ...

class ClassifyResult:
    status: npt.NDArray[np.uint8]
    flags: npt.NDArray[np.uint16]
    def __len__(self) -> int: ...

class GenerateResult(dict[str, Any]):
    def family_names(self) -> list[str]: ...
    def to_pandas(self) -> Any: ...

def solve(S: _Vec, L: _Vec, center: _Vec = ..., radius: npt.ArrayLike = ..., *, path: str = ..., bits: int = ...,
          threads: int = ..., numbers: str = ..., enclosure_text: bool = ...) -> SolveResult: ...
def classify(S: _Vec, L: _Vec, center: _Vec = ..., radius: npt.ArrayLike = ..., *, threads: int = ...,
             numbers: str = ...) -> ClassifyResult: ...
def generate(families: Union[str, Iterable[str], None] = ..., count: int = ..., seed: int = ...,
             shard: tuple[int, int] = ..., *, path: str = ..., bits: int = ..., threads: int = ...,
             frame: bool = ...) -> Any: ...
def generate_file(file: _Path, families: Union[str, Iterable[str], None] = ..., count: int = ..., seed: int = ...,
                  shard: tuple[int, int] = ..., *, format: str = ..., path: str = ..., bits: int = ...,
                  threads: int = ...) -> dict[str, Any]: ...
def verify(dataset: _Path, n: npt.ArrayLike, status: npt.ArrayLike, *, implementation: str = ...,
           max_ulps: int | None = ..., max_misclassified: int | None = ...) -> dict[str, Any]: ...
