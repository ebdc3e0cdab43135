#!/usr/bin/env python3
"""`glint batch` through the real binary (docs/batch.md, "Batch rendering"): JSON lines, failures that do not stop the
batch, exit codes, a manifest refused whole before anything renders, templates, --skip-existing, shards, the job
record in each image, standard input, SIGTERM, and memory that stays flat over thousands of jobs.

Usage: batch_test.py GLINT WORK [CHECK...]. Each check is a function below; none judges a time.
"""
import json
import os
import signal
import struct
import subprocess
import sys
import time
import zlib

from script_checks import check, failures, fresh_folder

glint, work = sys.argv[1], sys.argv[2]
only = sys.argv[3:]


def fresh(name):
    return fresh_folder(work, name)


def write_manifest(folder, jobs, name="jobs.jsonl"):
    path = os.path.join(folder, name)
    with open(path, "w", encoding="utf-8") as out:
        for job in jobs:
            out.write((job if isinstance(job, str) else json.dumps(job)) + "\n")
    return path


def batch(*args, stdin=None, cwd=None, env=None):
    result = subprocess.run([glint, "batch", *args], capture_output=True, text=True, input=stdin, cwd=cwd,
                            env=env)
    lines = [json.loads(line) for line in result.stdout.splitlines() if line.strip()]
    return result, lines


def png_text(path):
    """The tEXt chunks of a PNG, checking every chunk's CRC on the way."""
    with open(path, "rb") as handle:
        data = handle.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    text, at = {}, 8
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        crc, = struct.unpack(">I", data[at + 8 + length:at + 12 + length])
        assert zlib.crc32(kind + body) == crc, f"{path}: bad CRC in {kind}"
        if kind == b"tEXt":
            key, value = body.split(b"\0", 1)
            text[key.decode("latin-1")] = value.decode("latin-1")
        at += 12 + length
    return text


def small(outputs, **options):
    return {"outputs": outputs, "width": 48, "height": 36, **options}


def test_jobs_failures_and_records():
    folder = fresh("records")
    manifest = write_manifest(folder, [
        small([f"{folder}/a_{{index:03}}.png"]),
        small([f"{folder}/missing.png"], scene=f"{folder}/no-such-scene.json"),
        small([f"{folder}/{{stem}}_{{index}}.png", f"{folder}/b.exr"], msaa=1, look_from=[0, 0, 20]),
    ])
    result, lines = batch(manifest)
    check(result.returncode == 1, f"a failed job makes exit code 1, got {result.returncode}: {result.stderr}")
    check([line["status"] for line in lines] == ["ok", "failed", "ok"], f"statuses: {lines}")
    check([line["job"] for line in lines] == [0, 1, 2] and [line["line"] for line in lines] == [1, 2, 3],
          "each line names its job and manifest line")
    check(lines[0]["outputs"] == [f"{folder}/a_000.png"], f"{{index:03}} expanded: {lines[0]['outputs']}")
    check(lines[2]["outputs"] == [f"{folder}/crates_2.png", f"{folder}/b.exr"], f"{{stem}}: {lines[2]['outputs']}")
    check(lines[1]["exit_code"] == 3 and "no-such-scene.json: cannot read" in lines[1]["error"],
          f"the failed job's own exit code and error: {lines[1]}")
    check(f"jobs.jsonl:2 (job 1): {folder}/no-such-scene.json: cannot read" in result.stderr,
          f"the failure on stderr names the manifest line: {result.stderr}")
    check(not os.path.exists(f"{folder}/missing.png"), "a failed job writes nothing")
    check(lines[0].get("gl", {}).get("renderer"), "the GL renderer is named, as in glint render --json")
    check(lines[2]["settings"]["msaa"] == 1 and lines[0]["settings"]["msaa"] == 4, "each job's own settings")
    # One schema with glint render --json (issue 29): settings an object, warnings on every line, failed or not.
    check(all(line.get("warnings") == [] for line in lines), f"every line has its (empty) warnings: {lines}")
    check((lines[0]["width"], lines[0]["height"]) == (48, 36), f"the size, as render --json gives it: {lines[0]}")
    check(all(key in lines[0]["timings_ms"] for key in ("load", "draw", "encode", "total")), "timings per job")
    check("3 jobs: 2 rendered, 1 failed, 0 skipped" in result.stderr, f"the summary: {result.stderr}")
    text = png_text(f"{folder}/a_000.png")
    check(text.get("glint:job") == f"{manifest}:1 (job 0)", f"the image names its job: {text}")
    check(text.get("glint:settings", "").startswith("48x36 msaa=4"), f"and its settings: {text}")
    check("glint:gl_renderer" in text and text.get("Software", "").startswith("glint "), "renderer and version")
    leftovers = [name for name in os.listdir(folder) if ".glint-" in name]
    check(not leftovers, f"no temporary files left: {leftovers}")


