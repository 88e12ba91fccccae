"""Reading a result file while it is written: reopen when it is replaced, retry when a read races the writer."""
import os
from pathlib import Path

from engine.io.results import ResultFile


class FollowedFile:
    """One result file, re-read on ``poll()``; ``frame(i)`` and ``events()`` read through it."""

    def __init__(self, path):
        self.path = Path(path)
        self.reader = None
        self.inode = None

    def poll(self) -> int:
        """The number of frames now in the file (0 while it does not exist yet)."""
        try:
            inode = os.stat(self.path).st_ino
        except FileNotFoundError:
            self.close()
            return 0
        try:
            if self.reader is None or inode != self.inode:     # a resumed job's file is a new one
                self.close()
                self.reader, self.inode = ResultFile(self.path), inode
            else:
                self.reader.refresh()
            return self.reader.frame_count
        except (OSError, ValueError, KeyError):    # caught the writer between two flushes: next poll
            self.close()
            return 0

    def frame(self, index):
        return self.reader.frame(index)

    def times(self):
        return self.reader.times if self.reader else []

    def events(self):
        return self.reader.events() if self.reader else []

    @property
    def status(self):
        return self.reader.status if self.reader else "absent"

    @property
    def l0(self):
        return float(self.reader.attrs["l0_m"]) if self.reader else 1e-3

    def close(self):
        if self.reader is not None:
            try:
                self.reader.close()
            except Exception:
                pass
        self.reader = None
