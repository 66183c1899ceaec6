//! The paper's method, equation by equation (Naus & Szulc 2014, eqs. 3–10,
//! 11–12, 15–17, with the errata in the core's `bibliography`), written here from the paper with plain
//! arrays, against the core's `plane` + `geocentric` + two-point path.

mod support;

use shorefix_core::*;

type V = [f64; 3];
fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn scale(a: V, s: f64) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn unit(a: V) -> V {
    scale(a, 1.0 / dot(a, a).sqrt())
}

const A: f64 = 6_378_137.0;
const INV_F: f64 = 298.257_223_563;

/// Eq. 6.
fn eq6(lat_deg: f64, lon_deg: f64, h: f64) -> V {
    let b = A * (1.0 - 1.0 / INV_F);
    let e2 = (A * A - b * b) / (A * A);
    let (p, l) = (lat_deg.to_radians(), lon_deg.to_radians());
    let n = A / (1.0 - e2 * p.sin().powi(2)).sqrt();
    [
        (n + h) * p.cos() * l.cos(),
        (n + h) * p.cos() * l.sin(),
        (n * (1.0 - e2) + h) * p.sin(),
    ]
}

/// Eqs. 11–12 (λ with atan2: eq. 12's atan(y/x) loses the quadrant).
fn eq11(p: V) -> (f64, f64) {
    let b = A * (1.0 - 1.0 / INV_F);
    let e2 = (A * A - b * b) / (A * A);
    let s = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let u = (A * p[2] / (b * s)).atan();
    let phi = ((p[2] + (A * A - b * b) / (b * b) * b * u.sin().powi(3))
        / (s - e2 * A * u.cos().powi(3)))
    .atan();
    (phi.to_degrees(), p[1].atan2(p[0]).to_degrees())
}

struct Paper {
    pc: V,
    ph: V,
    e3h: V,
    e1c: V,
    e2c: V,
    e3c: V,
}

fn paper(cam: (f64, f64, f64), target: (f64, f64, f64)) -> Paper {
    let pc = eq6(cam.0, cam.1, cam.2);
    let ph = eq6(target.0, target.1, target.2);
    // Eq. 7: ψ of P_H from its ECEF position.
    let psi = (ph[2] / (ph[0] * ph[0] + ph[1] * ph[1]).sqrt()).atan();
    let lam = target.1.to_radians();
    // Eqs. 3–5.
    let e1h = [-lam.sin(), lam.cos(), 0.0];
    let e2h = [-psi.sin() * lam.cos(), -psi.sin() * lam.sin(), psi.cos()];
    let e3h = [psi.cos() * lam.cos(), psi.cos() * lam.sin(), psi.sin()];
    assert!(dot(e1h, e2h).abs() < 1e-15 && dot(cross(e1h, e2h), e3h) > 0.999_999_999);
    // Eqs. 15–17 with n = P_C P_H, k = e3^H.
    let n = sub(ph, pc);
    let e3c = unit(n);
    let e1c = unit(cross(e3h, n));
    let e2c = cross(e3c, e1c);
    Paper {
        pc,
        ph,
        e3h,
        e1c,
        e2c,
        e3c,
    }
}

impl Paper {
    /// Pixel → (φ, λ): r^C from the pixel (eq. 13), eq. 18 without its
    /// erratum (−T), eqs. 8–10, 11–12. With the equations' reading e1 = −x, e2 = −y,
    /// the OpenCV ray (x′, y′, 1) has paper components (−x′, −y′, 1).
    fn locate(&self, lens: &Lens, u: f64, v: f64) -> Option<(f64, f64)> {
        let (x, y) = ((u - lens.cx) / lens.fx, (v - lens.cy) / lens.fy);
        let rc = unit([-x, -y, 1.0]);
        // Eq. 18 (r = r^C R): rows of R are e1, e2, e3.
        let r: V = std::array::from_fn(|i| {
            rc[0] * self.e1c[i] + rc[1] * self.e2c[i] + rc[2] * self.e3c[i]
        });
        let big_h = dot(sub(self.pc, self.ph), self.e3h); // eq. 8
        let h = dot(r, self.e3h); // eq. 9
        if h >= 0.0 {
            return None;
        }
        let pr = sub(self.pc, scale(r, big_h / h)); // eq. 10
        Some(eq11(pr))
    }
}

