#!/usr/bin/env bash
# Mutation check of the test suite: does the suite catch small, realistic bugs in the physics,
# the RK4, the events and the statistics? The list below holds mutations (a file, an exact
# string in it, its replacement and what the change breaks); each is put into a scratch clone
# of the current commit on its own, the clone rebuilt and the suite run, and the table says
# which tests caught it, or that none did (a "missed" mutation: a gap in the suite).
#
#   scripts/mutate.sh --list                 the mutations: id, file, reason
#   scripts/mutate.sh --check                every pattern occurs exactly once in its file of
#                                            this tree (run it after editing a listed line; the
#                                            python test test_mutate.py runs it too)
#   scripts/mutate.sh [--only ID[,ID...]] [--jobs N] [--build-dir DIR] [--keep] [--report FILE]
#                                            the run: table to stdout (and FILE), exit 0 if
#                                            every mutation was caught, 1 if any was missed,
#                                            2 on a usage error or a baseline that fails
#   scripts/mutate.sh --mutations FILE ...   another list (same format; the tests use it)
#   scripts/mutate.sh --root DIR ...         another repository (default: this script's)
#
# The run clones the repository's HEAD commit (git clone into a mktemp directory): uncommitted
# changes and untracked files are NOT in the clone (a note says so); commit first. It configures
# the clone once (cmake -G Ninja, Release), builds it and runs the suite once as a baseline (a
# baseline that fails stops the run, exit 2), then for each mutation: applies it (a literal
# replacement, python3, no regex), builds incrementally, runs
#   ctest --test-dir BUILD -jN -LE slurm --timeout 600 --output-on-failure
# and records "caught" with the failing tests (ctest's "The following tests FAILED:" list),
# "caught (compile)" when the build fails (flagged: a mutation that does not compile tests
# nothing; replace it by one that compiles) or "missed"; then reverts the file (git checkout).
# During a mutation's tests REINIT_MUTATION=ID is set (tests/python/test_mutate.py then skips
# its --check of the tree, which is mutated on purpose).
#
# Cost: a full build (about 5 min on 2 cores), then per mutation an incremental build plus the
# suite, about 3-4 min on 2 cores: the whole list takes about 3 hours. Not in CI; run it by hand
# on an otherwise idle machine and put the table into docs/testing.md ("Mutation check") with
# its date and commit.
#
# Commands (each a bash command run in the clone, with MUTATE_SOURCE_DIR (the clone),
# MUTATE_BUILD_DIR and MUTATE_JOBS set), overridable for testing the mechanics without a build:
#   MUTATE_CONFIGURE  default: cmake -S "$MUTATE_SOURCE_DIR" -B "$MUTATE_BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
#   MUTATE_BUILD      default: cmake --build "$MUTATE_BUILD_DIR" -j"$MUTATE_JOBS"
#   MUTATE_TEST       default: ctest --test-dir "$MUTATE_BUILD_DIR" -j"$MUTATE_JOBS" -LE slurm --timeout 600 --output-on-failure
#
# List format: records separated by blank lines, one field a line, "key: value" (the value is
# the rest of the line, taken literally; lines starting with # are comments):
#   id: NAME            unique, [A-Za-z0-9._-]
#   file: PATH          relative to the repository root
#   pattern: TEXT       occurs exactly once in the file (--check); no leading/trailing blanks
#   replace: TEXT       the replacement (differs from the pattern)
#   reason: TEXT        what it breaks, in the model's or the statistics' terms
#   expect: equivalent  (optional) an equivalent mutant: no test can catch it; reported as
#                       such and not counted as missed (the reason says why it is equivalent)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  cat <<'EOF'
usage: scripts/mutate.sh --list | --check | [--only ID[,ID...]] [--jobs N] [--build-dir DIR]
                         [--keep] [--report FILE]          [--mutations FILE] [--root DIR]

  --list             print the mutations (id, file, reason)
  --check            check that every pattern occurs exactly once in its file and differs from
                     its replacement; exit 1 naming any that do not
  --only IDS         run only these mutations (comma-separated ids)
  --jobs N           parallel jobs of the build and of ctest (default 2)
  --build-dir DIR    the clone's build directory (default: build/ in the clone); must be
                     absent or empty, removed afterwards unless --keep
  --keep             keep the scratch clone, its build and the logs (the path is printed)
  --report FILE      also write the table to FILE
  --mutations FILE   the list to use (default: the one in this script)
  --root DIR         the repository (default: the one holding this script)
  -h, --help         this text

Exit: 0 every mutation caught (or --list/--check fine), 1 a mutation missed (--check: a
pattern that does not occur exactly once), 2 a usage error or a failing baseline.
EOF
}

die() {
  echo "mutate.sh: $*" >&2
  exit 2
}

# ---- the helper: list parsing, literal counting and replacing, ctest's failure list ---------
# (python3: exact string operations, no shell quoting or regex in the way)
read -r -d '' PY <<'EOF' || true
import os, re, sys

def fail(msg, code=2):
    sys.stderr.write("mutate.sh: " + msg + "\n")
    sys.exit(code)

