"""Where the repository is, and paths and command lines as a generated doc shows them."""
import shlex
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
BINARY = REPO / "build" / "bin" / "vdbpack"


def shown_path(path):
    """@a path as a report shows it: relative to the repository when it lies inside it,
    else OUTSIDE/NAME (its last name only), so that a report names no path of one
    machine. A relative path is taken from the current folder."""
    path = Path(path).absolute()
    if path == REPO:
        return "."
    if REPO in path.parents:
        return str(path.relative_to(REPO))
    return "OUTSIDE/" + path.name


def shown_command(command):
    """@a command (a shell line) as a report shows it: every absolute path argument (or
    --key=path value) as shown_path() shows it; everything else as it is."""
    def arg(a):
        key, eq, value = a.partition("=") if a.startswith("--") and "=" in a else ("", "", a)
        return key + eq + shown_path(value) if value.startswith("/") else a
    return shlex.join(arg(a) for a in shlex.split(command))
