"""Output folders written whole or not at all, and nothing of the user's touched.

A command writes into a fresh hidden folder beside the target (.NAME.partial-XXXX); only when every file
is written does commit() put it in the target's place (the previous folder, if any, is moved aside
first and removed after). A failure or an interrupt (Ctrl-C, SIGTERM) before that leaves the target as
it was.

The target must be new, empty, or a folder the harness wrote: commit() leaves a record (MARKER) of the
files it wrote, their sizes and modification times, and a folder is replaced only if it holds exactly
those files, unchanged; a file of the user's beside them, or one changed since, is refused (the
harness never deletes files it did not write). A target that is a symbolic link is written through
(the folder it points to is replaced, the link stays); a mount point cannot be replaced and is refused
before any work is done. A partial folder left by a process that was killed outright (SIGKILL) holds
a record of its owner (PARTIAL_MARKER): the next command that writes beside it removes it.
"""

import errno
import json
import os
import shutil
import signal
import socket
import tempfile
import threading
from pathlib import Path

from .errors import OutputError, UsageError

MARKER = ".harness-output"  # written into every folder the harness writes: the files it wrote
PARTIAL_MARKER = ".harness-partial"  # in a temporary folder while it is written: its owner
# what the harness wrote before its marker listed the files: a folder with the old one-line marker may hold these
KNOWN_FILES = {"results.csv", "summary.json", "sweep.csv", "trade_offs.png", "fig2a_ballast_mass.png",
               "fig2b_sawtooth.png", "fig3a_x.png", "fig3b_z.png", "fig4_pitch.png", "speed.png",
               "angle_of_attack.png", "replay.csv", "rms.csv", "replay.png"}


def make_folders(folder, made):
    """Make the folder and the folders above it that do not exist, outermost first, each appended to made as
    it is made (so that the caller can take back what it made if it fails later)."""
    missing = []
    for place in (folder, *folder.parents):
        if place.exists():
            break
        missing.append(place)
    for place in reversed(missing):
        place.mkdir()
        made.append(place)


def remove_folders(made):
    """Take back the folders make_folders made (innermost first), those that are still empty."""
    for folder in reversed(made):
        try:
            folder.rmdir()
        except OSError:
            pass


def folder_argument(text):
    """argparse type of --output-dir: a non-empty path (an empty one would mean the current folder)."""
    if not text.strip():
        import argparse
        raise argparse.ArgumentTypeError("must name a folder (an empty name would write into the current folder)")
    return Path(text)


def _owner():
    return {"pid": os.getpid(), "host": socket.gethostname()}


def _mark_owner(folder):
    (folder / PARTIAL_MARKER).write_text(json.dumps(_owner()) + "\n")


def _abandoned(folder):
    """Whether a temporary folder is this harness's and its owner process has gone (on this machine)."""
    try:
        owner = json.loads((folder / PARTIAL_MARKER).read_text())
        pid, host = int(owner["pid"]), owner["host"]
    except (OSError, ValueError, KeyError, TypeError):
        return False  # not ours, or being written: leave it
    if host != socket.gethostname():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:
        return False
    return False


def remove_abandoned(parent):
    """Remove the temporary folders (.NAME.partial-*, .NAME.old-*) that killed harness processes left in parent."""
    try:
        candidates = [p for p in Path(parent).iterdir() if p.name.startswith(".") and p.is_dir()
                      and (".partial-" in p.name or ".old-" in p.name)]
    except OSError:
        return
    for folder in candidates:
        if _abandoned(folder):
            shutil.rmtree(folder, ignore_errors=True)


def _record(folder):
    """{name: [size, mtime_ns]} of the files in folder (the marker's record)."""
    return {p.name: [p.stat().st_size, p.stat().st_mtime_ns] for p in folder.iterdir()
            if p.name not in (MARKER, PARTIAL_MARKER)}


def foreign_files(folder):
    """The entries of an existing folder that the harness did not write (or that changed since), and why."""
    entries = {p.name for p in folder.iterdir()}
    if not entries:
        return [], ""
    if MARKER not in entries:
        return sorted(entries)[:3], "holds files the harness did not write"
    try:
        record = json.loads((folder / MARKER).read_text())
        files = record["files"]
    except (ValueError, KeyError, TypeError):  # the one-line marker of earlier versions
        return sorted(entries - KNOWN_FILES - {MARKER})[:3], "holds files the harness did not write"
    except OSError as error:
        return [MARKER], f"cannot be read ({error.strerror})"
    present = _record(folder)
    unknown = sorted(set(present) - set(files))
    if unknown or set(entries) - set(present) - {MARKER}:
        return (unknown or sorted(set(entries) - set(present) - {MARKER}))[:3], "holds files the harness did not write"
    changed = sorted(n for n in present if list(files[n]) != present[n])
    return changed[:3], "holds files changed since the harness wrote them"


