"""Progress for long calls: the caller's callback and, when tqdm is installed, a bar."""


def _tqdm():
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm


class Bar:
    """A context whose value is the callback the core calls with its reports (dicts with
    ``fraction``, and for a solve ``finished`` and ``starts``; for a sweep ``done`` and
    ``points``), or None when there is neither a callback nor a bar to feed."""

    def __init__(self, progress, bar, description, unit="point"):
        self.progress = progress
        self.tqdm = _tqdm() if bar else None
        self.description = description
        self.unit = unit
        self.bar = None

    def __enter__(self):
        if self.progress is None and self.tqdm is None:
            return None
        return self.report

    def report(self, report):
        if self.tqdm is not None:
            total = report.get("starts", report.get("points"))
            count = report.get("finished", report.get("done"))
            if self.bar is None and total:
                self.bar = self.tqdm(total=total, desc=self.description, unit=self.unit, leave=False)
            if self.bar is not None and count is not None:
                self.bar.update(count - self.bar.n)
        if self.progress is not None:
            self.progress(report)

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.close()
        return False
