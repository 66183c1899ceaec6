"""Generate shorefix test vectors from independent authorities.

Run from the repository root:

    python3 tests/data/gen_vectors.py

Every expected value in the CSVs comes from the output of an external
authority; nothing is hand-typed.  Inputs are drawn from a fixed random seed
(SEED below), so a rerun with the same tool versions gives byte-identical
files.  All CSVs have one header line, no comment lines, and numbers written
with Python repr() (shortest string that round-trips the IEEE double).

Files written (next to this script, i.e. tests/data/):

ecef_geodetic.csv          a,inv_f,lat,lon,h,x,y,z
    Geodetic -> ECEF by GeographicLib's CartConvert (C++ tool, run as a
    subprocess, `-p 10` = the tool's maximum precision: 1e-10 m for x,y,z).
    Ellipsoid given with `-e a 1/inv_f`.  Three ellipsoids (WGS84, GRS80,
    Bessel 1841), 100 random points each (lat uniform in [-90,90], lon uniform
    in [-180,180], h from four bins: -1e4..0, 0..100, 100..1e4, 1e4..1e6) and
    the full product of edge latitudes {+-90, +-89.99999999, +-89.9, 0,
    +-1e-9}, edge longitudes {0, +-180, +-179.999999999, +-90} and heights
    {-10000, 0, 31.4, 1e6}.  The script runs CartConvert -r on the produced
    x,y,z and asserts the round trip: |dlat| < 1e-9 deg, |dh| < 1e-6 m, and
    horizontal longitude error |dlon| * sqrt(x^2+y^2) < 1e-6 m (the longitude
    itself is meaningless on the pole axis, so it is checked as a distance;
    +-180 are compared modulo 360).  lat/lon are passed to CartConvert in
    positional notation (CartConvert would read "1e-9" as "1 East").

ecef_geodetic_reverse.csv  a,inv_f,x,y,z,lat,lon,h
    ECEF -> geodetic by CartConvert -r -p 10 (lat/lon printed with 15
    decimals).  Inputs: the random forward points perturbed by N(0, 1 m) per
    component, the near-pole edge points perturbed by N(0, 1 mm), and points
    on or next to the z axis (x=y=0 with z inside/on/outside the ellipsoid,
    x or y = 1e-3 m or 1e-9 m) and in the equatorial plane.  Points on the
    axis give lon = 0 (as CartConvert prints it).  The centre region is
    avoided: except on the axis, every point has radius > 5000 km, so the
    nearest point of the ellipsoid is unique.  No negative zeros are used.
    The script checks forward(reverse(xyz)) == xyz within 1e-6 m.

distortion.csv   lens,fx,fy,cx,cy,k1,k2,p1,p2,k3,k4,k5,k6,x,y,u,v
    (x,y) normalized undistorted coordinates -> (u,v) pixels from
    cv2.projectPoints of the 3D point (x, y, 1) with rvec = tvec = 0,
    K = [[fx,0,cx],[0,fy,cy],[0,0,1]], distCoeffs = (k1,k2,p1,p2,k3,k4,k5,k6)
    (OpenCV order).  The (x,y) are chosen as the undistorted images of a
    13 x 9 grid of pixels spanning the whole 1920x1080 image including its
    outer corners (u in linspace(-0.5, 1919.5, 13), v in
    linspace(-0.5, 1079.5, 9)); the (u,v) written are what projectPoints
    returns for those (x,y), so they equal the grid only to ~1e-12 px.

undistortion.csv lens,fx,fy,cx,cy,k1,k2,p1,p2,k3,k4,k5,k6,u,v,x,y
    The same grid pixels (u,v exactly the grid values) -> (x,y) from
    cv2.undistortPoints(pts, K, D, criteria=(COUNT|EPS, 1000, 1e-15)).
    The script asserts that cv2.projectPoints of every (x,y) returns (u,v)
    within 1e-8 px; pixels that fail would be dropped and reported, but with
    the lenses below no pixel fails, so every lens has all 117 grid pixels.
    It also measures the error of OpenCV's default (5 fixed iterations)
    undistortPoints and records it in README.md.

    Lenses (all with fx=2201.123, fy=2197.456, cx=961.3, cy=538.7):
      none        all coefficients 0
      barrel      k1=-0.12, k2=0.03
      strong      k1=-0.35, k2=0.12, p1=0.0012, p2=-0.0008, k3=-0.02
      rational    k1..k6 = 0.8,-0.3,(p1=0.001,p2=0.002),0.05,1.1,-0.2,0.06
      pincushion  k1=+0.08
    The script asserts that the radial distortion of each lens is monotonic
    up to 1.5x the largest undistorted radius used.

look_spheroid.csv lat0,lon0,h0,az,tilt,lat,lon,srange,east,north,up
    pymap3d.los.lookAtSpheroid(lat0, lon0, h0, az, tilt) on WGS84 with
    deg=True (it returns lat, lon, srange in that order; it is not exported
    as pymap3d.lookAtSpheroid in pymap3d 3.x).  tilt is degrees from nadir
    (0 = straight down, 90 = horizontal); az clockwise from north.  lat/lon
    are the ray's intersection with the ellipsoid (h = 0), srange the slant
    distance from the camera in metres.  east/north/up are
    pymap3d.geodetic2enu(lat, lon, 0, lat0, lon0, 0): the intersection in the
    ENU frame whose origin is the ellipsoid point *below* the camera (h = 0,
    not h0).  Tilts go from 0 to at least 0.05 deg below the horizon
    (horizon tilt = 90 - degrees(acos(R/(R+h0))) with the conservative
    R = a^2/b); rows for which pymap3d returns NaN are dropped.
    Checks made by the script (vector math only; geographiclib's Geodesic is
    not needed for any of this, the problem has no geodesic in it):
      * the intersection ECEF point lies on the camera ray:
        |P - (C + srange * d)| / srange < 1e-6, with C, P from
        pymap3d.geodetic2ecef and d built here from az/tilt and the local
        ENU basis;
      * an independent 50-digit mpmath solution of the ray/ellipsoid
        quadratic; the max deviation of pymap3d from it is recorded in
        README.md (this is pymap3d's precision, the CSV keeps pymap3d's
        numbers);
      * east/north/up against CartConvert -l lat0 lon0 0 (max deviation
        recorded in README.md).

README.md is also written by this script, with the tool versions and the
measured numbers.
"""

