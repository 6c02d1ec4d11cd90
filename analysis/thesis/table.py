"""One output table: its markdown (title, sources, notes, rows or "not measured yet") and its CSV."""

import csv
import io

from .fmt import noise_note


class Table:
    def __init__(self, stem, title, notes=(), columns=(), rows=(), csv_columns=None, csv_rows=(), needs=None,
                 sources=(), extra_md="", md_text=None, csv_text=None):
        self.stem, self.title, self.notes = stem, title, list(notes)
        self.md_text, self.csv_text = md_text, csv_text  # whole files, for tables made elsewhere
        self.searched = ""
        self.columns, self.rows = list(columns), [list(r) for r in rows]
        self.csv_columns = list(csv_columns) if csv_columns is not None else list(columns)
        self.csv_rows = [list(r) for r in csv_rows]
        self.needs, self.sources, self.extra_md = needs, list(sources), extra_md

    @property
    def measured(self):
        return bool(self.rows) or self.md_text is not None

    def markdown(self):
        if self.md_text is not None:
            return self.md_text
        out = ["# " + self.title, ""]
        for s in self.sources:
            out += [s, ""]
        if not self.rows and self.searched:
            out += [self.searched, ""]
        for n in self.notes:
            out.append(n)
            out.append("")
        if not self.rows:
            out.append("not measured yet (needs: {})".format(self.needs or "bench results"))
            out.append("")
        else:
            out.append("| " + " | ".join(self.columns) + " |")
            out.append("|" + "---|" * len(self.columns))
            for r in self.rows:
                out.append("| " + " | ".join(str(c) for c in r) + " |")
            out.append("")
        if self.extra_md:
            out.append(self.extra_md.rstrip("\n"))
            out.append("")
        return "\n".join(out).rstrip("\n") + "\n"

    def csv(self):
        if self.csv_text is not None:
            return self.csv_text
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.csv_columns)
        for r in self.csv_rows:
            w.writerow(r)
        return buf.getvalue()


def measured_table(data, used, stem, title, notes, columns, rows, csv_columns, csv_rows, needs, extra_md=""):
    """A table of measured rows: where it has rows, the noise of the records `used` after its notes and their
    source files above them."""
    if rows:
        notes = list(notes) + [noise_note(used)]
    return Table(stem, title, notes, columns, rows, csv_columns, csv_rows, needs,
                 data.source_lines(used) if rows else [], extra_md)