def test_command_line_options_are_defaults():
    folder = fresh("defaults")
    manifest = write_manifest(folder, [small([f"{folder}/a.png"]), small([f"{folder}/b.png"], width=20)])
    result, lines = batch(manifest, "--msaa", "1", "-H", "10")
    check(result.returncode == 0, f"exit 0: {result.stderr}")
    check((lines[0]["width"], lines[0]["settings"]["msaa"]) == (48, 1),
          f"the command line's --msaa, the job's size: {lines[0]}")
    check((lines[1]["width"], lines[1]["height"], lines[1]["settings"]["msaa"]) == (20, 36, 1),
          f"the job's width wins: {lines[1]}")


def test_a_job_option_that_cannot_apply_fails_the_job():
    # Issue 29: a job's own key that cannot change its image or its files fails that job (exit 2), the others
    # render; the command line's options are defaults for every job and are not held to each job's outputs.
    folder = fresh("cannot_apply")
    manifest = write_manifest(folder, [small([f"{folder}/a.exr"], gamma=2.0), small([f"{folder}/b.exr"])])
    result, lines = batch(manifest, "--png-level", "6")
    check(result.returncode == 1, f"one failed job: exit 1, got {result.returncode}: {result.stderr}")
    check([line["status"] for line in lines] == ["failed", "ok"], f"statuses: {lines}")
    check(lines and lines[0].get("exit_code") == 2 and "--gamma applies to --transfer gamma only" in
          lines[0].get("error", ""), f"the job's error: {lines[:1]}")


def test_warnings_name_their_job():
    # Issue 29: a job's warnings carry its FILE:LINE (job N) on stderr, as its errors do, and are in its line.
    folder = fresh("warnings")
    manifest = write_manifest(folder, [small([f"{folder}/a.png"]),
                                       small([f"{folder}/empty.png"], look_from=[0, 0, 17], look_at=[0, 0, 40])])
    result, lines = batch(manifest)
    check(result.returncode == 0, f"exit 0: {result.stderr}")
    check("jobs.jsonl:2 (job 1): nothing was drawn" in result.stderr, f"the warning names its job: {result.stderr}")
    check(len(lines) == 2 and any("nothing was drawn" in w for w in lines[1].get("warnings", [])),
          f"and is in the job's line: {lines}")


def test_progress_into_a_log_is_plain_lines():
    # Issue 29: --progress into a log wrote the terminal's bar, a carriage return and escape codes per job.
    folder = fresh("progress_log")
    manifest = write_manifest(folder, [small([f"{folder}/{{index}}.png"]) for _ in range(4)])
    result, lines = batch(manifest, "--progress")
    check(result.returncode == 0 and len(lines) == 4, f"exit 0, four lines: {result.stderr}")
    check("\r" not in result.stderr and "\033" not in result.stderr,
          f"no carriage return or escape code in the log: {result.stderr!r}")
    counts = [line for line in result.stderr.splitlines() if line.startswith("glint: batch ")]
    check(counts and counts[0].startswith("glint: batch 1/4 jobs") and counts[-1].startswith("glint: batch 4/4 jobs"),
          f"the count as lines, the first job's and the last: {counts}")
    result, _ = batch(manifest)
    check(not any(line.startswith("glint: batch ") for line in result.stderr.splitlines()),
          f"no progress without --progress when stderr is not a terminal: {result.stderr!r}")