def parse(path):
    keys = ("id", "file", "pattern", "replace", "reason", "expect")
    recs, cur, start = [], {}, 0
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    def close(lineno):
        if not cur:
            return
        for k in keys[:5]:
            if k not in cur:
                fail("%s:%d: the record %s has no '%s:' line" % (path, start, cur.get("id", "?"), k))
        cur.setdefault("expect", "")
        recs.append(dict(cur))
        cur.clear()
    for n, line in enumerate(lines, 1):
        if line.strip() == "":
            close(n)
            continue
        if line.startswith("#"):
            continue
        m = re.match(r"([a-z]+): (.*)$", line)
        if not m or m.group(1) not in keys:
            fail("%s:%d: expected 'KEY: VALUE' with KEY one of %s, got %r" % (path, n, ", ".join(keys), line))
        k, v = m.group(1), m.group(2)
        if not cur:
            start = n
        if k in cur:
            fail("%s:%d: '%s:' given twice in one record" % (path, n, k))
        if k in ("pattern", "replace", "file", "id") and v != v.strip():
            fail("%s:%d: %s has leading or trailing blanks" % (path, n, k))
        if k == "id" and not re.match(r"[A-Za-z0-9._-]+$", v):
            fail("%s:%d: id %r: use letters, digits, '.', '_', '-'" % (path, n, v))
        if k == "file" and (v.startswith("/") or ".." in v.split("/")):
            fail("%s:%d: file %r must be relative to the repository root" % (path, n, v))
        if k == "expect" and v != "equivalent":
            fail("%s:%d: expect: only 'equivalent' is known, got %r" % (path, n, v))
        if k in ("pattern", "reason") and v == "":
            fail("%s:%d: empty %s" % (path, n, k))
        cur[k] = v
    close(len(lines))
    seen = set()
    for r in recs:
        if r["id"] in seen:
            fail("%s: mutation id %s given twice" % (path, r["id"]))
        seen.add(r["id"])
    if not recs:
        fail("%s: no mutations" % path)
    out = sys.stdout.buffer
    for r in recs:
        for k in keys:
            if "\0" in r[k]:
                fail("%s: NUL in %s" % (path, r["id"]))
            out.write(r[k].encode("utf-8") + b"\0")

def occurrences(text, pattern):
    n, i = 0, text.find(pattern)
    while i >= 0:
        n += 1
        i = text.find(pattern, i + 1)  # overlapping ones count too
    return n

def read(root, rel):
    with open(os.path.join(root, rel), encoding="utf-8", newline="") as f:
        return f.read()

def check(root, records, *indices):
    # the selected records (indices into the list) that do not apply to the tree: one line each
    fields = open(records, "rb").read().decode("utf-8").split("\0")[:-1]
    bad = 0
    for k in indices:
        rid, rel, pattern, replacement = fields[6 * int(k):6 * int(k) + 4]
        if pattern == replacement:
            print("FAIL %s: the replacement is the pattern itself (%s)" % (rid, rel))
            bad = 1
            continue
        try:
            n = occurrences(read(root, rel), pattern)
        except OSError:
            print("FAIL %s: no file %s" % (rid, rel))
            bad = 1
            continue
        if n != 1:
            print("FAIL %s: the pattern occurs %d times in %s (must be exactly once): %s" % (rid, n, rel, pattern))
            bad = 1
    sys.exit(bad)

def apply(root, rel, pattern, replacement):
    text = read(root, rel)
    n = occurrences(text, pattern)
    if n != 1:
        fail("%s: the pattern occurs %d times (must be exactly once)" % (rel, n), 1)
    with open(os.path.join(root, rel), "w", encoding="utf-8", newline="") as f:
        f.write(text.replace(pattern, replacement, 1))

