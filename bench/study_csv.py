"""What the bench scripts need of a study's index (DIR/study.csv, written by shearbox study): its
rows, every case complete."""
import csv


def read_complete_cases(study_dir):
    """The rows of DIR/study.csv as dicts. ValueError names the cases that are not complete (a
    comparison of a half-run study would be a silent wrong answer) or a file that is not an index;
    OSError if it cannot be read."""
    path = f"{study_dir}/study.csv"
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "status" not in rows[0] or "name" not in rows[0]:
        raise ValueError(f"{path} is not a shearbox study index")
    incomplete = [f"{r['name']} ({r['status']})" for r in rows if r["status"] != "complete"]
    if incomplete:
        raise ValueError(f"{path}: cases not complete: " + ", ".join(incomplete))
    return rows
