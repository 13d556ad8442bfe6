"""The attempt budget of a random placement (2D segments and 3D discs): progress on a stream
every few seconds once a placement takes long, and a GenerationError after the allowed attempts."""

import time

from ..errors import GenerationError


class PlacementBudget:
    """Counts placement attempts: progress on a stream every few seconds once a placement takes
    long, and a GenerationError after max_total attempts for all fissures together.  number None:
    the count is open (3D --p32: discs until an intensity is reached; `target` says which)."""

    def __init__(self, number, max_total, stream=None, every_s=2.0, what="fissure", target=None,
                 unit="placement attempts", short_unit="attempts"):
        self.number, self.max_total, self.stream, self.every_s = number, max_total, stream, every_s
        self.what, self.target, self.unit, self.short_unit = what, target, unit, short_unit
        self.total = 0
        self.prog = "sphfrac fissures"      # the name the progress lines start with
        self.t0 = self.last = time.time()

    def _placed(self, nkept):
        if self.number is None:
            return "%d %ss (%s)" % (nkept, self.what, self.target or "open count")
        return "%d of %d %ss" % (nkept, self.number, self.what)

    def attempt(self, k, nkept, count=True):
        """One attempt at placing fissure k (nkept placed); count False: shown, not counted."""
        self.total += 1 if count else 0
        if self.total > self.max_total:
            raise GenerationError(
                "gave up after %d %s in total (--max-total-tries): placed %s; use "
                "fewer or %s %ss, a smaller --min-dist/--edge-dist, or raise --max-total-tries"
                % (self.max_total, self.unit, self._placed(nkept),
                   "smaller" if self.what == "disc" else "shorter", self.what))
        if self.stream is not None:
            now = time.time()
            if now - self.last >= self.every_s:
                self.last = now
                which = ("%d of %d" % (k + 1, self.number) if self.number is not None
                         else "%d (%s)" % (k + 1, self.target or "open count"))
                self.stream.write("%s: placing %s %s: %d %s so far (%.0f s, at most "
                                  "%d in total)\n" % (self.prog, self.what, which, self.total,
                                                      self.short_unit, now - self.t0,
                                                      self.max_total))
                self.stream.flush()
