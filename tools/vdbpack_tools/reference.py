"""The reference data in data/: the bed files, Table 1 of Caulkin et al. (2009), and the
rigid-body pose tables (data/reference/blender, data/reference/bullet: their READMEs say
how each was made)."""
import csv
import json
from pathlib import Path

from .paths import REPO

BEDS = REPO / "data" / "beds"
REFERENCE = REPO / "data" / "reference"
TABLE1 = REFERENCE / "caulkin2009-table1.csv"

# Blender rigid-body beds (data/reference/blender/README.md): (run, bed file, contact
# model). HC1's hull run is the like-for-like reference of solid cylinders; the mesh runs
# share the rings' contact model, whose pellets overlap a little.
BLENDER_RUNS = [("HC1_n180_s1", "hc1", "convex hull"), ("HC1mesh_n180_s1", "hc1", "triangle mesh"),
                ("HC1mesh_n180_s2", "hc1", "triangle mesh"), ("HC4_n205_s1", "hc4", "triangle mesh")]
# Bullet rigid-body beds with clean contacts (data/reference/bullet/README.md: every pellet
# a convex prism, a compound of convex ring sectors or a sphere; friction 0.5, untapped):
# per bed file, its runs (seeds).
BULLET_RUNS = {
    "hc1": ["HC1_n180_s1", "HC1_n180_s2", "HC1_n180_s3"],
    "hc2": ["HC2_n180_s1", "HC2_n180_s2"],
    "hc3": ["HC3_n190_s1", "HC3_n190_s2"],
    "hc4": ["HC4_n205_s1", "HC4_n205_s2", "HC4_n205_s3"],
    "spheres-dd3": ["SPH3_n45_s1", "SPH3_n45_s2", "SPH3_n45_s3"],
    "spheres-dd5": ["SPH5_n130_s1", "SPH5_n130_s2", "SPH5_n130_s3"],
    "spheres-dd10": ["SPH10_n560_s1", "SPH10_n560_s2", "SPH10_n560_s3"],
    "ta1": ["TA1_n400_s1", "TA1_n400_s2", "TA1_n400_s3"],
}
# The Table 1 bed of a ring or solid cylinder, by its hole (mm).
HC_BY_HOLE = {0.0: "hc1", 2.0: "hc2", 4.0: "hc3", 6.0: "hc4"}


class DataError(Exception):
    """A reference file that is missing or does not hold what it should; the message
    names the file."""


def bed_file(name):
    """data/beds/NAME.toml, which must exist."""
    path = BEDS / f"{name}.toml"
    if not path.is_file():
        raise DataError(f"bed file {path.relative_to(REPO)} not found")
    return path


def table1(path=TABLE1):
    """Table 1 of Caulkin et al. (2009): {bed (lower case): {column: value}}, the voidages and
    their stdevs as numbers, everything else as text."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        return {r["bed"].lower(): {k: float(v) if k.endswith(("voidage", "stdev")) else v for k, v in r.items()}
                for r in rows}
    except (OSError, KeyError, ValueError) as e:
        raise DataError(f"{path}: {e!r} (expected the columns of data/reference/caulkin2009-table1.csv)") from e


def pose_table(source, run):
    """The pose table of a rigid-body run: data/reference/SOURCE/RUN/poses.csv."""
    return REFERENCE / source / run / "poses.csv"


def runs_with_poses(folder):
    """The run folders under @a folder that hold a poses.csv, sorted by name."""
    return sorted(p.parent for p in Path(folder).glob("*/poses.csv"))


def bed_of_run(run):
    """The bed file name (data/beds/NAME.toml) whose pellets and column a rigid-body run
    poured, from its meta.json: a sphere gives spheres-ddN for a column of N sphere
    diameters, a cylinder with tubes ta1, else the hole hc1-hc4."""
    try:
        meta = json.loads((Path(run) / "meta.json").read_text())
        pellet = meta["pellet"]
        if pellet.get("shape") == "sphere":
            name = f"spheres-dd{meta['column_inner_diameter_mm'] / pellet['diameter_mm']:g}"
        elif meta.get("tubes"):
            name = "ta1"
        else:
            hole = float(pellet["hole_mm"])
            if hole not in HC_BY_HOLE:
                raise DataError(f"{run}/meta.json: hole_mm {hole:g} is none of {sorted(HC_BY_HOLE)}")
            name = HC_BY_HOLE[hole]
    except (OSError, KeyError, ValueError, TypeError) as e:
        raise DataError(f"{run}/meta.json: {e!r} (expected the meta.json of a bullet-pour run)") from e
    if not (BEDS / f"{name}.toml").is_file():
        raise DataError(f"{run}/meta.json: no bed file data/beds/{name}.toml for this run")
    return name, meta
