"""Test helper: a package "installed" into a folder as pip leaves it, so entry points of other packages
(cone_mj.methods, cone_mj.tasks) can be tested without installing anything."""

from pathlib import Path


def write_distribution(
    root: Path, dist: str, group: str, entry_points: dict[str, str], files: dict[str, str]
) -> None:
    """`files` (path -> text) under root and <dist>-0.1.dist-info declaring `entry_points` in `group`."""
    for path, body in files.items():
        (root / path).parent.mkdir(parents=True, exist_ok=True)
        (root / path).write_text(body)
    info = root / f"{dist}-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1\n")
    lines = "".join(f"{k} = {v}\n" for k, v in entry_points.items())
    (info / "entry_points.txt").write_text(f"[{group}]\n{lines}")
