/*
 * shorefix C example: build a two-point camera, locate pixels, project
 * points, convert coordinates, and handle every status the calls can return.
 *
 * Output is one line per result (numbers with 17 significant digits), the
 * format that scripts/test-ffi.sh compares with the Rust core's answers
 * (crates/shorefix-ffi/examples/reference.rs) to 1e-9.
 *
 * Build: see README.md (make, or cmake).
 */
#include <stdio.h>
#include <stdlib.h>

#include "shorefix.h"

/* The header's layout constants are the library's (checked again at run
 * time with sf_camera_size(): a header from another version fails there). */
_Static_assert(sizeof(SfCamera) == SF_CAMERA_SIZE, "SfCamera size");
_Static_assert(_Alignof(SfCamera) == SF_CAMERA_ALIGN, "SfCamera alignment");

/* Gdynia-like: camera on the shore 73 m above WGS84, aimed at a point on the
 * water (31.4 m: the sea surface there is ~31 m above the ellipsoid). */
static SfStatus gdynia(SfCameraConfig *c)
{
    SfStatus s = sf_camera_config_default(c);
    if (s != SF_STATUS_OK)
        return s;
    c->lens.width = 1920;
    c->lens.height = 1080;
    c->lens.fx = 2201.5;
    c->lens.fy = 2198.25;
    c->lens.cx = 961.25;
    c->lens.cy = 538.75;
    /* OpenCV order: k1 k2 p1 p2 k3 (k4 k5 k6 stay 0). */
    c->lens.distortion[0] = -0.12;
    c->lens.distortion[1] = 0.03;
    c->lens.distortion[2] = 1e-4;
    c->lens.distortion[3] = -2e-4;
    c->pose.kind = SF_POSE_KIND_TWO_POINT;
    c->pose.camera = (SfGeodetic){.lat_deg = 54.5330, .lon_deg = 18.5630, .h_m = 73.0};
    c->pose.target = (SfGeodetic){.lat_deg = 54.5420, .lon_deg = 18.5900, .h_m = 31.4};
    c->surface.refraction = 0.13; /* standard terrestrial refraction */
    return SF_STATUS_OK;
}

static const SfPixel PIXELS[] = {
    {961.25, 538.75}, {100.5, 1000.25}, {1800.75, 700.5}, {960.0, 620.0},
    {0.0, 1079.0},    {1919.0, 1079.0}, {480.5, 560.25},  {960.0, 10.0},
};
#define N_PIXELS (sizeof PIXELS / sizeof PIXELS[0])

/* The input 1-sigma of the uncertainty lines: pixel (px), attitude (deg),
 * camera height and water level (m). */
static const SfSigmas SIGMAS = {
    .px = 0.5, .yaw_deg = 0.011, .pitch_deg = 0.023, .roll_deg = 0.037,
    .camera_h_m = 0.13, .water_m = 0.29,
};

static const SfGeodetic POINTS[] = {
    {54.5420, 18.5900, 31.4}, {54.5400, 18.5800, 31.4}, {54.5500, 18.6100, 31.4},
    {54.5250, 18.5400, 31.4}, /* behind the camera */
    {54.5330, 18.6000, 31.4}, /* in front, but outside the image */
    {54.5420, 18.5900, 1.0e8}, /* no refracted ray reaches it */
};
#define N_POINTS (sizeof POINTS / sizeof POINTS[0])

/* Prints the outcome of one sf_locate; 0 if the status was expected. */
static int print_fix(const SfPixel *p, SfStatus s, const SfFix *f)
{
    switch (s) {
    case SF_STATUS_OK:
        printf("locate %.17g %.17g ok %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g "
               "%.17g\n",
               p->u, p->v, f->lat_deg, f->lon_deg, f->h_m, f->range_m, f->east_m, f->north_m,
               f->footprint_along_m, f->footprint_cross_m, f->d_east_d_level,
               f->d_north_d_level);
        return 0;
    case SF_STATUS_ABOVE_HORIZON:  /* sky: the ray never reaches the water */
    case SF_STATUS_NO_CONVERGENCE: /* lens inverse or crossing failed: no answer */
    case SF_STATUS_INVALID_INPUT:  /* NaN/infinite pixel */
        printf("locate %.17g %.17g %s\n", p->u, p->v, sf_status_str(s));
        return 0;
    default: /* a call error: NULL, misaligned, uninitialized camera */
        fprintf(stderr, "sf_locate: %s\n", sf_status_str(s));
        return 1;
    }
}