import math
import os
import platform
import shutil
import subprocess
import sys
import time

import cv2
import mpmath
import numpy as np
import pymap3d
import pymap3d.los

SEED = 20240607
HERE = os.path.dirname(os.path.abspath(__file__))
REL = "tests/data"  # how files are named in printed / written text
CARTCONVERT = shutil.which("CartConvert")
if CARTCONVERT is None:
    sys.exit("CartConvert (GeographicLib) not found on PATH")

rng = np.random.default_rng(SEED)
report = {}  # numbers measured here, written into README.md


# ----------------------------------------------------------------- helpers
def r(v):
    """Full-precision text of a number (repr of the Python float)."""
    return repr(float(v))


def pos(v):
    """Positional (no exponent) round-trip text, for CartConvert input."""
    v = float(v)
    if v == 0.0:
        v = 0.0  # no negative zero
    return np.format_float_positional(v, unique=True, trim="-")


def write_csv(name, header, rows):
    path = os.path.join(HERE, name)
    with open(path, "w", newline="\n") as fh:
        fh.write(",".join(header) + "\n")
        for row in rows:
            assert len(row) == len(header)
            fh.write(",".join(c if isinstance(c, str) else r(c) for c in row) + "\n")
    size = os.path.getsize(path)
    assert size < 300_000, (name, size)
    print(f"wrote {REL}/{name}: {len(rows)} rows, {size} bytes")
    report[name] = len(rows)


def cartconvert(lines, args):
    """Run CartConvert once on many input lines; return rows of floats."""
    inp = "".join(" ".join(pos(v) for v in line) + "\n" for line in lines)
    res = subprocess.run(
        [CARTCONVERT, *args], input=inp, capture_output=True, text=True, check=True
    )
    out = res.stdout.splitlines()
    if len(out) != len(lines) or any("ERROR" in o for o in out) or res.stderr:
        raise RuntimeError(f"CartConvert {args}: {res.stderr} {out[:5]}")
    return np.array([[float(t) for t in o.split()] for o in out])


