#!/usr/bin/env bash
# Peer comparison: shearbox vs LIGGGHTS 3.8 on the reference dense packing
# (~19 300 spheres, d ~ U[1.2, 2.15] mm, 60x60 mm box, static top plate,
# dt = 2e-7 s, mu = 0.3, mu_r = 0.25).  See bench/README.md.
#
# usage: bench/compare_liggghts.sh [--shearbox PATH] [--work DIR] [--steps N]
#            [--prep-ranks N] [--no-shearbox] [--report-only]
#
# Runs, one after the other (same machine state as far as possible):
#   shearbox bench --threads 1 --json --steps N
#   LIGGGHTS bench.in on 1 rank
#   shearbox bench --threads 2 --json --steps N
#   LIGGGHTS bench.in on 2 ranks (mpirun)
# and prints/writes (WORK/comparison.json) particle-steps/s, ratios and
# contacts per particle.  The LIGGGHTS packing (gen_data.py + prep.in) is made
# once and cached in WORK (skipped when WORK/ref_prep.restart exists).
set -euo pipefail

SCRIPT_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$SCRIPT_DIR/.." && pwd)
# The peer inputs live in the repository (bench/liggghts/); SHEARBOX_PEERS_DIR overrides.
PEERS=${SHEARBOX_PEERS_DIR:-$SCRIPT_DIR/liggghts}

SHEARBOX=""
WORK="$REPO/build/bench-liggghts"
NB=20000
NRELAX=3000
PREP_RANKS=2
RUN_SHEARBOX=1
REPORT_ONLY=0

usage() {
    sed -n '6,7p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
    cat <<'EOF'

  --shearbox PATH  shearbox binary (default: first of build/shearbox,
                   build/app/shearbox, build/bin/shearbox, `shearbox` on PATH)
  --work DIR       scratch dir (default: <repo>/build/bench-liggghts); the
                   prepared packing is cached there (ref_prep.restart)
  --steps N        timed steps: LIGGGHTS `nb` and shearbox `--steps` (default 20000)
  --prep-ranks N   MPI ranks for the one-off LIGGGHTS preparation (default 2)
  --no-shearbox    LIGGGHTS part only (prep + 1- and 2-rank bench)
  --report-only    run nothing: re-parse the logs/JSON already in WORK and
                   rewrite the table and WORK/comparison.json
EOF
}

