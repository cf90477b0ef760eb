"""Checksums of results and meshes, so that a corrupted or truncated file is detected and
rebuilt instead of silently used.

Every result directory gets a `SHA256SUMS` (written last, inside the atomic scratch directory)
and every workflow mesh a `<mesh>.sha256` beside it. `check(path)` says whether a result
directory or mesh is intact; the workflow calls `remove_corrupt` on its outputs before it
builds the job graph, so Snakemake sees them missing and rebuilds them (and what depends on
them).
"""

import hashlib
from pathlib import Path

SUMS = "SHA256SUMS"


def sha256(path, chunk=1 << 20):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while block := f.read(chunk):
            h.update(block)
    return h.hexdigest()


def write_sums(directory):
    """SHA256SUMS over every file of `directory` (sha256sum's format)."""
    d = Path(directory)
    lines = [f"{sha256(p)}  {p.relative_to(d)}" for p in sorted(d.rglob("*"))
             if p.is_file() and p.name != SUMS]
    (d / SUMS).write_text("\n".join(lines) + "\n")


def write_mesh_sum(mesh):
    Path(f"{mesh}.sha256").write_text(sha256(mesh) + "\n")


def check(path):
    """None if the result directory or mesh file at `path` is intact, else why not."""
    p = Path(path)
    if p.is_dir():
        sums = p / SUMS
        if not sums.exists():
            return f"{sums} is missing"
        for line in sums.read_text().splitlines():
            digest, name = line.split("  ", 1)
            f = p / name
            if not f.exists():
                return f"{f} is missing"
            if sha256(f) != digest:
                return f"{f} does not match its checksum"
        return None
    side = Path(f"{p}.sha256")
    if not p.exists():
        return f"{p} is missing"
    if not side.exists():
        return f"{side} is missing"
    return None if sha256(p) == side.read_text().strip() else f"{p} does not match its checksum"


def remove_corrupt(paths, say=print, dry_run=False):
    """Remove every existing result directory or mesh in `paths` that fails `check` (so that
    it is rebuilt); returns their paths. dry_run: only report them."""
    import shutil

    removed = []
    for path in paths:
        p = Path(path)
        if not p.exists():
            continue
        why = check(p)
        if why is None:
            continue
        say(f"integrity: {why}: " + (f"{p} would be removed and rebuilt (dry run)" if dry_run
                                     else f"removing {p} so that it is rebuilt"))
        removed.append(str(p))
        if dry_run:
            continue
        if p.is_dir():
            shutil.rmtree(p)
        else:
            p.unlink()
            Path(f"{p}.sha256").unlink(missing_ok=True)
    return removed