def ell_args(a, inv_f):
    return ["-e", pos(a), "1/" + pos(inv_f)]


def cartconvert_version():
    res = subprocess.run([CARTCONVERT, "--version"], capture_output=True, text=True)
    text = (res.stdout + res.stderr).strip()
    # the tool prefixes its own path ("<its path>: GeographicLib version ..."); keep no paths
    return "CartConvert " + text.split(": ", 1)[-1]


# ---------------------------------------------------------- 1. ECEF <-> geodetic
ELLIPSOIDS = [
    ("WGS84", 6378137.0, 298.257223563),
    ("GRS80", 6378137.0, 298.257222101),
    ("Bessel1841", 6377397.155, 299.1528128),
]
EDGE_LAT = [90.0, -90.0, 89.99999999, -89.99999999, 89.9, -89.9, 0.0, 1e-9, -1e-9]
EDGE_LON = [0.0, 180.0, -180.0, 179.999999999, -179.999999999, 90.0, -90.0]
EDGE_H = [-10000.0, 0.0, 31.4, 1e6]
H_BINS = [(-10000.0, 0.0), (0.0, 100.0), (100.0, 10000.0), (10000.0, 1e6)]
N_RANDOM = 100  # per ellipsoid


def ecef_vectors():
    fwd_rows, rev_rows = [], []
    worst = [0.0, 0.0, 0.0, 0.0]  # dlat deg, horiz m, dh m, rev->fwd m
    for _name, a, inv_f in ELLIPSOIDS:
        b = a * (1.0 - 1.0 / inv_f)
        rand = []
        for i in range(N_RANDOM):
            lo, hi = H_BINS[i % len(H_BINS)]
            rand.append((rng.uniform(-90, 90), rng.uniform(-180, 180), rng.uniform(lo, hi)))
        edge = [(la, lo, h) for la in EDGE_LAT for lo in EDGE_LON for h in EDGE_H]
        pts = rand + edge
        ea = ell_args(a, inv_f)
        xyz = cartconvert(pts, ["-p", "10", *ea])
        back = cartconvert(xyz, ["-r", "-p", "10", *ea])
        for (la, lo, h), (x, y, z), (la2, lo2, h2) in zip(pts, xyz, back):
            dlat = abs(la2 - la)
            dlon = abs((lo2 - lo + 180.0) % 360.0 - 180.0)
            horiz = math.radians(dlon) * math.hypot(x, y)
            dh = abs(h2 - h)
            assert dlat < 1e-9 and horiz < 1e-6 and dh < 1e-6, (la, lo, h, la2, lo2, h2)
            worst[0] = max(worst[0], dlat)
            worst[1] = max(worst[1], horiz)
            worst[2] = max(worst[2], dh)
            fwd_rows.append((a, inv_f, la, lo, h, x, y, z))

        # reverse inputs
        rin = []
        for x, y, z in xyz[:N_RANDOM]:
            rin.append(tuple(np.array([x, y, z]) + rng.normal(0.0, 1.0, 3)))
        for (la, lo, h), (x, y, z) in zip(edge, xyz[N_RANDOM:]):
            if abs(la) > 89.0 and lo in (0.0, 180.0, -179.999999999, 90.0) and h in (0.0, 1e6):
                rin.append(tuple(np.array([x, y, z]) + rng.normal(0.0, 1e-3, 3)))
        for s in (1.0, -1.0):
            for zz in (1e5, b - 10000.0, b - 1.0, b, b + 31.4, b + 1e6, 3e7):
                rin.append((0.0, 0.0, s * zz))
            for zz in (b, b + 1e6):
                rin.append((1e-3, 0.0, s * zz))
                rin.append((0.0, 1e-3, s * zz))
                rin.append((1e-3, -1e-3, s * zz))
                rin.append((-1e-3, 1e-9, s * zz))
                rin.append((1e-9, 0.0, s * zz))
        for rr in (a - 10000.0, a, a + 31.4, a + 1e6):
            for x, y in ((rr, 0.0), (-rr, 0.0), (0.0, rr), (0.0, -rr), (-rr, 1e-9), (-rr, -1e-9)):
                rin.append((x, y, 0.0))
        # clean: no negative zeros, no centre region off the axis
        rin = [tuple(0.0 if c == 0.0 else float(c) for c in p) for p in rin]
        for x, y, z in rin:
            assert (x == 0.0 and y == 0.0 and z != 0.0) or math.sqrt(x * x + y * y + z * z) > 5e6
        geo = cartconvert(rin, ["-r", "-p", "10", *ea])
        again = cartconvert(geo, ["-p", "10", *ea])
        for p, g, q in zip(rin, geo, again):
            d = float(np.linalg.norm(np.array(p) - q))
            assert d < 1e-6, (p, g, q)
            worst[3] = max(worst[3], d)
            rev_rows.append((a, inv_f, *p, *g))
    report["ecef_roundtrip"] = worst
    write_csv("ecef_geodetic.csv", ["a", "inv_f", "lat", "lon", "h", "x", "y", "z"], fwd_rows)
    write_csv(
        "ecef_geodetic_reverse.csv", ["a", "inv_f", "x", "y", "z", "lat", "lon", "h"], rev_rows
    )


