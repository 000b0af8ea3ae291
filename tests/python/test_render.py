"""blanch.load_job, blanch.render and RenderResult: the same job checks and pixels as the
blanch binary, numpy views of the film, the CLI's output rules, cancellation, the GIL."""

import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import blanch
from conftest import run_blanch, vm_rss_kib


def test_default_job_is_the_data_folders(default_job_path):
    job = blanch.load_job()
    assert job.path == str(default_job_path)
    assert job.resolution == (512, 512)
    assert job.forces["index"] == 8.0 and job.forces["thumb"] == 0.0


def test_render_is_bit_identical_to_the_cli(tmp_path, quick_job_path):
    exr = tmp_path / "cli.exr"
    run_blanch("render", quick_job_path, "-q", "--res", "20x14", "--spp", "4", "--seed", "7",
               "--force", "index=3.5", "--mode", "naive", "-o", exr)
    r = blanch.render(quick_job_path, resolution=(20, 14), spp=4, seed=7,
                      forces={"index": 3.5}, mode="naive")
    pixels, names = blanch.read_image(exr, with_channels=True)
    assert sorted(names) == sorted(r.channels)
    film = r.film
    for c, name in enumerate(r.channels):
        assert np.array_equal(pixels[..., names.index(name)], film[..., c]), name
    # Another seed is another image: the comparison above can fail.
    other = blanch.render(quick_job_path, resolution=(20, 14), spp=4, seed=8,
                          forces={"index": 3.5}, mode="naive")
    assert not np.array_equal(other.beauty, r.beauty)


def test_denoised_render_is_bit_identical_to_the_cli(tmp_path, quick_job_path):
    exr = tmp_path / "cli.exr"
    run_blanch("render", quick_job_path, "-q", "--res", "24x18", "--spp", "4", "--seed", "3",
               "--denoise", "-o", exr)
    r = blanch.render(quick_job_path, resolution=(24, 18), spp=4, seed=3, denoise=True)
    pixels, names = blanch.read_image(exr, with_channels=True)
    assert "noisy.R" in names and "even.R" in names
    assert sorted(names) == sorted(r.channels)
    film = r.film
    for c, name in enumerate(r.channels):
        assert np.array_equal(pixels[..., names.index(name)], film[..., c]), name
    assert r.stats["denoise_seconds"] > 0
    # The beauty is denoised: not the raw one, which is kept as aovs["noisy"] and is the
    # raw render's beauty.
    raw = blanch.render(quick_job_path, resolution=(24, 18), spp=4, seed=3, denoise=False)
    assert "noisy" not in raw.aovs and "noisy.R" not in raw.channels
    assert np.array_equal(r.aovs["noisy"], raw.beauty)
    assert not np.array_equal(r.beauty, raw.beauty)


def test_denoise_none_follows_the_job(quick_job_path):
    doc = json.loads(quick_job_path.read_text())
    doc.setdefault("render", {})["denoise"] = True
    job = blanch.load_job(doc)
    assert job.denoise and not blanch.load_job(quick_job_path).denoise
    r = blanch.render(job, resolution=(12, 10), spp=2, seed=1)
    assert "noisy" in r.aovs
    assert "noisy" not in blanch.render(job, resolution=(12, 10), spp=2, seed=1,
                                        denoise=False).aovs
    with pytest.raises(TypeError):
        blanch.render(job, resolution=(12, 10), spp=2, denoise="yes")


def test_beauty_and_aovs_are_views_of_one_film(quick_job):
    r = blanch.render(quick_job, resolution=(12, 9), spp=2)
    b = r.beauty
    assert b.shape == (9, 12, 3) and b.dtype == np.float32
    assert not b.flags.owndata
    aovs = r.aovs
    assert set(aovs) == {"alpha", "albedo", "normal", "depth", "shader", "dq", "finger", "id",
                         "samples"}
    for name in ("alpha", "depth", "dq", "finger", "id", "samples"):
        assert aovs[name].shape == (9, 12), name
    for name in ("albedo", "normal", "shader"):
        assert aovs[name].shape == (9, 12, 3), name
    # The film interleaves the channels: alpha is the fourth float of every pixel.
    assert aovs["alpha"].ctypes.data - b.ctypes.data == 3 * 4
    assert np.all(aovs["samples"] == 2)
    assert aovs["alpha"].max() > 0  # the hand is in view
    # A write through one view is seen by the next: no copies.
    b[0, 0, 0] = 123.0
    assert r.beauty[0, 0, 0] == 123.0 and r.film[0, 0, 0] == 123.0
    # The views keep the result alive.
    del r
    assert b[0, 0, 0] == 123.0 and aovs["samples"][0, 0] == 2


