"""The occupancy tables: chapter 3.2.2 and 5.4.1 reproduced on CC 1.3, and our kernels' model against the
runtime's figure."""

import occupancy as occ  # analysis/occupancy.py: __init__.py puts analysis/ on sys.path

from .config import NEEDS
from .fmt import fcsv, fpct, reg_label, reg_order
from .table import Table


def table_occupancy_cc13(values):
    title = "Occupancy on compute capability 1.3: chapter 3.2.2 and 5.4.1 reproduced"
    note = ("From analysis/occupancy.py (the CUDA Occupancy Calculator's rules, both CC 1.3 register rules; see "
            "analysis/README.md); no measurement involved. The CSV holds the 3.2.2 rows.")
    md = "# {}\n\n{}\n\n{}\n".format(title, note, occ.thesis_report(values=values).replace("## ", "### ").rstrip("\n"))
    return Table("occupancy_cc13", title, md_text=md, csv_text=occ.thesis_csv(values=values))


def sm90_rows(data):
    seen = {}
    for r in data.records:
        if r.get("registers") is None or r["threads"] is None:
            continue
        regs = int(r.get("registers"))
        smem = int(r.get("static_smem_bytes", 0) or 0) + int(r.get("dynamic_smem_bytes", 0) or 0)
        key = (r["renderer"], r["block"] or "", r["threads"], r["reg_cap"], r["placement"] or "", r["precache"], regs,
               int(r.get("local_bytes", 0) or 0), smem, r.get("occupancy"))
        seen.setdefault(key, r)
    cc = {str(c.get("gpu_cc")) for c in data.files.values()}
    dev = "sm_90" if cc <= {"9.0", "None"} else (occ.device_for_cc(sorted(cc)[0]) or "sm_90")
    rows = []
    for key in sorted(seen, key=lambda k: (data.renderers.index(k[0]), k[2], k[1], reg_order(k[3]), k[4], k[5],
                                           k[6], k[7], k[8], k[9] or 0)):
        rend, block, thr, cap, place, pre, regs, local, smem, rt = key
        o = occ.occupancy(dev, thr, regs, smem)
        rows.append({"renderer": rend, "block": block, "threads": thr, "reg_cap": cap, "placement": place,
                     "precache": pre, "registers": regs, "local_bytes": local, "shared_bytes": smem,
                     "model_blocks": o.active_blocks, "limiters": "+".join(o.limiters),
                     "model": o.occupancy, "runtime": rt, "src": seen[key]})
    return dev, rows


def table_occupancy_sm90(data):
    dev, rows = sm90_rows(data)
    md, crows = [], []
    for r in rows:
        agree = "—" if r["runtime"] is None else ("yes" if abs(r["runtime"] - r["model"]) < 1e-9 else "NO")
        md.append([r["renderer"], r["block"] or "—", r["threads"], reg_label(r["reg_cap"]), r["placement"] or "—",
                   r["precache"], r["registers"], r["local_bytes"], r["shared_bytes"], r["model_blocks"], r["limiters"],
                   fpct(r["model"]), fpct(r["runtime"]), agree])
        crows.append([r["renderer"], r["block"], r["threads"], r["reg_cap"], r["placement"], r["precache"],
                      r["registers"], r["local_bytes"], r["shared_bytes"], r["model_blocks"], r["limiters"],
                      fcsv(r["model"], 5), fcsv(r["runtime"], 5), agree])
    notes = ["Theoretical occupancy from analysis/occupancy.py ({}) beside the occupancy the CUDA runtime reported "
             "(`occupancy` counter, cudaOccupancyMaxActiveBlocksPerMultiprocessor), one row per distinct kernel "
             "launch. Local bytes do not limit occupancy; shared bytes are static (+ dynamic where recorded).".format(dev)]
    return Table("occupancy_sm90", "Occupancy of our kernels: model vs runtime", notes,
                 ["renderer", "block", "threads", "reg cap", "placement", "precache", "registers", "local B",
                  "shared B", "model blocks", "limit", "model", "runtime", "agrees"], md,
                 ["renderer", "block", "threads", "reg_cap", "placement", "precache", "registers", "local_bytes",
                  "shared_bytes", "model_blocks", "limiters", "model_occupancy", "runtime_occupancy", "agrees"], crows,
                 NEEDS["sm90"], data.source_lines([r["src"] for r in rows]) if rows else [])
