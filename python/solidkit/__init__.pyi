# Types of the solidkit package (python/solidkit/__init__.py).
from typing import Any, Optional

from ._solidkit import Error as Error, GeometryError as GeometryError, InputError as InputError
from ._solidkit import InternalError as InternalError, UsageError as UsageError

__version__: str

def hull(points: Any, tolerance: float = ...) -> dict: ...
def massprops(vertices: Any, triangles: Any = ..., *, density: Optional[float] = ..., mass: Optional[float] = ...,
              allow_open: bool = ..., threads: int = ...) -> dict: ...
def raycast(vertices: Any, triangles: Any = ..., origins: Any = ..., directions: Any = ..., *, query: str = ...,
            threads: int = ...) -> dict: ...
def inside(vertices: Any, triangles: Any = ..., points: Any = ..., *, method: str = ..., surface_tolerance: float = ...,
           threads: int = ...) -> dict: ...
