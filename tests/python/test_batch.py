# glint batch (the CLI) and glint.batch (Python, here and on Dask): the
# manifest's forms, one bad item never stopping the rest, outputs kept inside
# OUTDIR, resuming, shards, Ctrl-C, and a worker killed in the middle.
import json
import os
import shutil
import signal
import subprocess
import threading
import time

import pytest

import glint
from conftest import GLINT, ROOT, run_cli

MESHES = ROOT / "tests" / "conformance" / "meshes"


@pytest.fixture
def models(tmp_path):
    """A folder of small models and scenes, and a manifest of both forms."""
    d = tmp_path / "in"
    (d / "models").mkdir(parents=True)
    for name in ("a", "b", "c"):
        shutil.copy(MESHES / "materials.obj", d / "models" / f"{name}.obj")
    shutil.copy(MESHES / "materials.mtl", d / "models" / "materials.mtl")
    shutil.copy(ROOT / "examples" / "teapot.json", d / "teapot.json")
    (d / "models" / "broken.obj").write_text("v 0 0 0\nf 1 2 3\n")
    return d


def write(path, lines):
    path.write_text("\n".join(lines) + "\n")
    return path


def report(outdir, name="batch-report.json"):
    return json.loads((outdir / name).read_text())


def test_manifest_forms_and_a_bad_item(models, tmp_path):
    manifest = write(models / "list.txt", [
        "# models, then a scene with options and overrides",
        "models/*.obj",
        '{"input": "teapot.json", "output": "scenes/teapot-green.png", "options": {"width": 80, "height": 60},'
        ' "overrides": {"lights[0].diffuse": [0, 1, 0]}}',
        "",
        '{"input": "teapot.json", "output": "../outside.png"}',
        '{"input": "teapot.json", "output": "/tmp/absolute.png"}',
        '{"input": "teapot.json", "output": "models/a.png"}',
        '{"input": "teapot.json", "options": {"widht": 3}}',
        '{"input": "teapot.json", ',
        "missing.obj",
    ])
    out = tmp_path / "out"
    r = run_cli("batch", manifest, "-o", out, "--width", 64, "--height", 48)
    assert r.returncode == 1, r.stderr
    rep = report(out)
    by_line = {}
    for item in rep["items"]:
        by_line.setdefault(item["line"], []).append(item)
    assert [(i["output"], i["status"]) for i in by_line[2]] == [
        ("models/a.png", "ok"), ("models/b.png", "ok"), ("models/broken.png", "failed"), ("models/c.png", "ok")]
    assert "broken.obj:2" in by_line[2][2]["error"]
    assert by_line[3][0]["status"] == "ok"
    for line, words in [(5, "leaves the output folder"), (6, "absolute path"), (7, "also line 2's"),
                        (8, "unknown key 'widht'"), (9, "not JSON"), (10, "missing.obj")]:
        [item] = by_line[line]
        assert item["status"] == "failed" and words in item["error"], item
        if line < 10:
            assert item["error"].startswith(f"{manifest}:{line}:"), item["error"]
    assert rep["counts"] == {"items": 11, "ok": 4, "skipped": 0, "failed": 7, "not_run": 0}
    assert not (tmp_path / "outside.png").exists()
    # Each output as `glint render` makes it.
    for name in ("a", "b", "c"):
        cli = tmp_path / f"{name}.png"
        assert run_cli("render", models / "models" / f"{name}.obj", "-o", cli, "--width", 64,
                       "--height", 48).returncode == 0
        assert (out / "models" / f"{name}.png").read_bytes() == cli.read_bytes()
    cli = tmp_path / "teapot.png"
    assert run_cli("render", models / "teapot.json", "-o", cli, "--width", 80, "--height", 60,
                   "-D", "lights[0].diffuse=[0,1,0]").returncode == 0
    assert (out / "scenes" / "teapot-green.png").read_bytes() == cli.read_bytes()