/* Prints the outcome of one sf_locate_with_uncertainty; 0 if expected. */
static int print_uncertainty(const SfPixel *p, SfStatus s, const SfUncertainty *e)
{
    switch (s) {
    case SF_STATUS_OK:
        printf("uncertainty %.17g %.17g ok %.17g %.17g %.17g %.17g %.17g %.17g\n", p->u, p->v,
               e->sigma_along_m, e->sigma_cross_m, e->covariance_en[0][0],
               e->covariance_en[0][1], e->covariance_en[1][0], e->covariance_en[1][1]);
        return 0;
    case SF_STATUS_ABOVE_HORIZON:
    case SF_STATUS_NO_CONVERGENCE: /* also: a perturbed ray misses the water */
    case SF_STATUS_INVALID_INPUT:
        printf("uncertainty %.17g %.17g %s\n", p->u, p->v, sf_status_str(s));
        return 0;
    default: /* a call error, or a sigma that is not finite or negative */
        fprintf(stderr, "sf_locate_with_uncertainty: %s\n", sf_status_str(s));
        return 1;
    }
}

static int print_pixel(const SfGeodetic *g, SfStatus s, const SfPixel *px)
{
    switch (s) {
    case SF_STATUS_OK:
    case SF_STATUS_OUTSIDE_IMAGE: /* the pixel is still written */
        printf("project %.17g %.17g %.17g %s %.17g %.17g\n", g->lat_deg, g->lon_deg, g->h_m,
               sf_status_str(s), px->u, px->v);
        return 0;
    case SF_STATUS_BEHIND_CAMERA:
    case SF_STATUS_NO_CONVERGENCE:
    case SF_STATUS_INVALID_INPUT:
        printf("project %.17g %.17g %.17g %s\n", g->lat_deg, g->lon_deg, g->h_m,
               sf_status_str(s));
        return 0;
    default:
        fprintf(stderr, "sf_project: %s\n", sf_status_str(s));
        return 1;
    }
}

/* An invalid description: the status names the field. */
static int show_invalid(const SfCameraConfig *c)
{
    SfCamera cam;
    SfStatus s = sf_camera_init(&cam, c);
    const char *field = sf_status_field(s);
    if (s == SF_STATUS_OK || field == NULL) {
        fprintf(stderr, "expected a description error, got %s\n", sf_status_str(s));
        return 1;
    }
    printf("invalid %s | %s\n", field, sf_status_str(s));
    return 0;
}