# ------------------------------------------------------------ 2. distortion
W, H = 1920, 1080
FX, FY, CX, CY = 2201.123, 2197.456, 961.3, 538.7
LENSES = [
    ("none", (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
    ("barrel", (-0.12, 0.03, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
    ("strong", (-0.35, 0.12, 0.0012, -0.0008, -0.02, 0.0, 0.0, 0.0)),
    ("rational", (0.8, -0.3, 0.001, 0.002, 0.05, 1.1, -0.2, 0.06)),
    ("pincushion", (0.08, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
]
TIGHT = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-15)


def radial_monotonic(D, rmax):
    k1, k2, _p1, _p2, k3, k4, k5, k6 = D
    rr = np.linspace(0.0, rmax, 20001)
    r2 = rr * rr
    rd = rr * (1 + k1 * r2 + k2 * r2**2 + k3 * r2**3) / (1 + k4 * r2 + k5 * r2**2 + k6 * r2**3)
    return bool(np.all(np.diff(rd) > 0))


def project(xy, K, D):
    obj = np.hstack([xy, np.ones((len(xy), 1))]).reshape(-1, 1, 3)
    uv, _ = cv2.projectPoints(obj, np.zeros(3), np.zeros(3), K, np.array(D, dtype=np.float64))
    return uv.reshape(-1, 2)


def distortion_vectors():
    K = np.array([[FX, 0.0, CX], [0.0, FY, CY], [0.0, 0.0, 1.0]])
    gu, gv = np.meshgrid(np.linspace(-0.5, W - 0.5, 13), np.linspace(-0.5, H - 0.5, 9))
    grid = np.stack([gu.ravel(), gv.ravel()], axis=1)
    fwd_rows, inv_rows = [], []
    report["dist_default_err"] = {}
    report["dist_dropped"] = {}
    for name, D in LENSES:
        Darr = np.array(D, dtype=np.float64)
        xy = cv2.undistortPoints(grid.reshape(-1, 1, 2), K, Darr, criteria=TIGHT).reshape(-1, 2)
        rmax = float(np.max(np.hypot(xy[:, 0], xy[:, 1])))
        assert radial_monotonic(D, 1.5 * rmax), name
        uv = project(xy, K, D)
        err = np.hypot(*(uv - grid).T)
        keep = err < 1e-8
        report["dist_dropped"][name] = int(np.sum(~keep))
        if not keep.all():
            print(f"lens {name}: dropping {np.sum(~keep)} pixels, max err {err.max():.3g} px")
        # OpenCV default criteria (5 fixed iterations)
        xy5 = cv2.undistortPoints(grid.reshape(-1, 1, 2), K, Darr).reshape(-1, 2)
        err5 = np.hypot(*(project(xy5, K, D) - grid).T)
        i5 = int(np.argmax(err5))
        report["dist_default_err"][name] = (float(err5.max()), tuple(grid[i5]), float(err.max()))
        for k in np.nonzero(keep)[0]:
            base = (name, FX, FY, CX, CY, *D)
            fwd_rows.append((*base, xy[k, 0], xy[k, 1], uv[k, 0], uv[k, 1]))
            inv_rows.append((*base, grid[k, 0], grid[k, 1], xy[k, 0], xy[k, 1]))
    head = ["lens", "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"]
    write_csv("distortion.csv", head + ["x", "y", "u", "v"], fwd_rows)
    write_csv("undistortion.csv", head + ["u", "v", "x", "y"], inv_rows)


# ----------------------------------------------------------- 3. look spheroid
WGS_A = 6378137.0
WGS_INVF = 298.257223563
WGS_B = WGS_A * (1.0 - 1.0 / WGS_INVF)
R_HORIZON = WGS_A * WGS_A / WGS_B  # largest radius of curvature: smallest dip
SITES = [
    (54.533, 18.563, 8),  # Gdynia, more rays
    (0.0, 179.99, 4),
    (-33.9, -179.99, 4),
    (70.0, 0.0, 4),
    (89.5, 18.563, 4),
    (-89.5, 0.0, 4),
]
HEIGHTS = [5.0, 31.0, 73.0, 200.0, 2000.0, 30000.0]


def enu_basis(lat0, lon0):
    la, lo = math.radians(lat0), math.radians(lon0)
    e = np.array([-math.sin(lo), math.cos(lo), 0.0])
    n = np.array([-math.sin(la) * math.cos(lo), -math.sin(la) * math.sin(lo), math.cos(la)])
    u = np.array([math.cos(la) * math.cos(lo), math.cos(la) * math.sin(lo), math.sin(la)])
    return e, n, u


def mp_intersection(lat0, lon0, h0, az, tilt):
    """50-digit ray / WGS84 intersection: returns (point, srange)."""
    mp = mpmath.mp
    mp.dps = 50
    a = mpmath.mpf(WGS_A)
    f = 1 / mpmath.mpf(WGS_INVF)
    b = a * (1 - f)
    e2 = f * (2 - f)
    la, lo = mpmath.radians(mpmath.mpf(lat0)), mpmath.radians(mpmath.mpf(lon0))
    N = a / mpmath.sqrt(1 - e2 * mpmath.sin(la) ** 2)
    h0 = mpmath.mpf(h0)
    C = [
        (N + h0) * mpmath.cos(la) * mpmath.cos(lo),
        (N + h0) * mpmath.cos(la) * mpmath.sin(lo),
        (N * (1 - e2) + h0) * mpmath.sin(la),
    ]
    A, T = mpmath.radians(mpmath.mpf(az)), mpmath.radians(mpmath.mpf(tilt))
    de, dn, du = mpmath.sin(T) * mpmath.sin(A), mpmath.sin(T) * mpmath.cos(A), -mpmath.cos(T)
    E = [-mpmath.sin(lo), mpmath.cos(lo), 0]
    Nn = [-mpmath.sin(la) * mpmath.cos(lo), -mpmath.sin(la) * mpmath.sin(lo), mpmath.cos(la)]
    U = [mpmath.cos(la) * mpmath.cos(lo), mpmath.cos(la) * mpmath.sin(lo), mpmath.sin(la)]
    d = [de * E[i] + dn * Nn[i] + du * U[i] for i in range(3)]
    w = [1 / a**2, 1 / a**2, 1 / b**2]
    qa = sum(w[i] * d[i] ** 2 for i in range(3))
    qb = 2 * sum(w[i] * d[i] * C[i] for i in range(3))
    qc = sum(w[i] * C[i] ** 2 for i in range(3)) - 1
    s = (-qb - mpmath.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa)
    return np.array([float(C[i] + s * d[i]) for i in range(3)]), float(s)


def look_vectors():
    rows = []
    dropped = 0
    worst_ray = worst_pt = worst_rng = worst_enu = 0.0
    worst_pt_case = None
    by_origin = {}
    for lat0, lon0, nray in SITES:
        for h0 in HEIGHTS:
            horizon = 90.0 - math.degrees(math.acos(R_HORIZON / (R_HORIZON + h0)))
            tmax = horizon - 0.05
            tilts = [0.0, rng.uniform(5.0, 45.0), rng.uniform(45.0, tmax),
                     tmax - rng.uniform(0.0, 0.05)]
            if nray > 4:
                tilts += [rng.uniform(60.0, tmax), rng.uniform(tmax - 1.0, tmax),
                          rng.uniform(20.0, 80.0), tmax]
            azs = [(k * 360.0 / nray + rng.uniform(0.0, 360.0 / nray)) % 360.0
                   for k in range(nray)]
            if nray > 4:
                azs[4:8] = [0.0, 90.0, 180.0, 270.0]
            order = rng.permutation(nray)
            for k in range(nray):
                az, tilt = azs[k], tilts[order[k]]
                assert tilt <= tmax
                lat, lon, srange = (float(v) for v in pymap3d.los.lookAtSpheroid(
                    lat0, lon0, h0, az, tilt, deg=True))
                if not all(math.isfinite(v) for v in (lat, lon, srange)):
                    dropped += 1
                    continue
                e, n, u = (float(v) for v in pymap3d.geodetic2enu(lat, lon, 0.0, lat0, lon0, 0.0))
                # ray check, own vector math
                C = np.array([float(v) for v in pymap3d.geodetic2ecef(lat0, lon0, h0)])
                P = np.array([float(v) for v in pymap3d.geodetic2ecef(lat, lon, 0.0)])
                be, bn, bu = enu_basis(lat0, lon0)
                t, aa = math.radians(tilt), math.radians(az)
                d = math.sin(t) * math.sin(aa) * be + math.sin(t) * math.cos(aa) * bn \
                    - math.cos(t) * bu
                rel = float(np.linalg.norm(P - (C + srange * d))) / srange
                assert rel < 1e-6, (lat0, lon0, h0, az, tilt, rel)
                worst_ray = max(worst_ray, rel)
                # high-precision independent solution
                Pm, sm = mp_intersection(lat0, lon0, h0, az, tilt)
                dp = float(np.linalg.norm(P - Pm))
                if dp > worst_pt:
                    worst_pt, worst_pt_case = dp, (lat0, lon0, h0, az, tilt)
                worst_rng = max(worst_rng, abs(srange - sm))
                row = (lat0, lon0, h0, az, tilt, lat, lon, srange, e, n, u)
                rows.append(row)
                by_origin.setdefault((lat0, lon0), []).append((len(rows) - 1, lat, lon))
    # ENU cross-check with CartConvert -l lat0 lon0 0
    for (lat0, lon0), items in by_origin.items():
        enu = cartconvert([(la, lo, 0.0) for _, la, lo in items],
                          ["-p", "10", "-l", pos(lat0), pos(lon0), "0"])
        for (i, _, _), ref in zip(items, enu):
            worst_enu = max(worst_enu, float(np.max(np.abs(np.array(rows[i][8:11]) - ref))))
    assert worst_enu < 1e-6, worst_enu
    report["look"] = dict(dropped=dropped, ray=worst_ray, pt=worst_pt, pt_case=worst_pt_case,
                          rng=worst_rng, enu=worst_enu)
    write_csv("look_spheroid.csv",
              ["lat0", "lon0", "h0", "az", "tilt", "lat", "lon", "srange", "east", "north", "up"],
              rows)


# ------------------------------------------------------------------ README
def write_readme(versions):
    L = report["look"]
    dd = report["dist_default_err"]
    w = report["ecef_roundtrip"]
    dist_lines = "\n".join(
        f"  - `{n}`: {v[0]:.3g} px (worst at pixel ({v[1][0]:g}, {v[1][1]:g})); "
        f"with the tight criteria {v[2]:.2g} px"
        for n, v in dd.items())
    dropped = sum(report["dist_dropped"].values())
    text = f"""# Test vectors

Generated by `tests/data/gen_vectors.py` (fixed seed {SEED}); regenerate
with `python3 tests/data/gen_vectors.py` from the repository root. Every
expected value comes from the tool named below, never typed by hand. CSVs:
one header line, no comments, numbers as Python `repr()` (full double
precision). This file is written by the script too.

Made with: {versions}.

| file | rows | authority |
|---|---|---|
| `ecef_geodetic.csv` | {report['ecef_geodetic.csv']} | GeographicLib `CartConvert -p 10 -e a 1/inv_f` (geodetic -> ECEF) |
| `ecef_geodetic_reverse.csv` | {report['ecef_geodetic_reverse.csv']} | GeographicLib `CartConvert -r -p 10 -e a 1/inv_f` (ECEF -> geodetic) |
| `distortion.csv` | {report['distortion.csv']} | OpenCV `cv2.projectPoints` |
| `undistortion.csv` | {report['undistortion.csv']} | OpenCV `cv2.undistortPoints`, criteria (COUNT+EPS, 1000, 1e-15) |
| `look_spheroid.csv` | {report['look_spheroid.csv']} | pymap3d `los.lookAtSpheroid` + `geodetic2enu` (WGS84) |

## Conventions

- Angles in degrees; lat/lon geodetic; heights ellipsoidal metres; ECEF in
  metres. Ellipsoid as `a` (m) and `inv_f` (f = 1/inv_f).
- `ecef_geodetic*.csv`: ellipsoids WGS84, GRS80, Bessel 1841. Longitudes in
  the reverse file are as CartConvert prints them, in [-180, 180] (points on
  the z axis give 0; `(-x, +0, 0)` gives +180). Edge cases include lat +-90,
  +-89.99999999, +-1e-9, lon +-180, +-179.999999999 and h from -10 km to
  1000 km. CartConvert prints x, y, z and h with 10 decimals (1e-10 m) and
  lat/lon with 15 decimals, so values are exact to about 5e-11 m absolute;
  near the axis x, y have few significant digits (e.g. -0.0011151938):
  compare ECEF with an absolute tolerance (~1e-9 m), not a relative one.
  Forward/reverse round trip checked in the script: worst
  dlat {w[0]:.2g} deg, horizontal {w[1]:.2g} m, dh {w[2]:.2g} m.
- `distortion.csv` / `undistortion.csv`: OpenCV pinhole + Brown-Conrady/
  rational model, K = [[fx,0,cx],[0,fy,cy],[0,0,1]], coefficients in OpenCV
  order (k1,k2,p1,p2,k3,k4,k5,k6). Pixel coordinates follow OpenCV: (0,0) is
  the *centre* of the top-left pixel, u to the right, v down, so the
  1920x1080 image spans [-0.5, 1919.5] x [-0.5, 1079.5]. The 13 x 9 grid
  covers exactly that, corners included. x, y are normalized coordinates of
  the 3D point (x, y, 1). distortion: (x,y) -> (u,v); undistortion: the grid
  (u,v) -> (x,y); re-projection error of undistortion rows < 1e-8 px.
  Pixels dropped for failing it: {dropped}.
- OpenCV's default `undistortPoints` (no criteria: 5 fixed iterations) is not
  accurate at the corners of strong lenses. Worst re-projection error on the
  grid with the default:
{dist_lines}
- `look_spheroid.csv`: WGS84. `tilt` is degrees from nadir (0 = straight
  down, 90 = horizontal), `az` clockwise from north, `h0` camera height
  above the ellipsoid. `lat, lon` is where the ray hits the ellipsoid
  (h = 0), `srange` the slant range (m). `east, north, up` are that point in
  the ENU frame at (lat0, lon0, **0**), i.e. the ellipsoid point below the
  camera, not the camera itself. Tilts run from 0 to >= 0.05 deg below the
  horizon; NaN results dropped ({L['dropped']}).
  Precision: against an independent 50-digit solution, pymap3d's
  intersection point is off by up to {L['pt']:.2g} m and srange by up to
  {L['rng']:.2g} m (worst case lat0,lon0,h0,az,tilt = {L['pt_case']}), so
  compare with a tolerance of that order. east/north/up agree with
  `CartConvert -l lat0 lon0 0` within {L['enu']:.2g} m; the ray check
  |P - (C + srange d)| / srange is at most {L['ray']:.2g}.
"""
    with open(os.path.join(HERE, "README.md"), "w") as fh:
        fh.write(text)
    print(f"wrote {REL}/README.md")


def main():
    t0 = time.time()
    versions = (f"{cartconvert_version()}; OpenCV {cv2.__version__}; "
                f"pymap3d {pymap3d.__version__}; numpy {np.__version__}; "
                f"mpmath {mpmath.__version__}; Python {platform.python_version()}")
    print(versions)
    ecef_vectors()
    distortion_vectors()
    look_vectors()
    write_readme(versions)
    print("report:", report)
    print(f"done in {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