def test_manifest_refused_whole():
    folder = fresh("refused")
    cases = [
        ([small([f"{folder}/a.png"]), "[1, 2]"], "jobs.jsonl:2: expected an object, got an array"),
        ([small([f"{folder}/a.png"]), small([f"{folder}/b.png"], msaa=3)], "jobs.jsonl:2: /msaa: "),
        ([small([f"{folder}/a.png"]), small([f"{folder}/a.png"])],
         f"jobs.jsonl:2: /outputs/0: writes {folder}/a.png, which line 1 writes too"),
        ([small([f"{folder}/a_{{indx}}.png"])], "jobs.jsonl:1: /outputs/0: output template"),
        ([small([f"{folder}/a.png"], backend="osmesa")], "jobs.jsonl:1: /backend: the batch renders every job"),
    ]
    for jobs, message in cases:
        result, lines = batch(write_manifest(folder, jobs))
        check(result.returncode == 3, f"{message}: exit 3, got {result.returncode}")
        check(message in result.stderr, f"expected '{message}' in: {result.stderr}")
        check(not lines and not os.path.exists(f"{folder}/a.png"), f"{message}: nothing rendered")
    result, _ = batch(os.path.join(folder, "no-such.jsonl"))
    check(result.returncode == 3 and "no-such.jsonl: cannot read the manifest" in result.stderr,
          f"a missing manifest: {result.returncode} {result.stderr}")


def test_manifest_files_stay_in_the_working_folder():
    folder = fresh("confined")
    inner = os.path.join(folder, "inner")
    os.makedirs(inner)
    os.symlink(folder, os.path.join(inner, "link"))
    cases = [
        ({"scene": "../scene.json", **small(["a.png"])}, "jobs.jsonl:1: /scene: '../scene.json' lies outside"),
        (small(["../a.png"]), "jobs.jsonl:1: /outputs/0: '../a.png' lies outside the working folder"),
        (small([f"{folder}/a.png"]), f"jobs.jsonl:1: /outputs/0: '{folder}/a.png' lies outside"),
        (small(["link/a.png"]), "jobs.jsonl:1: /outputs/0: 'link/a.png' resolves, through a symbolic link"),
        (small(["a.png"], allow_external=True), "jobs.jsonl:1: /allow_external: a manifest cannot widen"),
    ]
    for job, message in cases:
        result, lines = batch(write_manifest(inner, [job]), cwd=inner)
        check(result.returncode == 3, f"{message}: exit 3, got {result.returncode}: {result.stderr}")
        check(message in result.stderr, f"expected '{message}' in: {result.stderr}")
        check("--allow-external" in result.stderr, f"{message}: a hint at --allow-external: {result.stderr}")
        check(not lines and not os.path.exists(f"{folder}/a.png") and not os.path.exists(f"{inner}/a.png"),
              f"{message}: nothing rendered")
    # {scene} is known only once the scene is loaded: a folder of that name that links out is caught then, the job
    # failing (exit 3 in its line) and nothing written.
    with open(os.path.join(inner, "evil.json"), "w", encoding="utf-8") as scene:
        scene.write('{"glint": 1, "camera": {"position": [0, 0, 5]}}')
    os.symlink(folder, os.path.join(inner, "evil"))
    result, lines = batch(write_manifest(inner, [{"scene": "evil.json", **small(["{scene}/x.png"])}]), cwd=inner)
    check(result.returncode == 1 and [line["status"] for line in lines] == ["failed"],
          f"an output linking out through {{scene}}: {result.returncode} {lines}")
    check(lines and lines[0].get("exit_code") == 3 and "through a symbolic link" in lines[0].get("error", ""),
          f"an output linking out through {{scene}}: the job's error: {lines}")
    check(not os.path.exists(f"{folder}/x.png"), "an output linking out through {scene}: nothing written outside")
    inside = small([f"{inner}/b.png"])  # an absolute path that stays inside is a path like any other
    result, _ = batch(write_manifest(inner, [inside, small(["../a.png"], width=20)]), "--allow-external", cwd=inner)
    check(result.returncode == 0, f"--allow-external on the command line: exit 0: {result.stderr}")
    check(os.path.exists(f"{folder}/a.png") and os.path.exists(f"{inner}/b.png"), "--allow-external wrote both")