int main(void)
{
    int bad = 0;
    printf("version %s\n", sf_version());
    if (sf_camera_size() != sizeof(SfCamera)) {
        fprintf(stderr, "header and library disagree on sizeof(SfCamera)\n");
        return 1;
    }

    SfCameraConfig config;
    SfStatus s = gdynia(&config);
    SfCamera camera; /* caller-owned: no allocation anywhere */
    if (s == SF_STATUS_OK)
        s = sf_camera_init(&camera, &config);
    if (s != SF_STATUS_OK) {
        const char *field = sf_status_field(s);
        fprintf(stderr, "camera: %s (field %s)\n", sf_status_str(s), field ? field : "-");
        return 1;
    }
    printf("camera %s\n", sf_status_str(s));

    for (size_t i = 0; i < N_PIXELS; i++) {
        SfFix fix;
        s = sf_locate(&camera, PIXELS[i].u, PIXELS[i].v, &fix);
        bad |= print_fix(&PIXELS[i], s, &fix);
    }

    /* The same pixels in one call: per-pixel statuses, fixes where ok. */
    SfFix fixes[N_PIXELS];
    SfStatus statuses[N_PIXELS];
    s = sf_locate_batch(&camera, PIXELS, N_PIXELS, fixes, N_PIXELS, statuses, N_PIXELS);
    if (s != SF_STATUS_OK) {
        fprintf(stderr, "sf_locate_batch: %s\n", sf_status_str(s));
        return 1;
    }
    size_t ok = 0;
    for (size_t i = 0; i < N_PIXELS; i++) {
        SfFix one;
        SfStatus s1 = sf_locate(&camera, PIXELS[i].u, PIXELS[i].v, &one);
        if (s1 != statuses[i] ||
            (s1 == SF_STATUS_OK && (one.lat_deg != fixes[i].lat_deg ||
                                    one.lon_deg != fixes[i].lon_deg))) {
            fprintf(stderr, "batch and single disagree at pixel %zu\n", i);
            bad = 1;
        }
        ok += statuses[i] == SF_STATUS_OK;
    }
    printf("batch locate %zu ok %zu\n", (size_t)N_PIXELS, ok);

    /* The 1-sigma error ellipse of each fix, one at a time and in a batch. */
    SfUncertainty uncs[N_PIXELS];
    for (size_t i = 0; i < N_PIXELS; i++) {
        SfFix f, one;
        s = sf_locate_with_uncertainty(&camera, PIXELS[i].u, PIXELS[i].v, &SIGMAS, &f, &uncs[i]);
        bad |= print_uncertainty(&PIXELS[i], s, &uncs[i]);
        if (s == SF_STATUS_OK && (sf_locate(&camera, PIXELS[i].u, PIXELS[i].v, &one) != s ||
                                  one.lat_deg != f.lat_deg || one.lon_deg != f.lon_deg)) {
            fprintf(stderr, "the fix with uncertainty is not sf_locate's at pixel %zu\n", i);
            bad = 1;
        }
    }
    SfUncertainty ubatch[N_PIXELS];
    s = sf_locate_with_uncertainty_batch(&camera, &SIGMAS, PIXELS, N_PIXELS, fixes, N_PIXELS,
                                         ubatch, N_PIXELS, statuses, N_PIXELS);
    if (s != SF_STATUS_OK) {
        fprintf(stderr, "sf_locate_with_uncertainty_batch: %s\n", sf_status_str(s));
        return 1;
    }
    ok = 0;
    for (size_t i = 0; i < N_PIXELS; i++) {
        if (statuses[i] == SF_STATUS_OK) {
            ok++;
            if (ubatch[i].sigma_along_m != uncs[i].sigma_along_m ||
                ubatch[i].covariance_en[0][1] != uncs[i].covariance_en[0][1]) {
                fprintf(stderr, "uncertainty batch and single disagree at pixel %zu\n", i);
                bad = 1;
            }
        }
    }
    printf("batch uncertainty %zu ok %zu\n", (size_t)N_PIXELS, ok);

    for (size_t i = 0; i < N_POINTS; i++) {
        SfPixel px;
        s = sf_project(&camera, POINTS[i].lat_deg, POINTS[i].lon_deg, POINTS[i].h_m, &px);
        bad |= print_pixel(&POINTS[i], s, &px);
    }

    SfEcef e;
    SfGeodetic g, b;
    s = sf_geodetic_to_ecef(&config.ellipsoid, 54.5330, 18.5630, 73.0, &e);
    if (s == SF_STATUS_OK)
        s = sf_ecef_to_geodetic(&config.ellipsoid, e.x_m, e.y_m, e.z_m, &g);
    if (s == SF_STATUS_OK)
        s = sf_ecef_to_geodetic_bowring_1976(&config.ellipsoid, e.x_m, e.y_m, e.z_m, &b);
    if (s != SF_STATUS_OK) {
        fprintf(stderr, "geodesy: %s\n", sf_status_str(s));
        return 1;
    }
    printf("ecef %.17g %.17g %.17g %.17g %.17g %.17g\n", 54.5330, 18.5630, 73.0, e.x_m, e.y_m,
           e.z_m);
    printf("geodetic %.17g %.17g %.17g\n", g.lat_deg, g.lon_deg, g.h_m);
    printf("bowring %.17g %.17g %.17g\n", b.lat_deg, b.lon_deg, b.h_m);

    SfCameraConfig wrong = config;
    wrong.lens.fx = 0.0;
    bad |= show_invalid(&wrong);
    wrong = config;
    wrong.pose.target.h_m = 80.0;
    bad |= show_invalid(&wrong);
    return bad ? EXIT_FAILURE : EXIT_SUCCESS;
}