class OutputFolder:
    def __init__(self, target, option="--output-dir"):
        self.target = Path(target)  # as the user named it (messages)
        self.place = self.target    # where the folder is: through a symbolic link, the folder it points to
        self.option = option
        self.path = None  # the folder to write into, once prepare() has made it
        self._made = []   # parent folders prepare() created, removed again by discard()

    def _refuse(self, why):
        raise UsageError(f"{self.option} {self.target}: {why}")

    def prepare(self):
        """Check the target and make the temporary folder, before any work is done."""
        if self.target.is_symlink():
            self.place = Path(os.path.realpath(self.target))  # write through the link; the link stays
        place = self.place
        if place.exists():
            if not place.is_dir():
                self._refuse("is a file, not a folder; choose a folder")
            if os.path.ismount(place):
                self._refuse("is a mount point, which cannot be replaced whole (the harness writes a new folder and "
                             "renames it into place): give a folder inside it")
            try:
                names, why = foreign_files(place)
            except OSError as error:
                self._refuse(f"cannot be read: {error.strerror}")
            if names:
                self._refuse(f"exists and {why} ({', '.join(names)}); choose a new or empty folder")
            if not os.access(place, os.W_OK):
                self._refuse("is read-only; choose a folder the harness may replace")
        parent = place.resolve().parent
        try:
            make_folders(parent, self._made)
            remove_abandoned(parent)
            self.path = Path(tempfile.mkdtemp(prefix=f".{place.name}.partial-", dir=parent))
            _mark_owner(self.path)
        except OSError as error:
            self.discard()
            self._refuse(f"cannot write there: {error.strerror or error}")
        return self.path

    def commit(self):
        """Put the finished folder in the target's place. Ctrl-C and SIGTERM wait until it is there (or the old
        one is back): between the two renames the target would be missing."""
        with _signals_held():
            self._commit()

    def _commit(self):
        old = None
        try:
            (self.path / PARTIAL_MARKER).unlink()
            record = dict(written_by="python -m harness; the harness may replace this folder while it holds only "
                                     "these files, unchanged", files=_record(self.path))
            (self.path / MARKER).write_text(json.dumps(record, indent=1) + "\n")
            if self.place.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{self.place.name}.old-", dir=self.path.parent))
                _mark_owner(old)
                os.rename(self.place, old / "folder")
            try:
                os.rename(self.path, self.place)
            except OSError:
                if old is not None:
                    os.rename(old / "folder", self.place)
                raise
        except OSError as error:
            self.discard()
            if old is not None and not (old / "folder").exists():
                shutil.rmtree(old, ignore_errors=True)
            raise write_error(self.target, error) from None
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        self.path = None

    def discard(self):
        if self.path is not None:
            shutil.rmtree(self.path, ignore_errors=True)
            self.path = None
        self._remove_made()

    def _remove_made(self):
        remove_folders(self._made)
        self._made = []


class _signals_held:
    """Ctrl-C and SIGTERM recorded inside the block and acted on when it ends (as their handlers would have:
    KeyboardInterrupt, the command line's Terminated). Python runs signal handlers in the main thread, so
    replacing them there holds the signal whichever thread the system delivers it to."""
    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __enter__(self):
        self.caught, self.previous = [], {}
        if threading.current_thread() is threading.main_thread():
            self.previous = {s: signal.signal(s, lambda signum, frame: self.caught.append(signum)) for s in self.SIGNALS}

    def __exit__(self, *exc):
        for signum, handler in self.previous.items():
            signal.signal(signum, handler)
        if self.caught:
            handler = self.previous[self.caught[0]]
            if callable(handler):
                handler(self.caught[0], None)
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), self.caught[0])


def write_error(target, error):
    """OutputError for an OSError met while writing into target."""
    why = error.strerror or str(error)
    if error.errno == errno.ENOSPC:
        why += " (free some space)"
    return OutputError(f"could not write {target}: {why}; it is as it was before")