def test_a_symbolic_link_out_of_the_folder_is_refused(models, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (out / "link").symlink_to(elsewhere)
    manifest = write(models / "m.jsonl", ['{"input": "models/a.obj", "output": "link/a.png"}',
                                          '{"input": "models/b.obj", "output": "fine/b.png"}'])
    r = run_cli("batch", manifest, "-o", out, "--width", 16, "--height", 16)
    assert r.returncode == 1
    items = report(out)["items"]
    assert items[0]["status"] == "failed" and "symbolic link" in items[0]["error"]
    assert items[1]["status"] == "ok"
    assert list(elsewhere.iterdir()) == []


def test_progress_bar_on_a_terminal(models, tmp_path):
    import pty
    manifest = write(models / "m.txt", ["models/*.obj"])
    master, slave = pty.openpty()
    p = subprocess.Popen([GLINT, "batch", manifest, "-o", tmp_path / "out", "--width", "16", "--height", "16"],
                         stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    seen = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    p.wait(timeout=60)
    os.close(master)
    text = seen.decode(errors="replace")
    assert "\r" in text and "4/4" in text and "items/s" in text and "left" in text, text
    assert "glint: error:" in text and "broken.obj" in text, "a failure is printed above the bar"


@pytest.mark.parametrize("content,words", [
    (b"", "has no items"),
    (b"# only a comment\n\n", "has no items"),
    (b"\xff\xfem\x00o\x00", "UTF-16"),
    (b"a.obj\x00\n", "NUL"),
])
def test_bad_manifests_exit_2(tmp_path, content, words):
    manifest = tmp_path / "m.txt"
    manifest.write_bytes(content)
    r = run_cli("batch", manifest, "-o", tmp_path / "out")
    assert r.returncode == 2 and words in r.stderr and str(manifest) in r.stderr, r.stderr
    assert not (tmp_path / "out" / "batch-report.json").exists()


def test_bad_flags_exit_2(models, tmp_path):
    manifest = write(models / "m.txt", ["models/a.obj"])
    for args, words in [(["--shard", "3/3"], "--shard"), (["--shard", "x"], "--shard"),
                        (["--model", "toon"], "--model"), (["--up", "W"], "--up")]:
        r = run_cli("batch", manifest, "-o", tmp_path / "out", *args)
        assert r.returncode == 2 and words in r.stderr, r.stderr
    r = run_cli("batch", models / "none.txt", "-o", tmp_path / "out")
    assert r.returncode == 2 and "none.txt" in r.stderr


def test_resume_skips_up_to_date_outputs(models, tmp_path):
    manifest = write(models / "m.txt", ["models/a.obj", "models/b.obj", "teapot.json"])
    out = tmp_path / "out"
    assert run_cli("batch", manifest, "-o", out, "--width", 32, "--height", 32).returncode == 0
    r = run_cli("batch", manifest, "-o", out, "--width", 32, "--height", 32)
    assert report(out)["counts"]["skipped"] == 3, r.stderr
    future = time.time() + 5
    os.utime(models / "models" / "b.obj", (future, future))  # b changed since
    run_cli("batch", manifest, "-o", out, "--width", 32, "--height", 32)
    assert [i["status"] for i in report(out)["items"]] == ["skipped", "ok", "skipped"]
    run_cli("batch", manifest, "-o", out, "--width", 32, "--height", 32, "--force")
    assert report(out)["counts"]["ok"] == 3


def test_scene_meshes_count_for_resuming(models, tmp_path):
    scene = models / "uses-a.json"
    scene.write_text(json.dumps({"objects": [{"mesh": "models/a.obj"}], "lights": [{}]}))
    manifest = write(models / "m.txt", ["uses-a.json"])
    out = tmp_path / "out"
    run_cli("batch", manifest, "-o", out, "--width", 32, "--height", 32)
    future = time.time() + 5
    os.utime(models / "models" / "a.obj", (future, future))
    run_cli("batch", manifest, "-o", out, "--width", 32, "--height", 32)
    assert report(out)["items"][0]["status"] == "ok"


def test_shards_split_the_manifest(models, tmp_path):
    for i in range(7):
        shutil.copy(models / "models" / "a.obj", models / "models" / f"s{i}.obj")
    manifest = write(models / "m.txt", ["models/s*.obj"])
    out = tmp_path / "out"
    seen = []
    for k in range(3):
        assert run_cli("batch", manifest, "-o", out, "--shard", f"{k}/3", "--width", 24,
                       "--height", 24).returncode == 0
        rep = report(out, f"batch-report-{k}-of-3.json")
        assert rep["shard"] == f"{k}/3"
        seen += [i["output"] for i in rep["items"]]
    assert sorted(seen) == sorted(f"models/s{i}.png" for i in range(7))
    assert len(set(seen)) == 7


def test_ctrl_c_finishes_items_in_flight(models, tmp_path):
    # Slow items: a large render each. SIGINT after the first is written.
    scene = models / "slow.json"
    scene.write_text(json.dumps({"width": 1500, "height": 1500, "lights": [{}],
                                 "objects": [{"torus": {"slices": 600, "rings": 300}}]}))
    manifest = write(models / "m.jsonl",
                     [json.dumps({"input": "slow.json", "output": f"slow{i}.png"}) for i in range(40)])
    out = tmp_path / "out"
    p = subprocess.Popen([GLINT, "batch", manifest, "-o", out, "--threads", "2"], stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not list(out.glob("slow*.png")) and time.time() < deadline:
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    rep = report(out)
    done = [i for i in rep["items"] if i["status"] == "ok"]
    assert rep["counts"]["not_run"] > 0 and len(done) >= 1
    assert sorted(p.name for p in out.iterdir()) == sorted(["batch-report.json"] + [i["output"] for i in done]), \
        "only finished images and the report: nothing partial"
    for i in done:
        assert glint.render(scene, threads=1).to_png() == (out / i["output"]).read_bytes()
        break


def test_python_batch_equals_the_cli(models, tmp_path):
    manifest = write(models / "m.txt", ["models/*.obj", "teapot.json"])
    run_cli("batch", manifest, "-o", tmp_path / "cli", "--width", 40, "--height", 30)
    rep = glint.batch(manifest, tmp_path / "py", options={"width": 40, "height": 30})
    assert rep == {**report(tmp_path / "py")}
    assert rep["counts"]["ok"] == 4 and rep["counts"]["failed"] == 1
    for item in rep["items"]:
        if item["status"] == "ok":
            assert (tmp_path / "py" / item["output"]).read_bytes() == (tmp_path / "cli" / item["output"]).read_bytes()
    with pytest.raises(glint.InputError):
        glint.batch(tmp_path / "none.txt", tmp_path / "py")
    with pytest.raises(glint.InputError):
        glint.batch(manifest, tmp_path / "py", options={"width": "wide"})


def dask_cluster():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=40)
    return distributed, cluster


def test_dask_equals_serial_and_survives_a_killed_worker(models, tmp_path):
    scene = models / "busy.json"
    scene.write_text(json.dumps({"width": 400, "height": 300, "lights": [{}],
                                 "objects": [{"torus": {"slices": 300, "rings": 150}}]}))
    lines = [json.dumps({"input": "busy.json", "output": f"busy/{i:02d}.png",
                         "overrides": {"camera.eye": [0, 0.1 * i, 5]}}) for i in range(24)]
    manifest = write(models / "m.jsonl", lines + ["models/*.obj"])
    serial = glint.batch(manifest, tmp_path / "serial")
    distributed, cluster = dask_cluster()
    with cluster, distributed.Client(cluster) as client:
        quiet = glint.batch(manifest, tmp_path / "dask", client)
        for a, b in zip(serial["items"], quiet["items"]):
            assert (a["line"], a["output"], a["status"]) == (b["line"], b["output"], b["status"])
            if a["status"] == "ok":
                assert (tmp_path / "serial" / a["output"]).read_bytes() == \
                       (tmp_path / "dask" / b["output"]).read_bytes()
        # Again into a fresh folder, killing a worker once a few items are written.
        out = tmp_path / "killed"
        pids = client.run(os.getpid)
        result = {}
        t = threading.Thread(target=lambda: result.setdefault("report", glint.batch(manifest, out, client)))
        t.start()
        deadline = time.time() + 60
        while len(list(out.glob("busy/*.png"))) < 3 and time.time() < deadline:
            time.sleep(0.01)
        os.kill(next(iter(pids.values())), signal.SIGKILL)
        t.join(timeout=120)
        assert not t.is_alive()
    rep = result["report"]
    assert [i["line"] for i in rep["items"]] == [i["line"] for i in serial["items"]], "every item once"
    assert rep["counts"] == serial["counts"]
    for item in rep["items"]:
        if item["status"] == "ok":
            assert (out / item["output"]).read_bytes() == (tmp_path / "serial" / item["output"]).read_bytes()
    names = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert names == sorted(["batch-report.json"] + [i["output"] for i in rep["items"] if i["status"] == "ok"]), \
        "no partial or temporary file left"
