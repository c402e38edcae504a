#!/usr/bin/env bash
# Command-line checks of amigo_gravity and amigo_propagate (issue 3 item 6, issue 4 item 5; PREAMBLE
# "CLI tools"): --help exits 0; every bad input gets a message on stderr naming the problem and a
# non-zero exit (2 for bad arguments, 1 for a refused input file); the CSV headers and column counts
# are exactly those the issues state; `--stop-on-impact` ends on the surface.
# References: gravity far from the body against GM/r (point mass: the degree-2 term is ~(R/r)^2 ~ 1e-3
# at 10 km, so 1e-2 relative); the last --stop-on-impact row lies on the mesh, shown independently of
# the BVH by the polyhedron's own solid-angle Laplacian (amigo_gravity): 0 outside and -4 pi G rho
# inside, so the points 1 mm above and below that row along the radius must read 0 and -4 pi G rho
# (the root is located to ~1e-9 s x 0.1 m/s, far below 1 mm).
# usage: tools_cli_check.sh BIN_DIR
set -uo pipefail
bin="${1:?usage: tools_cli_check.sh BIN_DIR}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
fail=0
ok() { echo "ok: $*"; }
ko() { echo "FAIL: $*"; fail=1; }
# expect RC PATTERN cmd...: exit status RC and stderr matching PATTERN (grep -E)
expect() {
  local want="$1" pat="$2"; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -eq "$want" ] && grep -Eq -- "$pat" "$tmp/err"; then ok "rc $rc '$pat': ${*:2}"
  else ko "expected rc $want and /$pat/, got rc $rc: ${*:2}"; sed 's/^/    /' "$tmp/err" | tail -3; fi
}
G="$bin/amigo_gravity"; P="$bin/amigo_propagate"; body=itokawa_1622
for t in "$G" "$P"; do "$t" --help >"$tmp/h" 2>&1 && grep -q usage "$tmp/h" && ok "$t --help" || ko "$t --help"; done

# ---- amigo_gravity: points CSV
printf 'x,y,z\n10000,0,0\n0,0,10000\n' >"$tmp/ok.csv"
printf '10000,0,0\n' >"$tmp/nohdr.csv"
printf 'x,y,z\n10000,nan,0\n' >"$tmp/nan.csv"
printf 'x,y,z\n10000,0\n' >"$tmp/two.csv"
printf 'x,y,z\n10000,0,0,1\n' >"$tmp/four.csv"
: >"$tmp/empty.csv"
expect 1 "nohdr.csv:1: expected the header 'x,y,z'" "$G" --shape $body --points "$tmp/nohdr.csv"
expect 1 "nan.csv:2: expected three finite numbers" "$G" --shape $body --points "$tmp/nan.csv"
expect 1 "two.csv:2: expected three finite numbers" "$G" --shape $body --points "$tmp/two.csv"
expect 1 "four.csv:2: expected three finite numbers" "$G" --shape $body --points "$tmp/four.csv"
expect 1 "empty.csv:1: empty file" "$G" --shape $body --points "$tmp/empty.csv"
expect 1 "cannot open" "$G" --shape $body --points "$tmp/missing.csv"
expect 2 "neither a readable file nor a named body" "$G" --shape no_such_body --points "$tmp/ok.csv"
expect 2 "--shape NAME\|FILE is required" "$G" --points "$tmp/ok.csv"
expect 2 "--points PTS.csv \(or --bench\) is required" "$G" --shape $body
expect 2 "not both" "$G" --shape $body --gm 2 --density 2000 --points "$tmp/ok.csv"
expect 2 "--gm must be a positive number" "$G" --shape $body --gm -1 --points "$tmp/ok.csv"
expect 2 "--density must be a positive number" "$G" --shape $body --density nan --points "$tmp/ok.csv"
expect 2 "--units must be km or m" "$G" --shape $body --units ft --points "$tmp/ok.csv"
expect 2 "apply to shape files" "$G" --shape $body --zero-based --points "$tmp/ok.csv"
expect 2 "unknown argument" "$G" --shape $body --points "$tmp/ok.csv" --bogus
expect 2 "needs a value" "$G" --shape
shapes="$(dirname "$0")/../../data/shapes"
expect 2 "a shape file needs --gm GM or --density RHO" "$G" --shape "$shapes/itokawa_geodesynets_813v_1622f_km.obj" --points "$tmp/ok.csv"
expect 1 "looks one-based" "$G" --shape "$shapes/itokawa_geodesynets_813v_1622f_km.obj" --zero-based --density 1900 --points "$tmp/ok.csv"
printf 'v 0 0 0\nv 1 0 0\nv 0 1\n' >"$tmp/trunc.obj"
expect 1 "trunc.obj:3: .*truncated" "$G" --shape "$tmp/trunc.obj" --units m --density 1000 --points "$tmp/ok.csv"
if "$G" --shape $body --points "$tmp/ok.csv" >"$tmp/g.csv" 2>/dev/null; then
  python3 - "$tmp/g.csv" <<'PY' && ok "gravity CSV header, 14 columns, U ~ GM/r at 10 km" || ko "gravity CSV format or values"
