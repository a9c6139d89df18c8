"""argus from Python: read recordings and live topics.

    import argus
    rec = argus.Recording("run/recording.mcap")
    print(rec.topics)                       # type, messages, rate_hz, stored, lost per topic
    for m in rec.messages(topics=["gaze/status"]):
        print(m.log_time_ns, m.message["state"])
    frame = next(rec.messages(topics=["camera/image"])).image   # numpy (h, w, 3), no copy

Messages are decoded with the IDL schema stored in the recording itself; images and other
byte sequences are read-only numpy arrays over the reader's memory (copy them with
`.copy()` to keep them writable). Live topics: `argus.Subscriber("camera/image", domain=7)`.
"""

import os as _os
from pathlib import Path as _Path

# The IDL and DDS profiles live beside the build's (or installation's) binaries:
# <prefix>/python/argus/__init__.py -> <prefix>/share/argus. The services find them from
# their executable; a Python process is /usr/bin/python3, so the package says where they are.
_share = _Path(__file__).resolve().parent.parent.parent / "share" / "argus"
if _share.is_dir():
    _os.environ.setdefault("ARGUS_IDL_DIR", str(_share / "idl"))
    _os.environ.setdefault("ARGUS_DDS_PROFILES", str(_share / "profiles" / "argus_default.xml"))

from ._argus import (  # noqa: E402
    DecodeError,
    Message,
    MessageIterator,
    Recording,
    RecordingDamaged,
    RecordingDamageWarning,
    RecordingError,
    Subscriber,
    image_of,
)

__all__ = [
    "DecodeError",
    "Message",
    "MessageIterator",
    "Recording",
    "RecordingDamaged",
    "RecordingDamageWarning",
    "RecordingError",
    "Subscriber",
    "image_of",
]
