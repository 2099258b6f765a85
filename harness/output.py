"""Output folders written whole or not at all.

A command writes into a fresh hidden folder beside the target (.NAME.partial-XXXX); only when every file
is written does commit() put it in the target's place (the previous folder, if any, is moved aside
first and removed after). A failure or an interrupt before that leaves the target as it was. The
target must be new, empty, or a folder the harness wrote (it never deletes files it did not write).
"""

import errno
import os
import shutil
import tempfile
from pathlib import Path

from .errors import OutputError, UsageError

MARKER = ".harness-output"  # written into every folder the harness writes
# what the harness wrote before it left a marker: such a folder may be replaced too
KNOWN_FILES = {"results.csv", "summary.json", "sweep.csv", "trade_offs.png", "fig2a_ballast_mass.png",
               "fig2b_sawtooth.png", "fig3a_x.png", "fig3b_z.png", "fig4_pitch.png", "speed.png",
               "angle_of_attack.png"}


def folder_argument(text):
    """argparse type of --output-dir: a non-empty path (an empty one would mean the current folder)."""
    if not text.strip():
        import argparse
        raise argparse.ArgumentTypeError("must name a folder (an empty name would write into the current folder)")
    return Path(text)


class OutputFolder:
    def __init__(self, target, option="--output-dir"):
        self.target = Path(target)
        self.option = option
        self.path = None  # the folder to write into, once prepare() has made it
        self._made = []   # parent folders prepare() created, removed again by discard()

    def _refuse(self, why):
        raise UsageError(f"{self.option} {self.target}: {why}")

    def prepare(self):
        """Check the target and make the temporary folder, before any work is done."""
        target = self.target
        if target.exists() or target.is_symlink():
            if not target.is_dir():
                self._refuse("is a file, not a folder; choose a folder")
            entries = {p.name for p in target.iterdir()}
            if entries and MARKER not in entries and not entries <= KNOWN_FILES:
                foreign = sorted(entries - KNOWN_FILES)[:3]
                self._refuse(f"exists and holds files the harness did not write ({', '.join(foreign)}); "
                             f"choose a new or empty folder")
        parent = target.resolve().parent
        missing = []
        for folder in [parent, *parent.parents]:
            if folder.exists():
                break
            missing.append(folder)
        try:
            for folder in reversed(missing):
                folder.mkdir()
                self._made.append(folder)
            self.path = Path(tempfile.mkdtemp(prefix=f".{target.name}.partial-", dir=parent))
        except OSError as error:
            self._remove_made()
            self._refuse(f"cannot write there: {error.strerror or error}")
        return self.path

    def commit(self):
        """Put the finished folder in the target's place."""
        try:
            (self.path / MARKER).write_text("written by python -m harness; the harness may replace this folder\n")
            old = None
            if self.target.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{self.target.name}.old-", dir=self.path.parent))
                os.rename(self.target, old / "folder")
            try:
                os.rename(self.path, self.target)
            except OSError:
                if old is not None:
                    os.rename(old / "folder", self.target)
                raise
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        except OSError as error:
            self.discard()
            raise write_error(self.target, error) from None
        self.path = None

    def discard(self):
        if self.path is not None:
            shutil.rmtree(self.path, ignore_errors=True)
            self.path = None
        self._remove_made()

    def _remove_made(self):
        for folder in reversed(self._made):
            try:
                folder.rmdir()
            except OSError:
                pass
        self._made = []


def write_error(target, error):
    """OutputError for an OSError met while writing into target."""
    why = error.strerror or str(error)
    if error.errno == errno.ENOSPC:
        why += " (free some space)"
    return OutputError(f"could not write {target}: {why}; it is as it was before")