def test_output_folders_are_made():
    """A job's output folder that does not exist is made beneath the working folder (issue 29: the README's manifest
    failed every job with "No such file or directory"); one that would lie through a link outside is refused."""
    folder = fresh("made")
    os.makedirs(os.path.join(folder, "outside"))
    work_folder = os.path.join(folder, "work")
    os.makedirs(work_folder)
    os.symlink("../outside", os.path.join(work_folder, "out-link"))
    write_manifest(work_folder, [small(["renders/{index}/a.png", "renders/b_{index}.exr"])])
    result, lines = batch("jobs.jsonl", cwd=work_folder)
    check(result.returncode == 0 and lines and lines[0]["status"] == "ok" and
          os.path.isfile(os.path.join(work_folder, "renders/0/a.png")) and
          os.path.isfile(os.path.join(work_folder, "renders/b_0.exr")), f"made: {result.stderr}")
    write_manifest(work_folder, [small(["out-link/new/c.png"])])
    result, lines = batch("jobs.jsonl", cwd=work_folder)
    check(result.returncode == 3 and "outside the working folder" in result.stderr,
          f"made through a link outside: exit {result.returncode}: {result.stderr}")
    check(os.listdir(os.path.join(folder, "outside")) == [], "made: a folder was made outside")


def test_skip_existing_resumes():
    folder = fresh("resume")
    manifest = write_manifest(folder, [small([f"{folder}/{i}.png"]) for i in range(3)])
    os.makedirs(folder, exist_ok=True)
    result, _ = batch(manifest)
    check(result.returncode == 0, "first run")
    before = {name: os.stat(os.path.join(folder, name)).st_mtime_ns for name in ("0.png", "1.png", "2.png")}
    os.remove(f"{folder}/1.png")
    result, lines = batch(manifest, "--skip-existing")
    check([line["status"] for line in lines] == ["skipped", "ok", "skipped"], f"only the missing one: {lines}")
    check(os.stat(f"{folder}/0.png").st_mtime_ns == before["0.png"], "a skipped job's file is untouched")
    check("1 rendered, 0 failed, 2 skipped" in result.stderr, result.stderr)


def test_shards_and_stdin():
    folder = fresh("shards")
    # Outputs relative to the working folder, so that every run reads the same manifest (whose name each image
    # records) and writes into its own folder.
    jobs = [small(["{index:02}.png"], look_from=[i - 3, 1, 15]) for i in range(7)]
    manifest = write_manifest(folder, jobs)
    os.makedirs(f"{folder}/whole")
    with open(manifest, encoding="utf-8") as handle:
        result, _ = batch("-", stdin=handle.read(), cwd=f"{folder}/whole")
    check(result.returncode == 0, f"stdin manifest: {result.stderr}")
    result, _ = batch(manifest, cwd=f"{folder}/whole")
    check(result.returncode == 0, f"the whole batch: {result.stderr}")
    taken = []
    for index in range(3):
        os.makedirs(f"{folder}/shard{index}")
        result, lines = batch(manifest, "--shard", f"{index}/3", cwd=f"{folder}/shard{index}")
        check(result.returncode == 0, f"shard {index}: {result.stderr}")
        taken += [line["job"] for line in lines]
        for line in lines:
            name = f"{line['job']:02}.png"
            with open(f"{folder}/shard{index}/{name}", "rb") as a, open(f"{folder}/whole/{name}", "rb") as b:
                check(a.read() == b.read(), f"shard {index}'s {name} is the whole batch's, byte for byte")
    check(sorted(taken) == list(range(7)), f"the shards take every job once: {sorted(taken)}")
    env = {key: value for key, value in os.environ.items()
           if not key.startswith("SLURM_") and key != "JOB_COMPLETION_INDEX"}
    result, _ = batch(manifest, "--shard", "auto", env=env, cwd=f"{folder}/whole")
    check(result.returncode == 2 and "neither SLURM_ARRAY_TASK_ID" in result.stderr,
          f"--shard auto without its variables is a usage error: {result.returncode} {result.stderr}")
    slurm = dict(env, SLURM_ARRAY_TASK_ID="2", SLURM_ARRAY_TASK_MIN="1", SLURM_ARRAY_TASK_MAX="3",
                 SLURM_ARRAY_TASK_COUNT="3")
    os.makedirs(f"{folder}/slurm")
    result, lines = batch(manifest, "--shard", "auto", env=slurm, cwd=f"{folder}/slurm")
    check([line["job"] for line in lines] == [1, 4], f"Slurm task 2 of 1-3 is shard 1/3: {lines}")
    kube = dict(env, JOB_COMPLETION_INDEX="0")
    os.makedirs(f"{folder}/kube")
    result, lines = batch(manifest, "--shard", "auto", "--shard-count", "4", env=kube, cwd=f"{folder}/kube")
    check([line["job"] for line in lines] == [0, 4], f"Kubernetes index 0 of 4: {lines}")