def test_write_follows_the_cli_output_rules(tmp_path, quick_job):
    r = blanch.render(quick_job, resolution=(10, 8), spp=1)
    written = r.write(tmp_path / "a.exr")
    assert written == [str(tmp_path / "a.exr"), str(tmp_path / "a.png")]
    pixels, names = blanch.read_image(tmp_path / "a.exr", with_channels=True)
    assert np.array_equal(pixels[..., names.index("dq")], r.aovs["dq"])
    assert r.write(tmp_path / "b.png", bit_depth=16) == [str(tmp_path / "b.png")]
    assert blanch.read_image(tmp_path / "b.png").shape == (8, 10, 3)
    with pytest.raises(ValueError, match="extension"):
        r.write(tmp_path / "c.bmp")
    with pytest.raises(ValueError):
        r.write(tmp_path / "d.jpg", bit_depth=16)


def test_bad_input_raises_input_error_with_file_and_line(tmp_path):
    with pytest.raises(blanch.InputError) as e:
        blanch.load_job(tmp_path / "missing.json")
    assert e.value.file == str(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{\n  "scene": "x.glb",\n  "render": {"spp": 4, "sppp": 2}\n}\n')
    with pytest.raises(blanch.InputError) as e:
        blanch.load_job(bad)
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(bad) and e.value.line == 3
    assert "sppp" in e.value.message
    assert str(e.value) == f"{bad}:3: {e.value.message}"
    # The CLI says the same after "blanch: error: ".
    p = run_blanch("render", bad, "-q", "-o", tmp_path / "x.exr", check=False)
    assert p.returncode == 2 and f"blanch: error: {e.value}" in p.stderr
    with pytest.raises(blanch.InputError) as e:
        blanch.load_job({"scene": "hand.glb", "lights": 3})
    assert e.value.file == "<dict>" and "lights" in e.value.message
    with pytest.raises(TypeError):
        blanch.load_job(42)


def test_bad_overrides_raise_value_error(quick_job):
    for kwargs in ({"spp": 0}, {"resolution": (0, 4)}, {"seed": -1}, {"mode": "fancy"},
                   {"forces": {"pointer": 1.0}}, {"forces": {"index": -2.0}}, {"threads": -1}):
        with pytest.raises(ValueError):
            blanch.render(quick_job, **kwargs)


def test_progress_is_called_with_the_gil_at_most_ten_times_a_second(quick_job):
    calls = []
    t0 = time.monotonic()
    r = blanch.render(quick_job, resolution=(48, 48), spp=16,
                      progress=lambda done, total: calls.append((time.monotonic(), done, total)))
    elapsed = time.monotonic() - t0
    total = 48 * 48 * 16
    assert calls and calls[-1][1:] == (total, total)
    assert all(c[2] == total for c in calls)
    assert [c[1] for c in calls] == sorted(c[1] for c in calls)
    assert len(calls) <= 10 * elapsed + 1
    assert r.stats["samples"] == total


def test_progress_counts_the_samples_as_they_are_taken(quick_job):
    seen = []

    def record(done, total):
        seen.append((done, total))
        if done > 0:
            raise KeyboardInterrupt

    # 67 M samples, tens of seconds: stopped at the first call that sees samples taken, which
    # must come before the end (the scene build before the first tile reports 0).
    with pytest.raises(KeyboardInterrupt):
        blanch.render(quick_job, resolution=(512, 512), spp=256, progress=record)
    total = 512 * 512 * 256
    assert all(t == total for _, t in seen)
    assert 0 < seen[-1][0] < total, seen


def test_a_raising_progress_callable_cancels_the_render(quick_job):
    # 512x512 at 65536 spp would take hours: only a cancel ends it within ctest's timeout.
    def stop(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        blanch.render(quick_job, resolution=(512, 512), spp=65536, progress=stop)

    class Stop(Exception):
        pass

    def stop_later(done, total):
        raise Stop

    with pytest.raises(Stop):
        blanch.render(quick_job, resolution=(512, 512), spp=65536, progress=stop_later)
    # The module is still usable.
    assert blanch.render(quick_job, resolution=(4, 4), spp=1).beauty.shape == (4, 4, 3)


def test_sigint_cancels_the_render(quick_job):
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            blanch.render(quick_job, resolution=(512, 512), spp=65536)
    finally:
        timer.cancel()


def test_the_gil_is_released_while_rendering(quick_job):
    ticks = 0
    running = True

    def count():
        nonlocal ticks
        while running:
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    before = ticks
    blanch.render(quick_job, resolution=(64, 64), spp=16)
    during = ticks - before
    running = False
    t.join()
    assert during > 5


def test_no_memory_growth_over_50_renders(quick_job):
    for _ in range(5):
        blanch.render(quick_job, resolution=(16, 16), spp=1).beauty.sum()
    rss0 = vm_rss_kib()
    for _ in range(50):
        r = blanch.render(quick_job, resolution=(16, 16), spp=1)
        r.beauty.sum()
        r.aovs
    grown_kib = vm_rss_kib() - rss0
    assert grown_kib < 8 * 1024, f"RSS grew {grown_kib} KiB over 50 renders"
