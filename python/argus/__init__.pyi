# Type stubs of the argus module (the compiled part is argus._argus).
from typing import Any, Iterator, Optional, Sequence

import numpy as np

class RecordingError(RuntimeError):
    problems: list[str]

class RecordingDamaged(RecordingError): ...
class DecodeError(ValueError):
    problems: list[str]

class RecordingDamageWarning(UserWarning): ...

class Message:
    topic: str
    type: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    @property
    def message(self) -> Any: ...  # dict (struct), or bytes with raw=True
    @property
    def image(self) -> Optional[np.ndarray]: ...
    @property
    def data(self) -> np.ndarray: ...

class MessageIterator(Iterator[Message]):
    def __next__(self) -> Message: ...
    @property
    def report(self) -> dict[str, Any]: ...

class Recording:
    def __init__(self, path: str) -> None: ...
    path: str
    types: dict[str, str]
    topics: dict[str, dict[str, Any]]
    start_ns: int
    end_ns: int
    duration_s: float
    metadata: dict[str, dict[str, str]]
    complete: bool
    problems: list[str]
    def messages(
        self,
        topics: Optional[Sequence[str]] = None,
        start: Optional[int] = None,
        end: Optional[int] = None,
        raw: bool = False,
        on_damage: str = "warn",
    ) -> MessageIterator: ...

class Subscriber:
    def __init__(self, topic: str, domain: int = 0, wait: float = 10.0, raw: bool = False) -> None: ...
    topic: str
    type: str
    taken: int
    lost: int
    def take(self, timeout: float = 1.0) -> Any: ...

def image_of(message: Any) -> Optional[np.ndarray]: ...