def failed(log):
    # ctest: "The following tests FAILED:" then lines "  12 - name (Failed)", newer ctest with the
    # test's labels after the status ("  12 - name (Failed)    slurm"), up to any other line; the
    # status is the last parenthesis (a name may hold parentheses, labels do not)
    names, inside = [], False
    with open(log, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            if line.strip() == "The following tests FAILED:":
                inside = True
                continue
            if inside:
                m = re.match(r"\s*\d+ - (.*\S)\s+\(([^()]+)\)(\s+[^()]*)?$", line)
                if not m:
                    inside = False
                    continue
                if m.group(1) not in names:
                    names.append(m.group(1))
    for n in names:
        print(n)

cmd, args = sys.argv[1], sys.argv[2:]
{"parse": parse, "check": check, "apply": apply, "failed": failed}[cmd](*args)
EOF

py() { python3 -c "$PY" "$@"; }

# ---- the mutations -----------------------------------------------------------------------
builtin_mutations() {
  cat <<'EOF'
# Physics: the right-hand side of core/physics/physics-inl.h (every width and instruction set)
# and the width-1 helpers of core/physics/dynamics.cpp.
id: phys-coriolis-thigh-l
file: core/physics/physics-inl.h
pattern: q[2] = B34 * s43 * x4d2 + Fg1 * l1 * t.c3
replace: q[2] = Fg1 * l1 * t.c3
reason: drops the velocity-product (Coriolis/centripetal) term B34 sin(x4-x3) xd4^2 of the left thigh's equation: the passive walker no longer conserves energy

id: phys-gravity-shank-l
file: core/physics/physics-inl.h
pattern: - g(m.G4) * t.s4 + Fg1 * l2 * t.c4
replace: + g(m.G4) * t.s4 + Fg1 * l2 * t.c4
reason: flips the sign of gravity on the left shank (G4 sin x4): the shank is pushed up, not pulled down; energy and the gait change

id: phys-ground-damping-x
file: core/physics/physics-inl.h
pattern: nk * (a.x - x0) - bg * a.xd
replace: nk * (a.x - x0) + bg * a.xd
reason: horizontal ground damping of the foot with the wrong sign: negative damping pumps energy into a sliding stance foot

id: phys-foot-damping-dir
file: core/physics/physics-inl.h
pattern: Relu(d, pol, sw::foot_down + leg, hn::Neg(a.yd))
replace: Relu(d, pol, sw::foot_down + leg, a.yd)
reason: the vertical ground damper acts while the foot rises, not while it sinks (max(0, yd) for max(0, -yd)): touchdown is undamped and the foot sticks on lift-off

id: phys-ankle-stance-gate
file: core/physics/physics-inl.h
pattern: g(jp.p6) * fu(5) * Step(d, pol, sw::below, k.zl);
replace: g(jp.p6) * fu(5);
reason: drops the stance gate g(-y) from the left ankle's p6 term of T_r3: that ankle torque acts in swing too, the legs are no longer symmetric

id: phys-hip-limit-damping-r
file: core/physics/physics-inl.h
pattern: (he * eh_r + pv1 * k.sd)
replace: (he * eh_r - pv1 * k.sd)
reason: the right hip limiter's damping with the wrong sign (spread rate enters as -s' for the right leg): the limiter injects energy on the right only

id: phys-posture-rate-r
file: core/physics/physics-inl.h
pattern: (pb1 * er + pb2 * k.krd)
replace: (pb1 * er + pb2 * k.kld)
reason: the right knee's posture controller (eq 2.4) damps with the left knee's rate (a copy-paste slip): T_bsp of the right leg is wrong whenever the knees move differently

id: phys-schur-offdiag
file: core/physics/physics-inl.h
pattern: const V<D> Sxy = hn::Neg(b3x * Wl3y + b4x * Wl4y + b5x * Wr5y + b6x * Wr6y);
replace: const V<D> Sxy = b3x * Wl3y + b4x * Wl4y + b5x * Wr5y + b6x * Wr6y;
reason: the off-diagonal of the hip's Schur complement with the wrong sign: the structured solve no longer solves P a = Q (accelerations disagree with the mass matrix)

id: phys-neuron-recovery
file: core/physics/physics-inl.h
pattern: (u + a - b * v)
replace: (u - a - b * v)
reason: the neurons' recovery equation v' = r (u + a - b v) with -a (FitzHugh-Nagumo type, eq 2.1): the oscillators' fixed point moves, the CPG's rhythm and the gait change

id: phys-feedback-sign
file: core/physics/physics-inl.h
pattern: in[6] = in[6] - E;
replace: in[6] = in[6] + E;
reason: the sensory feedback E into neuron 7 (right hip flexor) with the wrong sign: the legs' entrainment is no longer antiphase

# The production RK4: Rk4 of core/physics/physics-inl.h (rk4_lanes, the walker and the batch
# engine at every width); core/physics/rk4.h is the generic one of the benchmarks and tests.
id: rk4-half-step
file: core/physics/physics-inl.h
pattern: const V<D> h2 = hn::Set(d, 0.5) * dt,
replace: const V<D> h2 = hn::Set(d, 1.0) * dt,
reason: the production RK4 of the lanes evaluates k2 and k3 at t + h instead of t + h/2: a consistent but low-order method, the convergence order drops from 4

id: rk4-k4-stage
file: core/physics/physics-inl.h
pattern: tmp.set(i, x[i] + dt * k3[i]);
replace: tmp.set(i, x[i] + h2 * k3[i]);
reason: the production RK4's last stage k4 taken at t + h/2 instead of t + h: second order at best

id: rk4-generic-stage
file: core/physics/rk4.h
pattern: tmp_ = x + h2 * k2_;
replace: tmp_ = x + h2 * k1_;
reason: the generic Rk4<Vec> (benchmarks, tests) takes k3 from k1 instead of k2: order drops to 2

# core/physics/dynamics.cpp: the mass matrix, the energies and the events' clearance at width 1.
id: dyn-mass-matrix
file: core/physics/dynamics.cpp
pattern: P(1, 4) = P(4, 1) = m.A3 * t.s5;
replace: P(1, 4) = P(4, 1) = m.A3 * t.c5;
reason: the mass matrix's coupling of hip y and the right thigh uses cos x5 for sin x5: kinetic energy and the impulse of a push through the mass matrix are wrong

id: dyn-potential-shank-l
file: core/physics/dynamics.cpp
pattern: m.G3 * std::cos(x[ix::x3]) -
replace: m.G3 * std::cos(x[ix::x3]) +
reason: the left shank's potential energy with the wrong sign: the energy balance the tests check no longer closes

id: dyn-clearance-terrain
file: core/physics/dynamics.cpp
pattern: return a.y - terrain_height(m.params.ground, a.x);
replace: return a.y;
reason: the events' ankle clearance ignores the terrain (height above y = 0): on a slope touchdown is decided against the wrong ground

# Events between steps (core/engine/walker.cpp): touchdown, BSP, posture onset, fall.
id: walker-bsp-time
file: core/engine/walker.cpp
pattern: r.t = (static_cast<double>(n_ - 1) + s) * dt_;
replace: r.t = static_cast<double>(n_) * dt_;
reason: the BSP time is no longer interpolated within the step (the step's end instead of (n - 1 + s) dt): step periods, phases and push onsets after a BSP shift by up to dt

id: walker-anchor-interp
file: core/engine/walker.cpp
pattern: const double s = y0 > 0.0 ? y0 / (y0 - y1) : 0.0;
replace: const double s = y0 > 0.0 ? y1 / (y1 - y0) : 0.0;
reason: the touchdown crossing fraction from the wrong end (1 - s): the anchor, BSP time, hip speed and phi at the BSP are interpolated toward the wrong state

id: walker-t1-interp
file: core/engine/walker.cpp
pattern: const double s = a / (a - b);
replace: const double s = b / (b - a);
reason: the posture neuron's onset t1 and phi_1 interpolated from the wrong end of the step (1 - s): t1 and the phase of the posture onset are off by up to dt

id: walker-bsp-phi
file: core/engine/walker.cpp
pattern: r.phi = (1 - s) * knee_angle(prev_, leg) + s * knee_angle(x_, leg);
replace: r.phi = knee_angle(x_, leg);
reason: the knee angle at a BSP taken at the step's end instead of interpolated at the crossing: the reported phi at BSP has an O(dt) error

id: walker-two-bsp-order
file: core/engine/walker.cpp
pattern: if (ev.n_bsp == 2 && frac[1] < frac[0])
replace: if (ev.n_bsp == 2 && frac[1] > frac[0])
reason: two BSPs in one step recorded in the wrong order of crossing: BSP indices (and the pushes counted from them) swap legs

id: walker-fall-terrain
file: core/engine/walker.cpp
pattern: if (x_[ix::x2] - terrain_height(m_->params.ground, x_[ix::x1]) < f.hip_height) ev.fell = true;
replace: if (x_[ix::x2] < f.hip_height) ev.fell = true;
reason: the fall test measures the hip above y = 0, not above the terrain under it: on a slope falls are detected too late (uphill) or at once (downhill)

# Cell numbering (sweep/config/cell_grid.cpp): mixed radix, the last axis fastest.
id: grid-coords-order
file: sweep/config/cell_grid.cpp
pattern: for (size_t k = shape.size(); k-- > 0;) {
replace: for (size_t k = 0; k < shape.size(); ++k) {
reason: coords() decodes the cell number with the first axis fastest while index() encodes the last axis fastest: cells get the wrong axis values, coords(index(c)) != c

id: grid-index-first-axis
file: sweep/config/cell_grid.cpp
pattern: for (size_t a = 0; a < shape.size(); ++a) k = k * shape[a] + coords[a];
replace: for (size_t a = 1; a < shape.size(); ++a) k = k * shape[a] + coords[a];
reason: index() drops the first axis (off by one): cells that differ only in the first axis share a number, journals and shards collide

# Critical curves (sweep/boundary/critical.cpp): the probe scan and the bisection.
id: crit-bisect-stop
file: sweep/boundary/critical.cpp
pattern: while (hi - lo > 1) {
replace: while (hi - lo > 2) {
reason: the critical bisection stops one step early: survived and fell need not be adjacent lattice values, the critical value is off by up to one tolerance

id: crit-bisect-half
file: sweep/boundary/critical.cpp
pattern: (walks(mid) == lo_walks ? lo : hi) = mid;
replace: (walks(mid) != lo_walks ? lo : hi) = mid;
reason: the bisection keeps the wrong half: the bracket no longer holds the change of outcome, the critical push is wrong

id: crit-scan-end
file: sweep/boundary/critical.cpp
pattern: for (size_t i = 0; i <= parts; ++i) {
replace: for (size_t i = 0; i < parts; ++i) {
reason: the probe scan never tries the interval's end (off by one): a curve that walks up to the stop is misreported and a fall beyond the last probe missed

id: crit-mid-equivalent
file: sweep/boundary/critical.cpp
pattern: const long mid = lo + (hi - lo) / 2;
replace: const long mid = (lo + hi) / 2;
reason: the midpoint written (lo + hi) / 2: the same value for lattice indices in [0, 1e5] (no overflow, both non-negative)
expect: equivalent

# Kaplan-Meier (sweep/random/survival_km.cpp): the estimate, Greenwood, the band, S(t).
id: km-censored-at-risk
file: sweep/random/survival_km.cpp
pattern: at_risk -= p.events + p.censored;
replace: at_risk -= p.events;
reason: censored runs never leave the Kaplan-Meier risk set: the hazard d/n is underestimated and S(t) biased upward

id: km-greenwood
file: sweep/random/survival_km.cpp
pattern: gw += p.events < p.at_risk ? d / (n * (n - d))
replace: gw += p.events < p.at_risk ? d / (n * n)
reason: Greenwood's term d / (n (n - d)) written d / n^2: the variance of S(t) and its band are too small

id: km-band-sd
file: sweep/random/survival_km.cpp
pattern: const double w = kZ * std::sqrt(p.greenwood) / ls;
replace: const double w = kZ * p.greenwood / ls;
reason: the log-log band uses the Greenwood variance where its square root belongs: the 95 % band of S(t) is far too narrow

id: km-survival-at
file: sweep/random/survival_km.cpp
pattern: if (c.t > t) {
replace: if (c.t >= t) {
reason: survival_at reads S just before a drop at t instead of at t (right-continuity lost): the survival curve of the report lags by one step

id: km-events-equivalent
file: sweep/random/survival_km.cpp
pattern: gw += p.events < p.at_risk ?
replace: gw += p.events != p.at_risk ?
reason: events never exceed the number at risk, so < and != agree: the infinite Greenwood term is taken in the same cases
expect: equivalent

# MFPT (sweep/random/mfpt_report.cpp, mfpt.cpp, survival_km.cpp restricted_mean): the
# event flag, the restricted mean, its standard error and CI, the first-passage step.
id: mfpt-event-flag
file: sweep/random/mfpt_report.cpp
pattern: by_steps.push_back({static_cast<double>(r.steps), !r.censored()});
replace: by_steps.push_back({static_cast<double>(r.steps), r.censored()});
reason: the MFPT report's event/censored flag inverted for the step count: walking runs count as falls and falls as censored, the MFPT in steps and the survival curve are wrong

id: mfpt-rmst-first
file: sweep/random/survival_km.cpp
pattern: r.estimate = first + (curve.empty() ? 0.0 : area_after.front());
replace: r.estimate = curve.empty() ? 0.0 : area_after.front();
reason: the restricted mean drops the area under S = 1 before the first observed time: the MFPT estimate is short by the first passage time

id: mfpt-rmst-variance
file: sweep/random/survival_km.cpp
pattern: var += area_after[j] * area_after[j] * d / (n * (n - d));
replace: var += area_after[j] * d / (n * (n - d));
reason: the restricted mean's variance uses the area after t_j unsquared: its standard error and CI are wrong (units of steps^1 under a square root)

id: mfpt-ci-z
file: sweep/random/survival_km.cpp
pattern: r.lo = std::max(0.0, r.estimate - kZ * r.se);
replace: r.lo = std::max(0.0, r.estimate - r.se);
reason: the lower end of the MFPT's 95 % CI at one standard error instead of 1.96: the interval is asymmetric and too narrow

id: mfpt-fall-step
file: sweep/random/mfpt.cpp
pattern: m.steps = r.outcome == Outcome::walking ? r.n_bsps : r.fall_step + 1;
replace: m.steps = r.outcome == Outcome::walking ? r.n_bsps : r.fall_step;
reason: a fall's first-passage step is the BSPs completed, not the step in which it fell (off by one): the MFPT in steps is biased by -1

# Binomial intervals (sweep/sampling/binomial.cpp): Wilson and Clopper-Pearson.
id: wilson-centre
file: sweep/sampling/binomial.cpp
pattern: const double centre = p + z2 / (2 * nn),
replace: const double centre = p + z2 / nn,
reason: the Wilson interval's centre p + z^2/(2n) written p + z^2/n: the interval is shifted toward 1/2 twice too far

id: wilson-half-width
file: sweep/sampling/binomial.cpp
pattern: std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn))
replace: std::sqrt(p * (1 - p) / nn)
reason: drops z^2/(4n^2) from the Wilson half-width: at k = 0 or n the interval collapses toward the Wald interval and undercovers

id: cp-tail
file: sweep/sampling/binomial.cpp
pattern: const double tail = (1 - level) / 2;
replace: const double tail = (1 - level);
reason: the Clopper-Pearson interval uses a one-sided tail of 1 - level on each side: a 90 % interval labelled 95 %

# Journals and checksums (sweep/store/journal.cpp, shard_check.cpp). The first was found to
# survive the suite in a past review.
id: journal-self-checksum
file: sweep/store/journal.cpp
pattern: if (fnv1a_hex(body) != want)
replace: if (fnv1a_hex(body) != fnv1a_hex(body))
reason: the sweep journal's line checksum compared with itself: an edited or damaged journal line is accepted on resume

id: journal-keyed-self-checksum
file: sweep/store/journal.cpp
pattern: if (fnv1a_hex(e.dump()) != sum)
replace: if (fnv1a_hex(e.dump()) != fnv1a_hex(e.dump()))
reason: the keyed journals' entry checksum (calibrate, branch) compared with itself: an edited or damaged entry is replayed on resume

id: journal-torn-tail
file: sweep/store/journal.cpp
pattern: if (i + 1 == lines.size()) break;
replace: if (i == lines.size()) break;
reason: a keyed journal's (calibrate, branch) torn last line, from a kill during its write, is refused as damage instead of redone (off by one): resume after SIGKILL fails

id: shard-checksum-cell
file: sweep/store/shard_check.cpp
pattern: if (j["cell_checksums"][k] != Json(checksum_of(res, k, i)))
replace: if (j["cell_checksums"][k] != Json(checksum_of(res, k, k)))
reason: a shard's cell checksum computed with the entry's position, not the cell's number: cells of a map with cell_index fail (or a moved cell passes)

id: shard-index-ascending
file: sweep/store/shard_check.cpp
pattern: if (k > 0 && v.get<size_t>() <= idx[k - 1].get<size_t>())
replace: if (k > 0 && v.get<size_t>() < idx[k - 1].get<size_t>())
reason: cell_index may list a cell twice (< for <=): a duplicated cell in a shard is not refused and is merged twice

# Calibration (optimizer/calibrate_eval.cpp): the terms of the objective. The first was found
# to survive the suite in a past review.
id: cal-torque-ankle
file: optimizer/calibrate_eval.cpp
pattern: const double pen = above(hip, t.hip) + above(knee, t.knee) + above(ankle, t.ankle);
replace: const double pen = above(hip, t.hip) + above(knee, t.knee);
reason: the ankle term dropped from the calibration's torque penalty: an ankle torque above its target costs nothing

id: cal-below-side
file: optimizer/calibrate_eval.cpp
pattern: double below(double v, double target) { return v >= target ? 0.0
replace: double below(double v, double target) { return v <= target ? 0.0
reason: the at-least penalty charged above the target instead of below: the critical-push and gain terms reward weak gaits

# phi_c policies (core/model/phi_policy.cpp): the table's interpolation, the linear policy.
id: policy-bracket-weight
file: core/model/phi_policy.cpp
pattern: w = (x - axis[i]) / (axis[i + 1] - axis[i]);
replace: w = (axis[i + 1] - x) / (axis[i + 1] - axis[i]);
reason: the table policy's interpolation weight from the wrong node (1 - w): phi_c between grid impulses/phases is mirrored within each cell

id: policy-linear-leg
file: core/model/phi_policy.cpp
pattern: phi += p.gains.k[j] * (y[j] - p.steady[leg][j]);
replace: phi += p.gains.k[j] * (y[j] - p.steady[0][j]);
reason: the linear policy measures the right leg's deviation from the left leg's steady observables: phi_c is offset at every right-leg onset

# Pushes: force, shape, duration (core/engine/drive.cpp) and the process's direction
# (core/model/push_process.cpp).
id: push-force-sign
file: core/engine/drive.cpp
pattern: w_->disc().push = -F;
replace: w_->disc().push = F;
reason: the push force applied with the wrong sign: a backward push acts forward on the hip

id: push-half-sine-phase
file: core/engine/drive.cpp
pattern: const double phase = (static_cast<double>(n - on) + 0.5) / static_cast<double>(len);
replace: const double phase = static_cast<double>(n - on) / static_cast<double>(len);
reason: the half-sine push sampled at the step's start, not its middle: the first step has no force and the impulse no longer matches push_impulse

id: push-duration
file: core/engine/drive.cpp
pattern: if (p.on < 0 || n < p.on || n >= p.on + p.len) continue;
replace: if (p.on < 0 || n < p.on || n > p.on + p.len) continue;
reason: a scheduled push lasts one RK4 step longer than its duration (off by one): its impulse is F (len + 1) dt

id: push-process-direction
file: core/model/push_process.cpp
pattern: d.force = forward ? -magnitude : magnitude;
replace: d.force = forward ? magnitude : -magnitude;
reason: the push process's drawn direction inverted: forward pushes act backward and vice versa
EOF
}

# ---- options -----------------------------------------------------------------------------
mode=run
only=""
jobs=2
build_dir=""
keep=0
report=""
list_file=""
root="$here"
need() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value (see --help)"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --list) mode=list ;;
    --check) mode=check ;;
    --only) need "$@"; only="$2"; shift ;;
    --only=*) only="${1#*=}" ;;
    --jobs) need "$@"; jobs="$2"; shift ;;
    --jobs=*) jobs="${1#*=}" ;;
    --build-dir) need "$@"; build_dir="$2"; shift ;;
    --build-dir=*) build_dir="${1#*=}" ;;
    --keep) keep=1 ;;
    --report) need "$@"; report="$2"; shift ;;
    --report=*) report="${1#*=}" ;;
    --mutations) need "$@"; list_file="$2"; shift ;;
    --mutations=*) list_file="${1#*=}" ;;
    --root) need "$@"; root="$2"; shift ;;
    --root=*) root="${1#*=}" ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown argument '$1'" ;;
  esac
  shift