def test_shards_resolve_only_their_own_jobs():
    """Issue 28: every line is parsed on every shard (a syntax error or a key a job may not set fails them all), but
    where a job's files lie is resolved only by the shard that runs it, so a million-line manifest split a million
    ways costs each machine one resolution, not a million."""
    folder = fresh("shard_confinement")
    os.makedirs(f"{folder}/work")
    os.makedirs(f"{folder}/outside")
    os.symlink("../outside", f"{folder}/work/link")
    # Job 1 writes through a link out: only the shard that runs it resolves that.
    manifest = write_manifest(f"{folder}/work", [small(["a0.png"]), small(["link/out1.png"]), small(["a2.png"])])
    result, lines = batch(manifest, "--shard", "0/2", cwd=f"{folder}/work")
    check(result.returncode == 0 and [line["job"] for line in lines] == [0, 2],
          f"shard 0/2 runs its own jobs whatever job 1's link leads to: {result.returncode} {result.stderr}")
    check(not os.listdir(f"{folder}/outside"), "job 1's file is not written by shard 0")
    for shard in (["--shard", "1/2"], []):
        result, lines = batch(manifest, *shard, cwd=f"{folder}/work")
        check(result.returncode == 3 and "jobs.jsonl:2: /outputs/0" in result.stderr and not lines,
              f"{shard or 'unsharded'}: job 1's file outside is refused before anything renders: {result.returncode} "
              f"{result.stderr}")
    check(not os.listdir(f"{folder}/outside"), "nothing written outside")
    # A path that leaves the folder as written (no filesystem needed to see it) fails every shard.
    dotdot = write_manifest(f"{folder}/work", [small(["a0.png"]), small(["../outside1.png"])], "dotdot.jsonl")
    result, lines = batch(dotdot, "--shard", "0/2", cwd=f"{folder}/work")
    check(result.returncode == 3 and "dotdot.jsonl:2: /outputs/0" in result.stderr and not lines,
          f"'..' on another shard's line fails this shard too: {result.returncode} {result.stderr}")
    bad_key = write_manifest(f"{folder}/work", [small(["a0.png"]), {"outputs": ["b.png"], "bogus": 1}], "bad.jsonl")
    result, lines = batch(bad_key, "--shard", "0/2", cwd=f"{folder}/work")
    check(result.returncode == 3 and "bad.jsonl:2" in result.stderr and not lines,
          f"a bad key on another shard's line fails this shard too: {result.returncode} {result.stderr}")


