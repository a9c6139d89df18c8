"""Bad arguments and bad files raise Python exceptions that say what is wrong."""

import pytest

import argus


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no recording at"):
        argus.Recording(str(tmp_path / "nope.mcap"))


def test_not_mcap(tmp_path):
    p = tmp_path / "text.mcap"
    p.write_text("hello, not a recording\n")
    with pytest.raises(argus.RecordingError, match="not an MCAP file"):
        argus.Recording(str(p))


def test_empty_file(tmp_path):
    p = tmp_path / "empty.mcap"
    p.write_bytes(b"")
    with pytest.raises(argus.RecordingError):
        argus.Recording(str(p))


def test_wrong_argument_types():
    with pytest.raises(TypeError):
        argus.Recording(42)
    with pytest.raises(TypeError):
        argus.Subscriber(["camera/image"])


def test_no_writer_times_out_with_a_hint(domain):
    with pytest.raises(TimeoutError, match="argus topic list"):
        argus.Subscriber("no/such/topic", domain=domain, wait=0.3)
    with pytest.raises(ValueError, match="wait"):
        argus.Subscriber("no/such/topic", domain=domain, wait=-1)


def test_the_api_is_documented():
    assert "log-time order" in argus.Recording.messages.__doc__
    assert "numpy" in argus.Message.image.__doc__
    assert argus.Subscriber.__doc__ and argus.__doc__