# measured NAME CWD STDOUT STDERR CMD... : run CMD, write WORK/NAME.run.json with wall time, the
# command's own CPU time (incl. MPI ranks) and the CPU time used by everything else on the machine
# meanwhile ("foreign_cores": average number of cores busy with other work = noise indicator).
RUNWRAP='
import json, os, subprocess, sys, time
stats, cwd, out, err = sys.argv[1:5]; cmd = sys.argv[5:]
def busy():
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:9]]
    return (sum(v) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")   # all but idle, iowait
b0, t0 = busy(), time.monotonic()
with open(out, "wb") as fo, open(err, "wb") if err != out else open(os.devnull) as fe:
    p = subprocess.Popen(cmd, cwd=cwd, stdout=fo, stderr=fe if err != out else subprocess.STDOUT)
    _, status, ru = os.wait4(p.pid, 0)
t1, b1 = time.monotonic(), busy()
rc = os.waitstatus_to_exitcode(status); p.returncode = rc
wall, own = t1 - t0, ru.ru_utime + ru.ru_stime
rec = {"cmd": cmd, "rc": rc, "wall_s": round(wall, 3), "cpu_s": round(own, 3),
       "machine_busy_cpu_s": round(b1 - b0, 3),
       "foreign_cores": round(max(0.0, (b1 - b0) - own) / wall, 3) if wall > 0 else None,
       "loadavg_before": open("/proc/loadavg").read().split()[:3]}
with open(stats, "w") as f:
    json.dump(rec, f)
sys.exit(rc if 0 <= rc < 256 else 1)
'
measured() {
    local name=$1; shift
    "$PY" -c "$RUNWRAP" "$WORK/$name.run.json" "$@"
}
wall_of() { "$PY" -c 'import json,sys; r=json.load(open(sys.argv[1])); print("%.1f s, other load %.2f cores" % (r["wall_s"], r["foreign_cores"] or 0))' "$WORK/$1.run.json"; }

die() { echo "compare_liggghts: error: $*" >&2; exit 1; }
log() { echo "[compare_liggghts $(date +%H:%M:%S)] $*" >&2; }

while [[ $# -gt 0 ]]; do
    case "$1" in
        --shearbox) [[ $# -ge 2 ]] || die "--shearbox needs a path"; SHEARBOX=$2; shift 2 ;;
        --shearbox=*) SHEARBOX=${1#*=}; shift ;;
        --work) [[ $# -ge 2 ]] || die "--work needs a directory"; WORK=$2; shift 2 ;;
        --work=*) WORK=${1#*=}; shift ;;
        --steps) [[ $# -ge 2 ]] || die "--steps needs a number"; NB=$2; shift 2 ;;
        --steps=*) NB=${1#*=}; shift ;;
        --prep-ranks) [[ $# -ge 2 ]] || die "--prep-ranks needs a number"; PREP_RANKS=$2; shift 2 ;;
        --prep-ranks=*) PREP_RANKS=${1#*=}; shift ;;
        --no-shearbox) RUN_SHEARBOX=0; shift ;;
        --report-only) REPORT_ONLY=1; shift ;;
        -h|--help) usage; exit 0 ;;
        *) usage >&2; die "unknown argument: $1" ;;
    esac
done

[[ "$NB" =~ ^[1-9][0-9]*$ ]] || die "--steps must be a positive integer (got '$NB')"
[[ "$PREP_RANKS" =~ ^[1-9][0-9]*$ ]] || die "--prep-ranks must be a positive integer (got '$PREP_RANKS')"

# ---------------------------------------------------------------- tools
if [[ -x /usr/bin/python3 ]]; then PY=/usr/bin/python3; else PY=$(command -v python3) || die "python3 not found"; fi
command -v liggghts >/dev/null || die "liggghts not found on PATH (Debian: apt-get install liggghts)"
command -v mpirun >/dev/null || die "mpirun not found on PATH (Debian: apt-get install openmpi-bin)"
MPIRUN=(mpirun --allow-run-as-root --oversubscribe)

if [[ $REPORT_ONLY -eq 1 ]]; then
    [[ -d "$WORK" ]] || die "--report-only: work dir $WORK does not exist"
    [[ -f "$WORK/shearbox_t1.json" ]] || RUN_SHEARBOX=0
elif [[ $RUN_SHEARBOX -eq 1 ]]; then
    if [[ -z "$SHEARBOX" ]]; then
        for c in "$REPO/build/shearbox" "$REPO/build/app/shearbox" "$REPO/build/bin/shearbox"; do
            if [[ -x "$c" ]]; then SHEARBOX=$c; break; fi
        done
        if [[ -z "$SHEARBOX" ]]; then SHEARBOX=$(command -v shearbox || true); fi
        [[ -n "$SHEARBOX" ]] || die "no shearbox binary found (looked for build/shearbox, build/app/shearbox, build/bin/shearbox and \`shearbox\` on PATH); build it first or pass --shearbox PATH (or --no-shearbox for the LIGGGHTS part only)"
    fi
    [[ -e "$SHEARBOX" ]] || die "shearbox binary '$SHEARBOX' does not exist; build it first or pass --shearbox PATH"
    [[ -f "$SHEARBOX" && -x "$SHEARBOX" ]] || die "shearbox binary '$SHEARBOX' is not an executable file"
    SHEARBOX=$(cd "$(dirname "$SHEARBOX")" && pwd)/$(basename "$SHEARBOX")
fi

for f in gen_data.py prep.in bench.in common_model.in plate0.stl; do
    [[ -f "$PEERS/$f" ]] || die "peer input $PEERS/$f missing"
done

if [[ $REPORT_ONLY -eq 0 ]]; then
    # ---------------------------------------------------------------- work dir
    mkdir -p "$WORK"
    WORK=$(cd "$WORK" && pwd)
    # keep the scratch dir out of git even where build/ is not ignored
    [[ -e "$WORK/.gitignore" ]] || echo '*' > "$WORK/.gitignore"
    # copy (not link) the peer inputs; install -m gives writable copies of the read-only originals
    install -m 0644 "$PEERS/gen_data.py" "$PEERS/prep.in" "$PEERS/bench.in" \
        "$PEERS/common_model.in" "$PEERS/plate0.stl" "$WORK/"
    if [[ -f "$PEERS/mkstl.py" ]]; then install -m 0644 "$PEERS/mkstl.py" "$WORK/"; fi

    # run_liggghts NAME NP ARGS...  -> runs in WORK, NAME.log / NAME.screen, records wall time
    run_liggghts() {
        local name=$1 np=$2; shift 2
        local -a cmd
        if [[ $np -gt 1 ]]; then cmd=("${MPIRUN[@]}" -np "$np" liggghts); else cmd=(liggghts); fi
        cmd+=("$@" -log "$name.log" -screen "$name.screen")
        log "LIGGGHTS $name on $np rank(s): ${cmd[*]}"
        local rc=0
        measured "$name" "$WORK" "$WORK/$name.stdout" "$WORK/$name.stdout" "${cmd[@]}" || rc=$?
        if [[ $rc -ne 0 ]] || grep -q '^ERROR' "$WORK/$name.log" 2>/dev/null; then
            echo "---- tail of $WORK/$name.screen / .stdout:" >&2
            tail -n 20 "$WORK/$name.screen" "$WORK/$name.stdout" >&2 2>/dev/null || true
            die "LIGGGHTS $name failed (rc=$rc); see $WORK/$name.log"
        fi
        log "LIGGGHTS $name done: $(wall_of "$name")"
    }

    # ---------------------------------------------------------------- prep (cached)
    if [[ -f "$WORK/ref_prep.restart" ]]; then
        log "using cached packing $WORK/ref_prep.restart (delete it to redo gen_data + prep)"
    else
        if [[ ! -f "$WORK/ref.data" ]]; then
            # prep.in stages 1-2 run at dt = 2e-6 s with the mass scaled x100 ("density x100 in the
            # data file"); gen_data.py's default density is the real 2600, which is unstable at that
            # dt (2e-6 s > 2*sqrt(m_eff/kn) ~ 1.6e-6 s for the smallest pair), so write 2600*100.
            # Stage 3 of prep.in resets the real density 2600 and dt = 2e-7 s.
            log "generating the RSA cloud (gen_data.py)"
            measured gen_data "$WORK" "$WORK/gen_data.out" "$WORK/gen_data.out" \
                "$PY" gen_data.py --density 260000 --out ref.data.tmp --csv ref.csv || { cat "$WORK/gen_data.out" >&2; die "gen_data.py failed (it needs numpy: /usr/bin/python3 + python3-numpy)"; }
            mv "$WORK/ref.data.tmp" "$WORK/ref.data"
            log "$(cat "$WORK/gen_data.out") ($(wall_of gen_data))"
        fi
        log "preparing the packing (prep.in, 82 000 steps; several minutes)"
        run_liggghts prep "$PREP_RANKS" -in prep.in -var data ref.data -var tag ref -var gn 1.08e5 -var sig 1e5 \
            -var mu 0.05 -var mur 0.02 -var n1 32000 -var n2 40000 -var n3 10000 -var G 2.5e-4 -var vmax 0.2
        [[ -f "$WORK/ref_prep.restart" ]] || die "prep finished but wrote no ref_prep.restart; see $WORK/prep.log"
    fi

    # ---------------------------------------------------------------- timed runs
    LOAD_BEFORE=$(cut -d' ' -f1-3 /proc/loadavg)
    BENCH_ARGS=(-in bench.in -var tag ref -var gn 4.64e5 -var skin 0.0002 -var nrelax "$NRELAX" -var nb "$NB")

    run_shearbox() {
        local t=$1 out="$WORK/shearbox_t$1"
        log "shearbox bench --threads $t --json --steps $NB"
        local rc=0
        measured "shearbox_t$t" "$PWD" "$out.json" "$out.stderr" \
            "$SHEARBOX" bench --threads "$t" --json --steps "$NB" || rc=$?
        if [[ $rc -ne 0 ]]; then
            tail -n 20 "$out.stderr" >&2 || true
            die "shearbox bench --threads $t failed (rc=$rc); see $out.stderr"
        fi
        # fail now rather than after the LIGGGHTS runs if stdout holds no usable JSON object
        "$PY" - "$out.json" <<'CHECKEOF' || die "shearbox bench --threads $t printed no JSON object with particle_steps_per_second on stdout; see $out.json"
import json, sys
text = open(sys.argv[1], errors="replace").read()
dec, i, ok = json.JSONDecoder(), text.find("{"), False
while i != -1 and not ok:
    try:
        o, end = dec.raw_decode(text, i)
        ok = isinstance(o, dict) and any(isinstance(x, dict) and "particle_steps_per_second" in x
                                         for x in (o, o.get("static")))
        i = text.find("{", end)
    except ValueError:
        i = text.find("{", i + 1)
sys.exit(0 if ok else 1)
CHECKEOF
        log "shearbox --threads $t done: $(wall_of "shearbox_t$t")"
    }

    rm -f "$WORK"/shearbox_t{1,2}.{json,stderr,run.json} "$WORK"/bench{1,2}.{log,screen,stdout,run.json} "$WORK/comparison.json"
    if [[ $RUN_SHEARBOX -eq 1 ]]; then run_shearbox 1; fi
    run_liggghts bench1 1 "${BENCH_ARGS[@]}"
    if [[ $RUN_SHEARBOX -eq 1 ]]; then run_shearbox 2; fi
    run_liggghts bench2 2 "${BENCH_ARGS[@]}"
    LOAD_AFTER=$(cut -d' ' -f1-3 /proc/loadavg)
    echo "$LOAD_BEFORE" > "$WORK/load_before.txt"
    echo "$LOAD_AFTER" > "$WORK/load_after.txt"
else
    WORK=$(cd "$WORK" && pwd)
fi

# ---------------------------------------------------------------- parse + report
WORK="$WORK" NB="$NB" NRELAX="$NRELAX" RUN_SHEARBOX="$RUN_SHEARBOX" SHEARBOX="$SHEARBOX" \
REPORT_ONLY="$REPORT_ONLY" \
"$PY" - <<'PYEOF'
import json, os, re, socket, sys, time

work = os.environ["WORK"]
nb = int(os.environ["NB"])
nrelax = int(os.environ["NRELAX"])
run_sb = os.environ["RUN_SHEARBOX"] == "1"
report_only = os.environ["REPORT_ONLY"] == "1"
def readtxt(name):
    try:
        return open(os.path.join(work, name)).read().strip()
    except OSError:
        return None
load_before, load_after = readtxt("load_before.txt"), readtxt("load_after.txt")
steps_info = {}          # per step: wall time, own CPU, CPU used by other processes meanwhile
for fn in sorted(os.listdir(work)):
    if fn.endswith(".run.json"):
        try:
            steps_info[fn[:-len(".run.json")]] = json.load(open(os.path.join(work, fn)))
        except ValueError:
            pass

LOOP = re.compile(r"Loop time of\s+(\S+)\s+on\s+(\d+)\s+procs\s+for\s+(\d+)\s+steps\s+with\s+(\d+)\s+atoms")

def num(s):
    try:
        return float(s)
    except ValueError:
        return None

def thermo_blocks(lines):
    """[(header tokens, [rows of floats]), ...] one per run, in order."""
    blocks, cur = [], None
    for ln in lines:
        tok = ln.split()
        if tok and tok[0] == "Step":
            # LIGGGHTS prints v_Z / c_zmax as "Z" / "zmax"
            cur = ([re.sub(r"^[cvf]_", "", t) for t in tok], [])
            blocks.append(cur)
        elif LOOP.search(ln):
            cur = None
        elif cur is not None and len(tok) == len(cur[0]) and all(num(t) is not None for t in tok):
            cur[1].append([float(t) for t in tok])
    return blocks

def parse_liggghts(name):
    path = os.path.join(work, name + ".log")
    if not os.path.exists(path):
        sys.exit("compare_liggghts: %s missing (LIGGGHTS run not done?)" % path)
    lines = open(path, errors="replace").read().splitlines()
    loops = [m for m in (LOOP.search(l) for l in lines) if m]
    # bench.in does: run 0, run ${nrelax}, run ${nb} (timed), run 0  -> timed = second-to-last
    if len(loops) < 4:
        sys.exit("compare_liggghts: %s: expected 4 'Loop time' lines (run 0 / relax / timed / run 0), found %d"
                 % (path, len(loops)))
    m = loops[-2]
    loop_s, procs, steps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
    if steps != nb and not report_only:
        sys.exit("compare_liggghts: %s: timed run has %d steps, expected nb=%d" % (path, steps, nb))
    blocks = thermo_blocks(lines)
    z = fz = None
    for hdr, rows in reversed(blocks):
        if "Z" in hdr and rows:
            z = rows[-1][hdr.index("Z")]
            if "Fz" in hdr:
                fz = rows[-1][hdr.index("Fz")]
            break
    # mean top-plate force over the timed run (thermo rows after the first); ~360 N = 100 kPa
    fz_timed = None
    if len(blocks) == len(loops) and "Fz" in blocks[-2][0] and len(blocks[-2][1]) > 1:
        col = blocks[-2][0].index("Fz")
        vals = [r[col] for r in blocks[-2][1][1:]]
        fz_timed = sum(vals) / len(vals)
    # task-time breakdown of the timed run (lines "Pair  | ..." or "Pair  time (%) = ...")
    breakdown = {}
    idx = [i for i, l in enumerate(lines) if LOOP.search(l)][-2]
    for l in lines[idx + 1: idx + 40]:
        mm = re.match(r"^(Pair|Neigh|Comm|Outpt|Output|Modify|Other)\s+(?:time \(%\) = \s*(\S+)\s+\((\S+)\)|\|.*\|\s*(\S+)\s*$)", l)
        if mm:
            if mm.group(2) is not None:
                breakdown[mm.group(1)] = {"s": num(mm.group(2)), "pct": num(mm.group(3))}
            else:
                breakdown[mm.group(1)] = {"pct": num(mm.group(4))}
        if LOOP.search(l):
            break
    return {
        "log": path, "ranks": procs, "atoms": atoms, "timed_steps": steps, "loop_time_s": loop_s,
        "particle_steps_per_second": atoms * steps / loop_s if loop_s > 0 else None,
        "contacts_per_particle": z, "top_plate_force_N_end": fz, "top_plate_force_N_timed_mean": fz_timed, "breakdown": breakdown or None,
    }

def parse_shearbox(t):
    path = os.path.join(work, "shearbox_t%d.json" % t)
    text = open(path, errors="replace").read()
    obj = None
    try:
        obj = json.loads(text)
    except ValueError:
        # tolerate stray text around the object: take the last decodable top-level {...}
        dec = json.JSONDecoder()
        i = text.find("{")
        while i != -1:
            try:
                cand, end = dec.raw_decode(text, i)
                if isinstance(cand, dict):
                    obj = cand
                i = text.find("{", end)
            except ValueError:
                i = text.find("{", i + 1)
    if not isinstance(obj, dict):
        sys.exit("compare_liggghts: %s: shearbox printed no JSON object on stdout" % path)
    def section(key):
        s = obj.get(key)
        return s if isinstance(s, dict) else None
    static, shear = section("static"), section("shear")
    if static is None:
        static = obj                      # flat object: the static benchmark
    def get(sec, key):
        if sec is not None and key in sec:
            return sec[key]
        return obj.get(key)
    def summary(sec):
        if sec is None:
            return None
        return {"particle_steps_per_second": get(sec, "particle_steps_per_second"),
                "contacts_per_particle": get(sec, "contacts_per_particle"),
                "particles": get(sec, "particles"), "steps": get(sec, "steps"),
                "threads": get(sec, "threads")}
    st = summary(static)
    if not isinstance(st["particle_steps_per_second"], (int, float)):
        sys.exit("compare_liggghts: %s: no numeric particle_steps_per_second" % path)
    return {"json": path, "threads_requested": t, "static": st, "shear": summary(shear), "raw": obj}

def ratio(a, b):
    return a / b if isinstance(a, (int, float)) and isinstance(b, (int, float)) and b else None

runs = []
warnings = []
for t in (1, 2):
    lig = parse_liggghts("bench%d" % t)
    if report_only and t == 1:
        nb = lig["timed_steps"]
    sb = parse_shearbox(t) if run_sb else None
    r = {"threads": t, "liggghts": lig, "shearbox": sb,
         "ratio_static": None, "ratio_shear": None}
    if sb:
        r["ratio_static"] = ratio(sb["static"]["particle_steps_per_second"], lig["particle_steps_per_second"])
        if sb["shear"]:
            r["ratio_shear"] = ratio(sb["shear"]["particle_steps_per_second"], lig["particle_steps_per_second"])
        if sb["static"]["threads"] not in (None, t):
            warnings.append("shearbox --threads %d reported threads=%s" % (t, sb["static"]["threads"]))
        n = sb["static"]["particles"]
        if isinstance(n, (int, float)) and abs(n - lig["atoms"]) > 0.05 * lig["atoms"]:
            warnings.append("threads=%d: shearbox has %d particles, LIGGGHTS %d: not the same problem size"
                            % (t, n, lig["atoms"]))
        s = sb["static"]["steps"]
        if isinstance(s, (int, float)) and s != nb:
            warnings.append("threads=%d: shearbox timed %s steps, LIGGGHTS %d" % (t, s, nb))
    runs.append(r)

def f(x, fmt="%.3g"):
    return "-" if x is None else (fmt % x)

has_shear = any(r["shearbox"] and r["shearbox"]["shear"] for r in runs)
hdr = ["threads", "shearbox static", "shearbox shear", "LIGGGHTS", "ratio static", "ratio shear",
       "Z shearbox", "Z LIGGGHTS"]
if not has_shear:
    hdr = [h for h in hdr if h not in ("shearbox shear", "ratio shear")]
rows = []
for r in runs:
    sb, lig = r["shearbox"], r["liggghts"]
    row = {"threads": str(r["threads"]),
           "shearbox static": f(sb and sb["static"]["particle_steps_per_second"]),
           "shearbox shear": f(sb and sb["shear"] and sb["shear"]["particle_steps_per_second"]),
           "LIGGGHTS": f(lig["particle_steps_per_second"]),
           "ratio static": f(r["ratio_static"], "%.2f"),
           "ratio shear": f(r["ratio_shear"], "%.2f"),
           "Z shearbox": f(sb and sb["static"]["contacts_per_particle"], "%.2f"),
           "Z LIGGGHTS": f(lig["contacts_per_particle"], "%.2f")}
    rows.append([row[h] for h in hdr])
w = [max(len(h), *(len(rw[i]) for rw in rows)) for i, h in enumerate(hdr)]
print()
print("particle-steps/s (particles x timed steps / timed-loop wall time); ratio = shearbox / LIGGGHTS")
print("  ".join(h.rjust(w[i]) for i, h in enumerate(hdr)))
print("  ".join("-" * w[i] for i in range(len(hdr))))
for rw in rows:
    print("  ".join(c.rjust(w[i]) for i, c in enumerate(rw)))
l1, l2 = runs[0]["liggghts"], runs[1]["liggghts"]
print("LIGGGHTS: %d atoms, %d timed steps; loop time %.1f s (1 rank), %.1f s (2 ranks); 2-rank speedup %.2f"
      % (l1["atoms"], nb, l1["loop_time_s"], l2["loop_time_s"], l1["loop_time_s"] / l2["loop_time_s"]))
if run_sb:
    s1, s2 = runs[0]["shearbox"]["static"], runs[1]["shearbox"]["static"]
    print("shearbox: %s particles, %s steps; 2-thread speedup (static) %s"
          % (s1["particles"], s1["steps"],
             f(ratio(s2["particle_steps_per_second"], s1["particle_steps_per_second"]), "%.2f")))
print("load average before/after: %s / %s (%d cores; compare only within one run)"
      % (load_before, load_after, os.cpu_count()))
names = [n for n in ("shearbox_t1", "bench1", "shearbox_t2", "bench2") if n in steps_info]
if names:
    print("other processes' CPU use during each run (cores, from /proc/stat): "
          + ", ".join("%s %.2f" % (n.replace("bench", "liggghts_np"), steps_info[n].get("foreign_cores") or 0)
                      for n in names))
    for n in names:
        fc = steps_info[n].get("foreign_cores") or 0
        if fc > 0.25:
            warnings.append("%s ran while other processes used %.2f cores: its throughput is perturbed" % (n, fc))
for wmsg in warnings:
    print("WARNING: " + wmsg)

out = {
    "generated": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "host": socket.gethostname(),
    "cpus": os.cpu_count(), "load_before": load_before, "load_after": load_after,
    "timed_steps": nb, "relax_steps": nrelax, "shearbox_binary": os.environ.get("SHEARBOX") or None,
    "steps": steps_info, "runs": runs, "warnings": warnings,
}
path = os.path.join(work, "comparison.json")
with open(path, "w") as fh:
    json.dump(out, fh, indent=2)
print("written: " + path)
PYEOF