def test_sigterm_finishes_the_write_in_flight():
    folder = fresh("sigterm")
    manifest = write_manifest(folder, [small([f"{folder}/{i:03}.png"]) for i in range(400)])
    # Unbuffered, so that reading the first line takes no later one with it (communicate reads the pipe itself and
    # would never see what a buffered readline had taken: 4 files, 3 lines).
    process = subprocess.Popen([glint, "batch", manifest], stdout=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0)
    first = process.stdout.readline().decode()
    process.send_signal(signal.SIGTERM)
    rest, errors = (data.decode() for data in process.communicate(timeout=60))
    check(process.returncode == 128 + signal.SIGTERM, f"exit 143 after SIGTERM, got {process.returncode}")
    check("stopped by SIGTERM" in errors and "--skip-existing" in errors, f"says how to resume: {errors}")
    lines = [json.loads(line) for line in (first + rest).splitlines() if line.strip()]
    written = sorted(name for name in os.listdir(folder) if name.endswith(".png") and name != "jobs.jsonl")
    check(0 < len(lines) < 400, f"it stopped early: {len(lines)} jobs")
    check(len(written) == len(lines), f"every reported job's file and no other: {len(written)} files, {len(lines)} lines")
    check(not [name for name in os.listdir(folder) if ".glint-" in name], "no temporary file left")
    for name in written:
        png_text(os.path.join(folder, name))  # whole: every chunk's CRC checks


def test_job_timeout_fails_the_job_and_goes_on():
    folder = fresh("timeout")
    # The middle job takes minutes: the reference engine at 64x64 samples a pixel on a large image. The limit is
    # 4 s, not less: the first job makes the GL context and compiles, which under a loaded CTest can take long.
    manifest = write_manifest(folder, [
        small([f"{folder}/a.png"]),
        {"outputs": [f"{folder}/slow.png"], "width": 1600, "height": 1200, "engine": "reference",
         "reference_samples": 64},
        small([f"{folder}/c.png"], msaa=1),
    ])
    result, lines = batch(manifest, "--job-timeout", "4")
    check(result.returncode == 1, f"a timed-out job makes exit code 1, got {result.returncode}: {result.stderr}")
    check([line["status"] for line in lines] == ["ok", "failed", "ok"], f"statuses: {lines}")
    check(len(lines) == 3 and lines[1].get("error") == "timed out after 4 s", f"the timeout is the error: {lines}")
    check(os.path.exists(f"{folder}/c.png") and not os.path.exists(f"{folder}/slow.png"),
          "the next job is written, the timed-out one is not")
    check(not [name for name in os.listdir(folder) if ".glint-" in name], "the timed-out job's temporary is removed")
    check("3 jobs: 2 rendered, 1 failed, 0 skipped" in result.stderr, f"the summary counts across the restart: "
          f"{result.stderr}")
    result, _ = batch("-", "--job-timeout", "5", stdin=json.dumps(small([f"{folder}/d.png"])) + "\n")
    check(result.returncode == 2 and "--job-timeout needs a manifest file" in result.stderr, result.stderr)


def peak_rss_kb(manifest):
    process = subprocess.Popen([glint, "batch", manifest], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    return os.waitstatus_to_exitcode(status), usage.ru_maxrss


def test_memory_stays_flat():
    folder = fresh("memory")
    counts = (300, 3000)
    peaks = {}
    for count in counts:
        # Every job a different view and a different file: nothing to reuse but the scene and the programs.
        jobs = [{"outputs": [f"{folder}/{count}_{{index:04}}.png"], "width": 16, "height": 12,
                 "look_from": [-4 + (i % 100) * 0.01, 0, 17]} for i in range(count)]
        code, peaks[count] = peak_rss_kb(write_manifest(folder, jobs, f"{count}.jsonl"))
        check(code == 0, f"{count} jobs: exit {code}")
    growth = (peaks[3000] - peaks[300]) / 1024
    print(f"peak RSS: {peaks[300] / 1024:.1f} MiB after 300 jobs, {peaks[3000] / 1024:.1f} MiB after 3000 "
          f"({growth:+.1f} MiB)")
    check(growth < 4, f"memory grows with the jobs: {growth:.1f} MiB more for 2700 more jobs")


checks = [name for name in sorted(globals()) if name.startswith("test_")]
for name in checks:
    if only and name not in only:
        continue
    print("--", name)
    globals()[name]()
if failures:
    sys.exit(f"{len(failures)} checks failed")
print("all batch checks passed")