import sys, math
rows = open(sys.argv[1]).read().splitlines()
assert rows[0] == "x,y,z,U,gx,gy,gz,Hxx,Hxy,Hxz,Hyy,Hyz,Hzz,laplacian", rows[0]
assert len(rows) == 3, len(rows)
GM = 2.34268  # itokawa_1622 as amigo_gravity reports it (bodies.h GM)
for r in rows[1:]:
    v = [float(x) for x in r.split(",")]
    assert len(v) == 14 and all(math.isfinite(x) for x in v)
    rr = math.dist(v[0:3], (0, 0, 0))
    assert abs(v[3] - GM / rr) <= 1e-2 * GM / rr, (v[3], GM / rr)
    assert abs(v[7] + v[10] + v[12] - v[13]) <= 1e-10 * max(abs(v[7]), abs(v[10]), abs(v[12]))
PY
else ko "amigo_gravity on ok.csv"; fi
"$G" --shape $body --bench >"$tmp/b" 2>/dev/null && grep -Eq '^ns_per_face_point_1core: [0-9.]+$' "$tmp/b" && grep -Eq '^ns_per_face_point_all: [0-9.]+$' "$tmp/b" && [ "$(wc -l <"$tmp/b")" -eq 2 ] && ok "--bench prints its two lines" || ko "--bench output"

# ---- amigo_propagate
S="0,0,400,0,0,0"
expect 2 "--state .* six comma-separated" "$P" --shape $body --state 1,2,3 --t-end 10 --dt-out 1
expect 2 "--state .* six comma-separated" "$P" --shape $body --state 0,0,400,0,0,nan --t-end 10 --dt-out 1
expect 2 "--t-end S is required" "$P" --shape $body --state $S --t-end -1 --dt-out 1
expect 2 "--dt-out S is required" "$P" --shape $body --state $S --t-end 10
expect 2 "--method 'foo'" "$P" --shape $body --state $S --t-end 10 --dt-out 1 --method foo
expect 2 "--rtol must be in" "$P" --shape $body --state $S --t-end 10 --dt-out 1 --rtol 2
expect 2 "not a finite number" "$P" --shape $body --state $S --t-end abc --dt-out 1
expect 2 "inside the body" "$P" --shape $body --state 0,0,0,0,0,0 --t-end 10 --dt-out 1 --stop-on-impact
expect 2 "--period-h P is required" "$P" --shape "$shapes/itokawa_geodesynets_813v_1622f_km.obj" --gm 2.3 --state $S --t-end 10 --dt-out 1
expect 2 "needs --gm GM or --density RHO" "$P" --shape "$shapes/itokawa_geodesynets_813v_1622f_km.obj" --period-h 12 --state $S --t-end 10 --dt-out 1
expect 2 "neither a readable file nor a named body" "$P" --shape no_such_body --state $S --t-end 10 --dt-out 1
expect 2 "unknown option" "$P" --shape $body --state $S --t-end 10 --dt-out 1 --bogus 1
if "$P" --shape $body --state $S --t-end 36000 --dt-out 600 --stop-on-impact >"$tmp/p.csv" 2>/dev/null; then
  python3 - "$tmp/p.csv" "$tmp/pts.csv" <<'PY' && ok "propagate CSV header, 8 columns, stops before t-end" || ko "propagate CSV format"
import sys, math
rows = open(sys.argv[1]).read().splitlines()
assert rows[0] == "t,x,y,z,vx,vy,vz,jacobi", rows[0]
v = [[float(x) for x in r.split(",")] for r in rows[1:]]
assert all(len(r) == 8 for r in v)
assert 0 < v[-1][0] < 36000 and v[-1][0] > v[-2][0]
# Jacobi integral kept along the fall (rtol 1e-10 rows: 1e-8); the impact row is CVODE's interpolant
# at the root, measured 2e-7 off (a ~2e-5 m / 1e-8 m/s state error): 1e-6 there
assert all(abs(r[7] - v[0][7]) <= 1e-8 * abs(v[0][7]) for r in v[:-1])
assert abs(v[-1][7] - v[0][7]) <= 1e-6 * abs(v[0][7])
p = v[-1][1:4]; rr = math.dist(p, (0, 0, 0)); u = [c / rr for c in p]
with open(sys.argv[2], "w") as f:
    f.write("x,y,z\n")
    for d in (1e-3, -1e-3):
        f.write(",".join("%.17g" % (c + d * e) for c, e in zip(p, u)) + "\n")
PY
  if "$G" --shape $body --points "$tmp/pts.csv" >"$tmp/lap.csv" 2>/dev/null && python3 - "$tmp/lap.csv" <<'PY'
import sys, math
rows = [[float(x) for x in r.split(",")] for r in open(sys.argv[1]).read().splitlines()[1:]]
G = 6.67430e-11; rho = 1982.34284  # density amigo_gravity derives for itokawa_1622 (bodies.h GM)
k = 4 * math.pi * G * rho
assert abs(rows[0][13]) <= 1e-6 * k, rows[0][13]        # 1 mm above: outside
assert abs(rows[1][13] + k) <= 1e-6 * k, rows[1][13]    # 1 mm below: inside
PY
  then ok "--stop-on-impact last row on the mesh (within 1 mm, solid-angle test)"; else ko "--stop-on-impact last row not on the surface"; fi
else ko "amigo_propagate --stop-on-impact run"; fi
exit $fail
