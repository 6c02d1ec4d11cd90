"""Fixed number formats (markdown and CSV), the noise note, the geometric mean and the register-cap order."""

import math
import re
import statistics


def fnum(v, digits=0):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    s = "{:.{}f}".format(v, digits)
    return "0" if re.fullmatch(r"-?0(\.0*)?", s) and digits == 0 else s.replace("-0.00", "0.00")


def ffps(v):
    if v is None:
        return "—"
    return fnum(v, 0 if v >= 100 else 1 if v >= 10 else 2)


def fcsv(v, digits=2):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    if isinstance(v, int):
        return str(v)
    return "{:.{}f}".format(v, digits)


def fpct(x, digits=1):
    return "—" if x is None else "{:.{}f}%".format(100 * x, digits)


def fx(x):
    return "—" if x is None else "{:.2f}×".format(x)


def noise_note(recs):
    """The measured noise every comparison of fps should be read against (STYLE: NVBench)."""
    spreads = sorted(r.spread for r in recs if r.spread is not None)
    if not spreads:
        return "Noise: not recorded (a single run per benchmark)."
    return "Noise: max/min − 1 of a benchmark's {} repetitions: median {}, worst {}; differences below it are " \
           "not differences.".format("/".join(str(n) for n in sorted({r.reps for r in recs if r.spread is not None})),
                                     fpct(statistics.median(spreads)), fpct(spreads[-1]))


def geomean(xs):
    xs = [x for x in xs if x and x > 0]
    return math.exp(math.fsum(math.log(x) for x in xs) / len(xs)) if xs else None


def reg_label(c):
    return "none" if c == 0 else str(c)


def reg_order(c):
    """32, 40, ..., 128, then none (the issue's order)."""
    return (1, 0) if c == 0 else (0, c)
