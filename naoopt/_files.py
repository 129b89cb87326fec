"""Atomic writes of folders (internal): build beside the target, then swap it into place."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path


def atomic_folder(target: Path, fill: Callable[[Path], None], keep: tuple[str, ...] = ()) -> Path:
    """Build ``target`` in a temporary folder with ``fill`` and swap it into place.

    Files of an existing ``target`` named in ``keep`` are carried over unless ``fill`` wrote
    them anew. If ``fill`` raises, ``target`` is left as it was and no temporary remains.
    """
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.tmp"))
    try:
        fill(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it private; a results folder is not
        if target.is_dir():
            for name in keep:
                if (target / name).exists() and not (tmp / name).exists():
                    shutil.copy2(target / name, tmp / name)
            old = target.with_name(f".{target.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.replace(target, old)
            os.replace(tmp, target)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, target)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return target
