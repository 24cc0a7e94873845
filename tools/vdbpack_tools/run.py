"""Calling vdbpack and reading what it writes: packs in parallel, `vdbpack analyze
--poses`, and the files of an output folder (run.json, summary.json, radial.csv,
pellets.csv; docs/cli.md describes them)."""
import csv
import json
import math
import os
import subprocess
import threading
import tomllib
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from .paths import BINARY, REPO
from .reference import bed_file
from .report import write_atomic

# Exit codes of a pack that still wrote its bed: 3 (feed blocked), 4 (max steps).
KEPT_EXITS = (0, 3, 4)


class VdbpackError(Exception):
    """vdbpack failed, or an output folder does not hold what a run writes; the message
    names the command or the file."""


def read_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError) as e:
        raise VdbpackError(f"{path}: {e}") from e


def read_radial(path):
    """radial.csv as a list of rows {column: number}."""
    try:
        with open(path, newline="") as f:
            return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    except (OSError, ValueError) as e:
        raise VdbpackError(f"{path}: {e}") from e


def read_poses(path):
    """A pose table (pellets.csv, or another tool's with the same columns) as a list of
    rows {column: text} that hold at least x_mm, y_mm, z_mm, qw, qx, qy, qz."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise VdbpackError(f"{path}: {e.strerror}") from e
    missing = [c for c in ("x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz") if rows and c not in rows[0]]
    if missing:
        raise VdbpackError(f"{path}: no column {', '.join(missing)} (expected a pose table with columns "
                           "x_mm,y_mm,z_mm,qw,qx,qy,qz)")
    return rows


def read_output(folder, radial=True):
    """The records of a pack or analysis folder: {"run": run.json (None when the folder
    is an analysis's), "summary": summary.json, "radial": radial.csv rows}."""
    folder = Path(folder)
    run = read_json(folder / "run.json") if (folder / "run.json").is_file() else None
    return {"run": run, "summary": read_json(folder / "summary.json"),
            "radial": read_radial(folder / "radial.csv") if radial else None}


def is_current(folder, command, bed_text=None):
    """True when @a folder holds the finished results of @a command (run.json's
    command_line, and a summary.json) and, when given, of the bed file @a bed_text."""
    folder = Path(folder)
    try:
        done = json.loads((folder / "run.json").read_text())
    except (OSError, ValueError):
        return False
    if not (folder / "summary.json").is_file() or done.get("command_line") != command:
        return False
    return bed_text is None or (folder / "bed.toml").read_text() == bed_text


def analyze_poses(vdbpack, poses, bed, voxel_size, folder, extra=(), reuse=False):
    """`vdbpack analyze --poses POSES --bed data/beds/BED.toml --voxel-size H -o FOLDER` (no
    report) and its {"summary", "radial"}. With @a reuse an analysis newer than its pose
    table is read, not made again."""
    poses, folder = Path(poses), Path(folder)
    summary = folder / "summary.json"
    if not (reuse and summary.is_file() and summary.stat().st_mtime >= poses.stat().st_mtime):
        cmd = [str(vdbpack), "analyze", "--poses", str(poses), "--bed", str(bed_file(bed)),
               "--voxel-size", f"{voxel_size:g}", "-o", str(folder), "--no-report", "-q", *extra]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise VdbpackError(f"analysis of {poses} failed ({proc.returncode}):\n  {' '.join(cmd)}\n"
                               f"{proc.stderr.strip()}")
    out = read_output(folder)
    return {"summary": out["summary"], "radial": out["radial"]}


def version(vdbpack):
    """`vdbpack --version`'s line."""
    return subprocess.run([str(vdbpack), "--version"], capture_output=True, text=True).stdout.strip()


def check_binary(vdbpack):
    """The absolute path of @a vdbpack, which must be an executable file."""
    path = os.path.abspath(vdbpack)
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise VdbpackError(f"no vdbpack binary at {path}: build it with tools/setup.sh, or pass --vdbpack PATH")
    return path


def add_run_options(p, name):
    """The options every packing tool of tools/ shares: parallel packs, run folders under
    build/<name>, the report docs/<name>.md, reuse, the binary, extra overrides."""
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel packs")
    p.add_argument("--work", default=str(REPO / "build" / name), help="run folders")
    p.add_argument("--output", default=str(REPO / "docs" / f"{name}.md"), help="report")
    p.add_argument("--reuse", action="store_true", help="skip runs already done with the same command")
    p.add_argument("--vdbpack", default=str(BINARY), help="the vdbpack binary")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="extra override passed to every pack (repeatable)")


def prepare_bed(bed, h, work, user_sets, tool="validate.py"):
    """(bed file, overrides, notes) to pack data/beds/BED.toml at voxel size @a h. vdbpack
    refuses a voxel larger than the container's wall or base, and the container cannot be
    overridden, so such a bed is packed from a copy (WORK/<h>/<bed>/bed.toml) with those
    raised to one voxel (outside the packing space); analysis.rings is lowered when the
    rings would be narrower than a voxel. The notes say what was adapted."""
    path = bed_file(bed)
    text = path.read_text()
    spec = tomllib.loads(text)
    box = spec["container"]
    extra, notes = [f"grid.voxel_size={h:g}"], []
    thin = [k for k in ("wall_thickness", "base_thickness") if box.get(k, 0.6) < h]
    if thin:
        if "file" in box or any("file" in p for p in spec.get("pellets", [])):
            raise VdbpackError(f"{bed}: voxel size {h:g} mm exceeds the container's {thin[0]}, and a bed "
                               "with mesh files cannot be copied to thicken it")
        lines, section, header = text.splitlines(), None, None
        for i, line in enumerate(lines):
            if line.strip().startswith("["):
                section = line.split("#")[0].strip()
                header = i if section == "[container]" else header
            key = line.split("=")[0].strip()
            if section == "[container]" and key in thin:
                lines[i] = f"{key} = {h:g}  # {tool}: raised to one voxel"
                thin.remove(key)
        lines[header + 1:header + 1] = [f"{k} = {h:g}  # {tool}: one voxel" for k in thin]
        path = Path(work) / f"{h:g}" / bed / "bed.toml"
        write_atomic(path, "\n".join(lines) + "\n")
        notes.append(f"container wall and base thickened to {h:g} mm in a copy of the bed file, "
                     f"{path.relative_to(work)} (outside the packing space)")
    rings = spec.get("analysis", {}).get("rings", 50)
    if box.get("type") == "column" and not any(s.startswith("analysis.rings=") for s in user_sets):
        radius = box["inner_diameter"] / 2
        if radius / rings < h:
            extra.append(f"analysis.rings={math.floor(radius / h + 1e-9)}")
            notes.append(f"{extra[-1]} ({rings} rings would be narrower than a voxel)")
    return path, extra, notes


def run_packs(runs, work, jobs, reuse=False, done=None):
    """Pack every run ({"argv", "command", "dir", "bed_text"}: its folder is WORK/dir), @a jobs
    at a time; with @a reuse a run whose folder holds its results already is skipped.
    @a done(run, how) is called as each run ends ("" packed, "reused"). A pack that fails
    (an exit code other than 0, 3 or 4), or Ctrl-C, stops every pack still running and
    raises VdbpackError. Returns (packed, reused)."""
    work = Path(work)
    todo = [r for r in runs if not (reuse and is_current(work / r["dir"], r["command"], r.get("bed_text")))]
    for r in runs:
        if r not in todo and done:
            done(r, "reused")
    live, lock, failed = set(), threading.Lock(), threading.Event()

    def pack(run):
        with lock:  # no new pack once the runs are stopping
            if failed.is_set():
                return run
            proc = subprocess.Popen(run["argv"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            live.add(proc)
        _, err = proc.communicate()
        with lock:
            live.discard(proc)
        if proc.returncode not in KEPT_EXITS and not failed.is_set():
            tail = "\n".join(err.strip().splitlines()[-15:])
            raise VdbpackError(f"pack failed with exit code {proc.returncode}:\n  {run['command']}\n{tail}")
        return run

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(pack, r) for r in todo]
        try:
            for future in as_completed(futures):
                run = future.result()
                if done and not failed.is_set():
                    done(run, "")
        except (VdbpackError, KeyboardInterrupt) as e:
            for f in futures:
                f.cancel()
            with lock:
                failed.set()
                for proc in live:
                    proc.terminate()
            raise e if isinstance(e, VdbpackError) else VdbpackError("interrupted") from None
    return len(todo), len(runs) - len(todo)
