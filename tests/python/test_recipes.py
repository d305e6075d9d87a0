"""The documented cluster recipes (docs/datasets.md, "Running on a cluster") as far as they run here.

The Slurm job array's task body is run for every SLURM_ARRAY_TASK_ID of a
4-task array (sbatch is not available); the parts, concatenated in name
order, equal the unsharded CLI output.
"""
import os
import subprocess

from conftest import CLI

SLURM_BODY = """#!/bin/bash
N=4
alhazen generate --seed 2024 --count 9 --threads "$SLURM_CPUS_PER_TASK" \\
    --shard "$SLURM_ARRAY_TASK_ID/$N" --output "ref/part-$(printf %05d "$SLURM_ARRAY_TASK_ID").jsonl"
"""


def test_slurm_array_task_body(tmp_path):
    bindir = tmp_path / "bin"
    bindir.mkdir()
    (bindir / "alhazen").symlink_to(CLI)
    (tmp_path / "ref").mkdir()
    script = tmp_path / "job.sh"
    script.write_text(SLURM_BODY)
    env = dict(os.environ, PATH=f"{bindir}{os.pathsep}{os.environ['PATH']}", SLURM_CPUS_PER_TASK="2")
    for task in (3, 1, 4, 2):  # any order, as a scheduler would
        subprocess.run(["bash", str(script)], cwd=tmp_path, env=dict(env, SLURM_ARRAY_TASK_ID=str(task)), check=True)
    parts = sorted(p for p in (tmp_path / "ref").iterdir() if p.name.endswith(".jsonl"))
    assert [p.name for p in parts] == [f"part-0000{k}.jsonl" for k in (1, 2, 3, 4)]
    manifests = sorted(p.name for p in (tmp_path / "ref").iterdir() if p.name.endswith(".manifest.json"))
    assert len(manifests) == 4
    whole = subprocess.run([CLI, "generate", "--seed", "2024", "--count", "9"], capture_output=True, check=True).stdout
    assert b"".join(p.read_bytes() for p in parts) == whole
    assert len(whole.splitlines()) == 9 * 26
