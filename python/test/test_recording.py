"""argus.Recording on a real scenario recording: every topic decodes as `argus bag export`
decodes it, images equal the PNG export pixel for pixel, selection by topic and time, order,
and damaged files (truncated, bit flips) give their intact part and an error, never a crash."""

import json
import math
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import argus
from conftest import binary, run


def fnv1a64(data: np.ndarray) -> str:
    h = 0xCBF29CE484222325
    for b in data.tobytes():
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


UNCHECKED = object()  # a checksum not computed (slow in Python): not compared


def as_export_json(value, checksum):
    """The Python decoding in the form of the JSON lines of `argus bag export`: byte arrays
    longer than 64 as {"bytes", "fnv1a"} (checksummed only when `checksum`, it is slow here)."""
    if isinstance(value, dict):
        return {k: as_export_json(v, checksum) for k, v in value.items()}
    if isinstance(value, list):
        return [as_export_json(v, checksum) for v in value]
    if isinstance(value, np.ndarray):
        if value.size > 64:
            return {"bytes": int(value.size), "fnv1a": fnv1a64(value) if checksum else UNCHECKED}
        return value.tolist()
    return value


def same(a, b, path="message"):
    """Equal as JSON values (floats exactly: the export prints them round-trip exact);
    a checksum left UNCHECKED is not compared."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), f"{path}: keys {list(a)} != {list(b)}"
        for k in a:
            same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths differ"
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and not math.isfinite(a):
        assert b is None, f"{path}: {a} != {b!r}"  # JSON has no inf or NaN: export writes null
    elif isinstance(a, float) or isinstance(b, float):
        assert a == b, f"{path}: {a} != {b}"
    elif a is UNCHECKED:
        pass
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


@pytest.fixture(scope="module")
def export(scenario_recording, workdir):
    out = workdir / "export"
    code, text = run([binary("argus"), "bag", "export", str(scenario_recording), "-o", str(out),
                      "--images", "png", "--images-json"])
    assert code == 0, text
    return out


def test_topics_counts_and_metadata(scenario_recording):
    rec = argus.Recording(str(scenario_recording))
    topics = rec.topics
    assert "plaza/image" in topics and topics["plaza/image"]["type"] == "argus::msg::Image"
    assert rec.types["plaza/image"] == "argus::msg::Image"
    for name, t in topics.items():
        assert t["messages"] > 0, name
        assert t["stored"] == t["messages"], name  # the recorder's own count agrees with the file
        assert t["lost"] == 0, name
    assert rec.complete and rec.problems == []
    assert rec.end_ns > rec.start_ns and rec.duration_s > 1
    assert "argus.recorder" in rec.metadata
    assert sum(1 for _ in rec.messages()) == sum(t["messages"] for t in topics.values())


def test_every_topic_decodes_as_bag_export_does(scenario_recording, export):
    rec = argus.Recording(str(scenario_recording))
    exported = {}
    for f in export.glob("*.jsonl"):
        exported[f.stem] = [json.loads(line) for line in f.read_text().splitlines()]
    checked = 0
    position = {}
    for m in rec.messages():
        lines = exported[m.topic.replace("/", "_")]
        i = position.get(m.topic, 0)
        position[m.topic] = i + 1
        line = lines[i]
        assert line["log_time_ns"] == m.log_time_ns and line["sequence"] == m.sequence
        same(as_export_json(m.message, checksum=(i == 0)), line["message"], f"{m.topic}[{i}]")
        checked += 1
    assert {t: len(v) for t, v in exported.items()} == {t.replace("/", "_"): n for t, n in position.items()}
    assert checked > 500


def test_images_equal_the_png_export_without_a_copy(scenario_recording, export):
    rec = argus.Recording(str(scenario_recording))
    image_topics = [t for t, ty in rec.types.items() if ty == "argus::msg::Image"]
    assert len(image_topics) >= 2  # the wide camera and the eyes
    for topic in image_topics:
        pngs = sorted((export / topic.replace("/", "_")).glob("*.png"))
        n = 0
        for m, png in zip(rec.messages(topics=[topic]), pngs):
            img = m.image
            assert img is not None and not img.flags.writeable
            # The pixels are the message's bytes, not a copy of them.
            assert np.shares_memory(img, m.message["data"])
            expected = np.asarray(Image.open(png))
            if m.message["encoding"] == "bgr8":
                expected = expected[..., ::-1]
            np.testing.assert_array_equal(img, expected, err_msg=f"{topic} {png.name}")
            n += 1
        assert n == len(pngs) > 0, topic
    # The arrays outlive the reader and the message (they keep their chunk alive).
    keep = [m.image for m in rec.messages(topics=[image_topics[0]], end=rec.start_ns + 2_000_000_000)]
    del rec
    assert keep and all(k.sum() >= 0 for k in keep)


def test_selection_by_topic_and_time_in_log_time_order(scenario_recording):
    rec = argus.Recording(str(scenario_recording))
    t0, t1 = rec.start_ns, rec.end_ns
    mid = (t0 + t1) // 2
    picked = list(rec.messages(topics=["gaze/status", "head/state"], start=mid, end=t1))
    assert picked
    assert {m.topic for m in picked} == {"gaze/status", "head/state"}
    times = [m.log_time_ns for m in picked]
    assert times == sorted(times) and times[0] >= mid and times[-1] < t1
    every = [m.log_time_ns for m in rec.messages()]
    assert every == sorted(every)
    raw = next(rec.messages(topics=["gaze/status"], raw=True))
    assert isinstance(raw.message, bytes) and raw.message[:2] == b"\x00\x01"
    assert raw.message == raw.data.tobytes()


def copy_damaged(src: Path, dst: Path, truncate_at=None, flips=()):
    shutil.copy(src, dst)
    data = bytearray(dst.read_bytes())
    for at in flips:
        data[at] ^= 0xFF
    if truncate_at is not None:
        data = data[:truncate_at]
    dst.write_bytes(bytes(data))
    return dst


def test_a_truncated_recording_gives_its_intact_prefix(scenario_recording, workdir):
    good = [(m.topic, m.log_time_ns, m.data.tobytes()) for m in argus.Recording(str(scenario_recording)).messages()]
    size = scenario_recording.stat().st_size
    bad = copy_damaged(scenario_recording, workdir / "truncated.mcap", truncate_at=size * 6 // 10)
    rec = argus.Recording(str(bad))
    got = []
    with pytest.raises(argus.RecordingDamaged) as e:
        for m in rec.messages(on_damage="raise"):
            got.append((m.topic, m.log_time_ns, m.data.tobytes()))
    assert e.value.problems and "torn" in " ".join(e.value.problems)
    assert 0 < len(got) < len(good)
    # What comes is what was recorded, byte for byte, in the same order; and it is all of the
    # recording up to where the file was cut. (Not exactly a prefix: the recorder's listener
    # threads take log times a little before they write, so neighbouring chunks overlap by a
    # few ms and the first lost chunk holds some messages older than the last ones read.)
    got_set = set(got)
    assert len(got_set) == len(got) and got_set <= set(good)
    assert [g for g in good if g in got_set] == got
    cut = got[-1][1] - 500_000_000  # past the overlap: what one drain of the queues can reorder
    assert all(g in got_set for g in good if g[1] < cut)
    assert not rec.complete
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        assert sum(1 for _ in rec.messages()) == len(got)
    assert any(issubclass(x.category, argus.RecordingDamageWarning) for x in w)


def test_bit_flips_skip_their_chunks_and_never_crash(scenario_recording, workdir):
    size = scenario_recording.stat().st_size
    total = sum(1 for _ in argus.Recording(str(scenario_recording)).messages())
    for k, where in enumerate([0.2, 0.5, 0.8]):
        flips = [int(size * where) + 97 * i for i in range(8)]
        bad = copy_damaged(scenario_recording, workdir / f"flipped_{k}.mcap", flips=flips)
        it = argus.Recording(str(bad)).messages(on_damage="ignore")
        n = 0
        for m in it:
            try:
                m.message
                m.image
            except argus.DecodeError:
                pass  # flipped bytes inside an intact chunk of an uncompressed file: reported, not fatal
            n += 1
        assert it.report["bad_chunks"] >= 1 or it.report["problems"], it.report
        assert 0 < n < total


def test_bad_arguments_say_what_is_wrong(scenario_recording):
    rec = argus.Recording(str(scenario_recording))
    with pytest.raises(KeyError, match="no topic 'plaza/imag'.*it has: .*plaza/image"):
        rec.messages(topics=["plaza/imag"])
    with pytest.raises(ValueError, match="end is before start"):
        rec.messages(start=10, end=5)
    with pytest.raises(ValueError, match="on_damage"):
        rec.messages(on_damage="explode")
    with pytest.raises(TypeError):
        rec.messages(topics="plaza/image")  # a str, not a list of them