fn gdynia_paper_camera(roll_deg: f64) -> Camera {
    Camera::new(&CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 1920,
            height: 1080,
            fx: 2201.123,
            fy: 2197.456,
            cx: 961.3,
            cy: 538.7,
            skew: 0.0,
            distortion: Distortion::NONE,
        },
        pose: Pose {
            camera: Geodetic::new(54.5330, 18.5630, 73.0),
            attitude: Attitude::TwoPoint {
                target: Geodetic::new(54.5420, 18.5900, 31.4),
                roll_deg,
            },
        },
        surface: SurfaceConfig {
            model: SurfaceModel::Plane,
            height_m: None,
            normal: Normal::Geocentric,
            refraction: 0.0,
        },
    })
    .expect("valid")
}

#[test]
fn core_plane_geocentric_two_point_is_the_papers_method() {
    let cam = gdynia_paper_camera(0.0);
    let p = paper((54.5330, 18.5630, 73.0), (54.5420, 18.5900, 31.4));
    // The camera axes: paper e1 = −x, e2 = −y, e3 = z.
    let r = cam.rotation();
    for i in 0..3 {
        support::assert_near("e1 = -x", p.e1c[i], -r.x_axis[i], 1e-15);
        support::assert_near("e2 = -y", p.e2c[i], -r.y_axis[i], 1e-15);
        support::assert_near("e3 = z", p.e3c[i], r.z_axis[i], 1e-15);
    }
    let mut n = 0;
    for v in (0..1080).step_by(60) {
        for u in (0..1920).step_by(120) {
            let (u, v) = (f64::from(u) + 0.25, f64::from(v) + 0.75);
            match (p.locate(cam.lens(), u, v), cam.locate(u, v)) {
                (Some((lat, lon)), Ok(fix)) => {
                    let d = support::ground_distance_m(lat, lon, fix.lat_deg, fix.lon_deg);
                    assert!(
                        d <= 1e-3,
                        "({u}, {v}): paper ({lat}, {lon}) vs core ({}, {}) differ by {d} m",
                        fix.lat_deg,
                        fix.lon_deg
                    );
                    n += 1;
                }
                (None, Err(LocateError::AboveHorizon)) => {}
                (a, b) => panic!("({u}, {v}): paper {a:?}, core {b:?}"),
            }
        }
    }
    assert!(n > 100, "only {n} sea pixels compared");
    // The principal point sees P_H itself.
    let fix = cam.locate(961.3, 538.7).expect("sea");
    assert!(support::ground_distance_m(fix.lat_deg, fix.lon_deg, 54.5420, 18.5900) < 1e-6);
}

#[test]
fn paper_text_axes_are_contradicted_by_its_equations() {
    // Erratum: the text calls e1 "up" and e2 "left"; eqs. 15–17 give e1 = unit(k × n),
    // which for a camera looking down-range points to the camera's LEFT, horizontally.
    let p = paper((54.5330, 18.5630, 73.0), (54.5420, 18.5900, 31.4));
    assert!(dot(p.e1c, p.e3h).abs() < 1e-12, "e1 is horizontal, not up");
    // e2 = e3 × e1 points up (toward e3^H) for a camera looking down.
    assert!(dot(p.e2c, p.e3h) > 0.99);
}

#[test]
fn roll_turns_the_x_axis_down() {
    let level = gdynia_paper_camera(0.0);
    let rolled = gdynia_paper_camera(5.0);
    let up = Enu::new(
        &Ellipsoid::WGS84,
        Geodetic::new(54.5330, 18.5630, 73.0),
        Normal::Geodetic,
    )
    .up();
    assert!(rolled.rotation().x_axis.dot(up) < level.rotation().x_axis.dot(up) - 0.08);
}