done
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs: expected a positive integer, got '$jobs'"
[ -d "$root" ] || die "--root: '$root' is not a directory"
root="$(cd "$root" && pwd)"

scratch="$(mktemp -d "${TMPDIR:-/tmp}/reinit-mutate.XXXXXX")"
work=""        # the run's clone, build and logs
made_build=""  # a --build-dir this run created
cleanup() {
  rm -rf "$scratch"
  if [ -n "$work" ]; then
    if [ "$keep" = 1 ]; then
      echo "mutate.sh: kept: $work (clone src/, logs/)${made_build:+, build $made_build}" >&2
    else
      rm -rf "$work"
      [ -z "$made_build" ] || rm -rf "$made_build"
    fi
  fi
}
trap cleanup EXIT

# ---- the list ----------------------------------------------------------------------------
if [ -n "$list_file" ]; then
  [ -f "$list_file" ] || die "--mutations: no file '$list_file'"
  cp "$list_file" "$scratch/list"
else
  builtin_mutations >"$scratch/list"
fi
py parse "$scratch/list" >"$scratch/records" || exit 2
ids=() files=() pats=() reps=() reasons=() expects=()
{
  while IFS= read -r -d '' a && IFS= read -r -d '' b && IFS= read -r -d '' c &&
        IFS= read -r -d '' d && IFS= read -r -d '' e && IFS= read -r -d '' f; do
    ids+=("$a") files+=("$b") pats+=("$c") reps+=("$d") reasons+=("$e") expects+=("$f")
  done
} <"$scratch/records"
total=${#ids[@]}

# the selection: indices into the list, in its order
sel=()
if [ -n "$only" ]; then
  IFS=',' read -r -a want <<<"$only"
  for w in "${want[@]}"; do
    found=0
    for i in "${!ids[@]}"; do [ "${ids[$i]}" = "$w" ] && found=1; done
    [ "$found" = 1 ] || die "--only: no mutation '$w' (see --list)"
  done
  for i in "${!ids[@]}"; do
    for w in "${want[@]}"; do
      if [ "${ids[$i]}" = "$w" ]; then sel+=("$i"); break; fi
    done
  done
else
  sel=("${!ids[@]}")
fi

cell() {  # a Markdown table cell: | escaped, one line
  local s="${1//|/\\|}"
  printf '%s' "${s//$'\n'/ }"
}

# ---- --list --------------------------------------------------------------------------------
if [ "$mode" = list ]; then
  echo "| id | file | reason |"
  echo "|---|---|---|"
  for i in "${sel[@]}"; do
    r="${reasons[$i]}"
    [ "${expects[$i]}" != equivalent ] || r="(equivalent) $r"
    echo "| $(cell "${ids[$i]}") | $(cell "${files[$i]}") | $(cell "$r") |"
  done
  n_eq=0
  for i in "${sel[@]}"; do [ "${expects[$i]}" != equivalent ] || n_eq=$((n_eq + 1)); done
  echo
  echo "${#sel[@]} mutations ($n_eq listed as equivalent)"
  exit 0
fi

# the records (of the selection) whose pattern does not occur exactly once in tree $1, or whose
# replacement is the pattern; prints one line per problem, returns 1 if any
check_tree() { py check "$1" "$scratch/records" "${sel[@]}"; }

# ---- --check -------------------------------------------------------------------------------
if [ "$mode" = check ]; then
  if out="$(check_tree "$root")"; then
    echo "${#sel[@]} mutations: every pattern occurs exactly once in its file of $root, every replacement differs"
    exit 0
  fi
  echo "$out"
  echo "$(grep -c '^FAIL' <<<"$out") of ${#sel[@]} mutations do not apply to $root: fix their patterns in scripts/mutate.sh"
  exit 1
fi

# ---- the run -------------------------------------------------------------------------------
command -v git >/dev/null || die "git not found"
git -C "$root" rev-parse --git-dir >/dev/null 2>&1 || die "'$root' is not a git repository"
commit="$(git -C "$root" rev-parse HEAD)"
short="$(git -C "$root" rev-parse --short HEAD)"
dirty=""
if [ -n "$(git -C "$root" status --porcelain)" ]; then
  dirty=1
  echo "mutate.sh: note: $root has uncommitted changes or untracked files; they are NOT in the clone: the mutations run on commit $short as committed" >&2
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/reinit-mutate-run.XXXXXX")"
clone="$work/src"
logs="$work/logs"
mkdir -p "$logs"
if [ -n "$build_dir" ]; then
  case "$build_dir" in /*) ;; *) build_dir="$PWD/$build_dir" ;; esac
  if [ -e "$build_dir" ] && [ -n "$(ls -A "$build_dir" 2>/dev/null)" ]; then
    die "--build-dir: '$build_dir' exists and is not empty (give a new or empty directory)"
  fi
  [ -e "$build_dir" ] || made_build="$build_dir"
  mkdir -p "$build_dir"
  build="$build_dir"
else
  build="$clone/build"
fi

echo "mutate.sh: cloning $root at $short into $clone" >&2
git clone --quiet --no-checkout "$root" "$clone" || die "git clone of $root failed"
git -C "$clone" fetch --quiet "$root" "$commit" 2>/dev/null || git -C "$clone" fetch --quiet "$root" HEAD ||
  die "cannot fetch commit $short into the clone"
git -C "$clone" -c advice.detachedHead=false checkout --quiet --detach "$commit" || die "cannot check out $short in the clone"

configure_cmd="${MUTATE_CONFIGURE:-cmake -S \"\$MUTATE_SOURCE_DIR\" -B \"\$MUTATE_BUILD_DIR\" -G Ninja -DCMAKE_BUILD_TYPE=Release}"
build_cmd="${MUTATE_BUILD:-cmake --build \"\$MUTATE_BUILD_DIR\" -j\"\$MUTATE_JOBS\"}"
test_cmd="${MUTATE_TEST:-ctest --test-dir \"\$MUTATE_BUILD_DIR\" -j\"\$MUTATE_JOBS\" -LE slurm --timeout 600 --output-on-failure}"
test_shown="ctest -j$jobs -LE slurm --timeout 600 --output-on-failure"
[ -z "${MUTATE_TEST:-}" ] || test_shown="$MUTATE_TEST (MUTATE_TEST)"

# run_in_clone MUTATION COMMAND LOG: the command in the clone, its output to LOG
run_in_clone() {
  local mutation=$1 cmd=$2 log=$3
  (
    cd "$clone"
    export MUTATE_SOURCE_DIR="$clone" MUTATE_BUILD_DIR="$build" MUTATE_JOBS="$jobs"
    if [ -n "$mutation" ]; then export REINIT_MUTATION="$mutation"; else unset REINIT_MUTATION; fi
    bash -c "$cmd"
  ) >"$log" 2>&1
}

failing_tests() {  # LOG: the failing tests' names, comma-separated (at most 6, then a count)
  local names=() n
  while IFS= read -r n; do names+=("$n"); done < <(py failed "$1")
  if [ ${#names[@]} -eq 0 ]; then
    printf '%s' "(the test command failed; no ctest failure list in its output)"
    return
  fi
  local shown=("${names[@]:0:6}") out
  out="$(printf '%s, ' "${shown[@]}")"
  out="${out%, }"
  [ ${#names[@]} -le 6 ] || out="$out, ... (${#names[@]} tests)"
  printf '%s' "$out"
}

# the baseline: configure, build and the suite must pass before any mutation
problems="$(check_tree "$clone")" || {
  echo "$problems" >&2
  die "the list does not apply to commit $short (run scripts/mutate.sh --check on a clean tree)"
}
t0=$SECONDS
echo "mutate.sh: baseline: configure" >&2
run_in_clone "" "$configure_cmd" "$logs/baseline.configure.log" || {
  tail -n 30 "$logs/baseline.configure.log" >&2
  die "baseline: the configure failed (log above)"
}
echo "mutate.sh: baseline: build" >&2
run_in_clone "" "$build_cmd" "$logs/baseline.build.log" || {
  tail -n 30 "$logs/baseline.build.log" >&2
  die "baseline: the build failed (log above)"
}
echo "mutate.sh: baseline: tests" >&2
run_in_clone "" "$test_cmd" "$logs/baseline.test.log" || {
  tail -n 30 "$logs/baseline.test.log" >&2
  die "baseline: the suite fails without any mutation ($(failing_tests "$logs/baseline.test.log")): fix that first"
}
echo "mutate.sh: baseline passes ($((SECONDS - t0)) s)" >&2

results=() caught_by=()
render() {  # the report so far; $1: "" when complete, else a note
  local n_run=0 n_caught=0 n_compile=0 n_eq=0 n_eq_caught=0 k i res
  echo "## Mutation check: $(date -u +%F), commit $short"
  echo
  echo "scripts/mutate.sh on commit $short${dirty:+ (uncommitted changes not included)}: ${#sel[@]} of $total mutations${only:+ (--only $only)}; tests: \`$test_shown\`."
  echo
  echo "| id | file | mutation reason | result | caught by |"
  echo "|---|---|---|---|---|"
  for k in "${!results[@]}"; do
    i=${sel[$k]}
    res="${results[$k]}"
    echo "| $(cell "${ids[$i]}") | $(cell "${files[$i]}") | $(cell "${reasons[$i]}") | $(cell "$res") | $(cell "${caught_by[$k]}") |"
    case "$res" in
      equivalent) n_eq=$((n_eq + 1)) ;;
      "caught (listed as equivalent)") n_eq=$((n_eq + 1)) n_eq_caught=$((n_eq_caught + 1)) ;;
      "caught (compile)") n_run=$((n_run + 1)) n_caught=$((n_caught + 1)) n_compile=$((n_compile + 1)) ;;
      caught) n_run=$((n_run + 1)) n_caught=$((n_caught + 1)) ;;
      *) n_run=$((n_run + 1)) ;;
    esac
  done
  echo
  local line="$n_caught of $n_run caught"
  [ "$n_compile" = 0 ] || line="$line ($n_compile only by a compile error: replace those by mutations that compile)"
  [ "$n_eq" = 0 ] || line="$line; $n_eq equivalent mutant$([ "$n_eq" = 1 ] || echo s) not counted"
  [ "$n_eq_caught" = 0 ] || line="$line ($n_eq_caught of them caught after all: not equivalent, drop the expect line)"
  echo "$line${1:+ ($1)}"
}
write_report() { [ -z "$report" ] || render "$@" >"$report"; }

missed=0
for k in "${!sel[@]}"; do
  i=${sel[$k]}
  id="${ids[$i]}" file="${files[$i]}"
  t1=$SECONDS
  printf 'mutate.sh: [%d/%d] %s (%s): ' "$((k + 1))" "${#sel[@]}" "$id" "$file" >&2
  py apply "$clone" "$file" "${pats[$i]}" "${reps[$i]}" || die "$id: cannot apply"
  if ! run_in_clone "$id" "$build_cmd" "$logs/$id.build.log"; then
    res="caught (compile)" by="build failed (a mutation that does not compile tests nothing)"
  elif run_in_clone "$id" "$test_cmd" "$logs/$id.test.log"; then
    if [ "${expects[$i]}" = equivalent ]; then res="equivalent" by=""; else res="missed" by=""; missed=$((missed + 1)); fi
  else
    by="$(failing_tests "$logs/$id.test.log")"
    if [ "${expects[$i]}" = equivalent ]; then res="caught (listed as equivalent)"; else res="caught"; fi
  fi
  git -C "$clone" checkout --quiet -- "$file"
  git -C "$clone" diff --quiet || die "$id: the clone is not clean after reverting $file"
  results+=("$res") caught_by+=("$by")
  echo "$res ($((SECONDS - t1)) s)" >&2
  write_report "partial: $((k + 1)) of ${#sel[@]} run"
done

render ""
write_report ""
echo "mutate.sh: done in $((SECONDS - t0)) s" >&2
[ "$missed" = 0 ] || exit 1
exit 0
