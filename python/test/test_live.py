"""argus.Subscriber takes a running camera's frames from DDS, decoded, with their pixels."""

import os
import signal
import subprocess

import numpy as np

import argus
from conftest import SOURCE, binary


def test_a_live_subscriber_receives_a_cameras_frames(domain):
    camera = subprocess.Popen(
        [binary("argus-camera"), "--config", str(SOURCE / "deploy/surveillance_vtest/camera.pbtxt"),
         "--domain", str(domain), "--set", "wait_for_subscribers=0", "--set", "rate_hz=30"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    try:
        sub = argus.Subscriber("camera/image", domain=domain, wait=20.0)
        assert sub.type == "argus::msg::Image"
        frames = []
        while len(frames) < 5:
            m = sub.take(timeout=10.0)
            assert m is not None, "no frame within 10 s"
            frames.append(m)
        for m in frames:
            img = argus.image_of(m)
            assert img.shape == (288, 384) and img.dtype == np.uint8
            assert img.std() > 5  # a real picture, not a blank buffer
        stamps = [m["header"]["stamp_ns"] for m in frames]
        assert stamps == sorted(stamps) and len(set(stamps)) == 5
        assert sub.taken == 5
        info = argus.Subscriber("camera/camera_info", domain=domain, wait=20.0).take(timeout=10.0)
        assert info["width_px"] == 384 and len(info["distortion"]) == 5
        raw = argus.Subscriber("camera/image", domain=domain, wait=20.0, raw=True).take(timeout=10.0)
        assert isinstance(raw, bytes) and raw[:2] == b"\x00\x01"
    finally:
        os.killpg(camera.pid, signal.SIGTERM)
        out, _ = camera.communicate(timeout=30)
    assert camera.returncode == 0, out
