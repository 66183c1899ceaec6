/*
 * Provokes every status the shorefix C ABI can return, from C, and checks
 * that outputs are written only where the documentation says.
 *
 *   status_test [FIXTURES]
 *
 * FIXTURES is a folder written by `cargo run -p shorefix-ffi --example
 * lut_fixtures -- FIXTURES` (good.exr and one broken map per sf_lut_open
 * fault, and levels.exr, a layered map at three water levels); without it
 * the lookup-map statuses are not provoked and reported as skipped (the
 * CMake ctest runs it so).
 *
 * Every SF_STATUS_* constant of include/shorefix.h must be provoked at least
 * once, except SF_STATUS_INVALID_CONFIG (documented as not returned by this
 * library: every description error of the core has its own code). Prints
 * "status_test: N passed, M failed" and exits non-zero on any failure.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "shorefix.h"

static int passed, failed;
static uint32_t seen[128];
static size_t n_seen;

static void note(SfStatus s)
{
    for (size_t i = 0; i < n_seen; i++)
        if (seen[i] == s)
            return;
    if (n_seen < sizeof seen / sizeof seen[0])
        seen[n_seen++] = s;
}

static void check(int ok, const char *what)
{
    if (ok) {
        passed++;
    } else {
        failed++;
        printf("FAIL %s\n", what);
    }
}

static void expect(SfStatus got, SfStatus want, const char *what)
{
    note(got);
    if (got != want) {
        failed++;
        printf("FAIL %s: got %u (%s), want %u (%s)\n", what, (unsigned)got, sf_status_str(got),
               (unsigned)want, sf_status_str(want));
    } else {
        passed++;
    }
}

static void base(SfCameraConfig *c)
{
    sf_camera_config_default(c);
    c->lens.width = 1920;
    c->lens.height = 1080;
    c->lens.fx = 2201.5;
    c->lens.fy = 2198.25;
    c->lens.cx = 961.25;
    c->lens.cy = 538.75;
    c->lens.distortion[0] = -0.12;
    c->lens.distortion[1] = 0.03;
    c->pose.camera = (SfGeodetic){54.5330, 18.5630, 73.0};
    c->pose.target = (SfGeodetic){54.5420, 18.5900, 31.4};
    c->surface.refraction = 0.13;
}

/* One description fault per invalid-description status, and the field it names. */
struct fault {
    const char *name;
    SfStatus want;
    const char *field;
};

static void apply(int i, SfCameraConfig *c)
{
    switch (i) {
    case 0: c->ellipsoid.a_m = NAN; break;
    case 1: c->ellipsoid.a_m = -1.0; break;
    case 2: c->ellipsoid.inv_f = INFINITY; break;
    case 3: c->ellipsoid.inv_f = 0.5; break;
    case 4: c->lens.width = 0; break;
    case 5: c->lens.height = 0; break;
    case 6: c->lens.fx = NAN; break;
    case 7: c->lens.fx = 0.0; break;
    case 8: c->lens.fy = INFINITY; break;
    case 9: c->lens.fy = -1.0; break;
    case 10: c->lens.cx = NAN; break;
    case 11: c->lens.cy = NAN; break;
    case 12: c->lens.skew = NAN; break;
    case 13: c->lens.distortion[7] = NAN; break;
    case 14: c->pose.kind = 0; break;
    case 15: c->pose.camera.lat_deg = NAN; break;
    case 16: c->pose.camera.lat_deg = 91.0; break;
    case 17: c->pose.camera.lon_deg = INFINITY; break;
    case 18: c->pose.camera.h_m = NAN; break;
    case 19: c->surface.height_given = 1; c->surface.height_m = 80.0; break;
    case 20: c->pose.kind = SF_POSE_KIND_EXPLICIT; c->pose.pitch_deg = -1.0; break;
    case 21: c->pose.kind = SF_POSE_KIND_EXPLICIT; c->pose.yaw_deg = 63.0; break;
    case 22:
        c->pose.kind = SF_POSE_KIND_EXPLICIT;
        c->pose.yaw_deg = 63.0;
        c->pose.pitch_deg = 91.0;
        break;
    case 23: c->pose.roll_deg = NAN; break;
    case 24: c->pose.target.lat_deg = NAN; break;
    case 25: c->pose.target.lat_deg = -91.0; break;
    case 26: c->pose.target.lon_deg = NAN; break;
    case 27: c->pose.target.h_m = NAN; break;
    case 28: c->pose.target.h_m = 80.0; break;
    case 29: c->pose.target = c->pose.camera; break;
    case 30:
        c->pose.target.lat_deg = c->pose.camera.lat_deg;
        c->pose.target.lon_deg = c->pose.camera.lon_deg;
        break;
    case 31: c->surface.model = 7; break;
    case 32: c->surface.normal = 0; break;
    case 33: c->surface.height_given = 2; break;
    case 34: c->surface.height_given = 1; c->surface.height_m = NAN; break;
    case 35: c->surface.refraction = NAN; break;
    case 36: c->surface.refraction = 1.0; break;
    case 37: c->surface.model = SF_SURFACE_MODEL_PLANE; break;
    case 38: c->pose.camera.lon_deg = 1e20; break;
    case 39: c->pose.camera.h_m = 100001.0; break;
    case 40:
        c->pose.kind = SF_POSE_KIND_EXPLICIT;
        c->pose.yaw_deg = 1e300;
        c->pose.pitch_deg = -1.0;
        break;
    case 41: c->pose.roll_deg = 361.0; break;
    case 42: c->pose.target.lon_deg = -400.0; break;
    case 43: c->pose.target.h_m = -1e20; break;
    case 44: c->surface.height_given = 1; c->surface.height_m = -1e6; break;
    case 45: c->ellipsoid.inv_f = 10.0; c->surface.refraction = 0.9; break;
    case 46: c->lens.width = 65537; break;
    case 47: c->lens.height = 1000000000; break;
    case 48: c->ellipsoid.a_m = 2.468e-265; break;
    case 49:
        c->pose.kind = SF_POSE_KIND_EXPLICIT;
        c->pose.yaw_deg = 63.0;
        c->pose.pitch_deg = -1.2;
        break;
    default: break;
    }
}

static const struct fault FAULTS[] = {
    {"a nan", SF_STATUS_ELLIPSOID_A_NOT_FINITE, "ellipsoid.a"},
    {"a negative", SF_STATUS_ELLIPSOID_A_NOT_POSITIVE, "ellipsoid.a"},
    {"inv_f inf", SF_STATUS_ELLIPSOID_INV_F_NOT_FINITE, "ellipsoid.inv_f"},
    {"inv_f 0.5", SF_STATUS_ELLIPSOID_INV_F_OUT_OF_RANGE, "ellipsoid.inv_f"},
    {"width 0", SF_STATUS_CAMERA_WIDTH_NOT_POSITIVE, "camera.width"},
    {"height 0", SF_STATUS_CAMERA_HEIGHT_NOT_POSITIVE, "camera.height"},
    {"fx nan", SF_STATUS_CAMERA_FX_NOT_FINITE, "camera.fx"},
    {"fx 0", SF_STATUS_CAMERA_FX_NOT_POSITIVE, "camera.fx"},
    {"fy inf", SF_STATUS_CAMERA_FY_NOT_FINITE, "camera.fy"},
    {"fy negative", SF_STATUS_CAMERA_FY_NOT_POSITIVE, "camera.fy"},
    {"cx nan", SF_STATUS_CAMERA_CX_NOT_FINITE, "camera.cx"},
    {"cy nan", SF_STATUS_CAMERA_CY_NOT_FINITE, "camera.cy"},
    {"skew nan", SF_STATUS_CAMERA_SKEW_NOT_FINITE, "camera.skew"},
    {"k6 nan", SF_STATUS_CAMERA_DISTORTION_NOT_FINITE, "camera.distortion"},
    {"pose kind 0", SF_STATUS_POSE_KIND_INVALID, "pose.kind"},
    {"camera lat nan", SF_STATUS_POSE_CAMERA_LAT_NOT_FINITE, "pose.camera.lat"},
    {"camera lat 91", SF_STATUS_POSE_CAMERA_LAT_OUT_OF_RANGE, "pose.camera.lat"},
    {"camera lon inf", SF_STATUS_POSE_CAMERA_LON_NOT_FINITE, "pose.camera.lon"},
    {"camera h nan", SF_STATUS_POSE_CAMERA_H_NOT_FINITE, "pose.camera.h"},
    {"water above camera", SF_STATUS_POSE_CAMERA_H_NOT_ABOVE_SURFACE, "pose.camera.h"},
    {"yaw nan", SF_STATUS_POSE_YAW_NOT_FINITE, "pose.yaw"},
    {"pitch nan", SF_STATUS_POSE_PITCH_NOT_FINITE, "pose.pitch"},
    {"pitch 91", SF_STATUS_POSE_PITCH_OUT_OF_RANGE, "pose.pitch"},
    {"roll nan", SF_STATUS_POSE_ROLL_NOT_FINITE, "pose.roll"},
    {"target lat nan", SF_STATUS_POSE_TARGET_LAT_NOT_FINITE, "pose.target.lat"},
    {"target lat -91", SF_STATUS_POSE_TARGET_LAT_OUT_OF_RANGE, "pose.target.lat"},
    {"target lon nan", SF_STATUS_POSE_TARGET_LON_NOT_FINITE, "pose.target.lon"},
    {"target h nan", SF_STATUS_POSE_TARGET_H_NOT_FINITE, "pose.target.h"},
    {"target above camera", SF_STATUS_POSE_TARGET_H_NOT_BELOW_CAMERA, "pose.target.h"},
    {"target at camera", SF_STATUS_POSE_TARGET_AT_CAMERA, "pose.target"},
    {"straight down", SF_STATUS_POSE_TARGET_LOOKS_STRAIGHT_DOWN, "pose.target"},
    {"model 7", SF_STATUS_SURFACE_MODEL_INVALID, "surface.model"},
    {"normal 0", SF_STATUS_SURFACE_NORMAL_INVALID, "surface.normal"},
    {"height_given 2", SF_STATUS_SURFACE_HEIGHT_GIVEN_INVALID, "surface.height_given"},
    {"height nan", SF_STATUS_SURFACE_HEIGHT_NOT_FINITE, "surface.height"},
    {"refraction nan", SF_STATUS_SURFACE_REFRACTION_NOT_FINITE, "surface.refraction"},
    {"refraction 1", SF_STATUS_SURFACE_REFRACTION_OUT_OF_RANGE, "surface.refraction"},
    {"plane with refraction", SF_STATUS_SURFACE_REFRACTION_NEEDS_ELLIPSOID, "surface.refraction"},
    {"camera lon 1e20", SF_STATUS_POSE_CAMERA_LON_OUT_OF_RANGE, "pose.camera.lon"},
    {"camera h 100001", SF_STATUS_POSE_CAMERA_H_OUT_OF_RANGE, "pose.camera.h"},
    {"yaw 1e300", SF_STATUS_POSE_YAW_OUT_OF_RANGE, "pose.yaw"},
    {"roll 361", SF_STATUS_POSE_ROLL_OUT_OF_RANGE, "pose.roll"},
    {"target lon -400", SF_STATUS_POSE_TARGET_LON_OUT_OF_RANGE, "pose.target.lon"},
    {"target h -1e20", SF_STATUS_POSE_TARGET_H_OUT_OF_RANGE, "pose.target.h"},
    {"height -1e6", SF_STATUS_SURFACE_HEIGHT_OUT_OF_RANGE, "surface.height"},
    {"refraction 0.9 on f = 0.1", SF_STATUS_SURFACE_REFRACTION_ABOVE_FLATTENING_BOUND, "surface.refraction"},
    {"width 65537", SF_STATUS_CAMERA_WIDTH_OUT_OF_RANGE, "camera.width"},
    {"height 1e9", SF_STATUS_CAMERA_HEIGHT_OUT_OF_RANGE, "camera.height"},
    {"a 1e-265", SF_STATUS_ELLIPSOID_A_OUT_OF_RANGE, "ellipsoid.a"},
    {"explicit pose without height", SF_STATUS_SURFACE_HEIGHT_MISSING, "surface.height"},
};

/* Every status of the header. */
static const SfStatus ALL[] = {
    SF_STATUS_OK, SF_STATUS_ABOVE_HORIZON, SF_STATUS_BEHIND_CAMERA, SF_STATUS_OUTSIDE_IMAGE,
    SF_STATUS_NO_CONVERGENCE, SF_STATUS_INVALID_INPUT, SF_STATUS_NO_INTERSECTION,
    SF_STATUS_NULL_POINTER,
    SF_STATUS_BAD_LENGTH, SF_STATUS_MISALIGNED, SF_STATUS_CAMERA_NOT_INITIALIZED,
    SF_STATUS_ELLIPSOID_A_NOT_FINITE, SF_STATUS_ELLIPSOID_A_NOT_POSITIVE,
    SF_STATUS_ELLIPSOID_INV_F_NOT_FINITE, SF_STATUS_ELLIPSOID_INV_F_OUT_OF_RANGE,
    SF_STATUS_CAMERA_WIDTH_NOT_POSITIVE, SF_STATUS_CAMERA_HEIGHT_NOT_POSITIVE,
    SF_STATUS_CAMERA_FX_NOT_FINITE, SF_STATUS_CAMERA_FX_NOT_POSITIVE,
    SF_STATUS_CAMERA_FY_NOT_FINITE, SF_STATUS_CAMERA_FY_NOT_POSITIVE,
    SF_STATUS_CAMERA_CX_NOT_FINITE, SF_STATUS_CAMERA_CY_NOT_FINITE,
    SF_STATUS_CAMERA_SKEW_NOT_FINITE, SF_STATUS_CAMERA_DISTORTION_NOT_FINITE,
    SF_STATUS_POSE_KIND_INVALID, SF_STATUS_POSE_CAMERA_LAT_NOT_FINITE,
    SF_STATUS_POSE_CAMERA_LAT_OUT_OF_RANGE, SF_STATUS_POSE_CAMERA_LON_NOT_FINITE,
    SF_STATUS_POSE_CAMERA_H_NOT_FINITE, SF_STATUS_POSE_CAMERA_H_NOT_ABOVE_SURFACE,
    SF_STATUS_POSE_YAW_NOT_FINITE, SF_STATUS_POSE_PITCH_NOT_FINITE,
    SF_STATUS_POSE_PITCH_OUT_OF_RANGE, SF_STATUS_POSE_ROLL_NOT_FINITE,
    SF_STATUS_POSE_TARGET_LAT_NOT_FINITE, SF_STATUS_POSE_TARGET_LAT_OUT_OF_RANGE,
    SF_STATUS_POSE_TARGET_LON_NOT_FINITE, SF_STATUS_POSE_TARGET_H_NOT_FINITE,
    SF_STATUS_POSE_TARGET_H_NOT_BELOW_CAMERA, SF_STATUS_POSE_TARGET_AT_CAMERA,
    SF_STATUS_POSE_TARGET_LOOKS_STRAIGHT_DOWN, SF_STATUS_SURFACE_MODEL_INVALID,
    SF_STATUS_SURFACE_NORMAL_INVALID, SF_STATUS_SURFACE_HEIGHT_GIVEN_INVALID,
    SF_STATUS_SURFACE_HEIGHT_NOT_FINITE, SF_STATUS_SURFACE_REFRACTION_NOT_FINITE,
    SF_STATUS_SURFACE_REFRACTION_OUT_OF_RANGE, SF_STATUS_SURFACE_REFRACTION_NEEDS_ELLIPSOID,
    SF_STATUS_POSE_CAMERA_LON_OUT_OF_RANGE, SF_STATUS_POSE_CAMERA_H_OUT_OF_RANGE,
    SF_STATUS_POSE_YAW_OUT_OF_RANGE, SF_STATUS_POSE_ROLL_OUT_OF_RANGE,
    SF_STATUS_POSE_TARGET_LON_OUT_OF_RANGE, SF_STATUS_POSE_TARGET_H_OUT_OF_RANGE,
    SF_STATUS_SURFACE_HEIGHT_OUT_OF_RANGE, SF_STATUS_SURFACE_REFRACTION_ABOVE_FLATTENING_BOUND,
    SF_STATUS_CAMERA_WIDTH_OUT_OF_RANGE, SF_STATUS_CAMERA_HEIGHT_OUT_OF_RANGE,
    SF_STATUS_ELLIPSOID_A_OUT_OF_RANGE,
    SF_STATUS_UNCERTAINTY_SIGMA_PX_NOT_FINITE, SF_STATUS_UNCERTAINTY_SIGMA_PX_NEGATIVE,
    SF_STATUS_UNCERTAINTY_SIGMA_YAW_NOT_FINITE, SF_STATUS_UNCERTAINTY_SIGMA_YAW_NEGATIVE,
    SF_STATUS_UNCERTAINTY_SIGMA_PITCH_NOT_FINITE, SF_STATUS_UNCERTAINTY_SIGMA_PITCH_NEGATIVE,
    SF_STATUS_UNCERTAINTY_SIGMA_ROLL_NOT_FINITE, SF_STATUS_UNCERTAINTY_SIGMA_ROLL_NEGATIVE,
    SF_STATUS_UNCERTAINTY_SIGMA_CAMERA_H_NOT_FINITE, SF_STATUS_UNCERTAINTY_SIGMA_CAMERA_H_NEGATIVE,
    SF_STATUS_UNCERTAINTY_SIGMA_WATER_NOT_FINITE, SF_STATUS_UNCERTAINTY_SIGMA_WATER_NEGATIVE,
    SF_STATUS_SURFACE_HEIGHT_MISSING, SF_STATUS_INVALID_CONFIG,
    SF_STATUS_LUT_IO, SF_STATUS_LUT_FORMAT, SF_STATUS_LUT_CHANNELS, SF_STATUS_LUT_SIZE,
    SF_STATUS_LUT_ATTRIBUTE, SF_STATUS_LUT_COMPRESSION, SF_STATUS_LUT_CAMERA,
    SF_STATUS_LUT_PATH_NOT_UTF8, SF_STATUS_LEVEL_OUT_OF_RANGE, SF_STATUS_CAMERA_FILE,
};

static int untouched(const void *p, size_t n, unsigned char byte)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        if (b[i] != byte)
            return 0;
    return 1;
}

static int is_lut_status(SfStatus s)
{
    return s == SF_STATUS_NO_INTERSECTION || s == SF_STATUS_LEVEL_OUT_OF_RANGE ||
           (s >= 4300 && s < 4400);
}

/* sigma faults: the field of SfSigmas, the status, the field name. */
struct sigma_fault {
    size_t offset;
    double value;
    SfStatus want;
    const char *field;
};

#define SIGMA(member, v, st, name) {offsetof(SfSigmas, member), v, st, name}
static const struct sigma_fault SIGMA_FAULTS[] = {
    SIGMA(px, NAN, SF_STATUS_UNCERTAINTY_SIGMA_PX_NOT_FINITE, "uncertainty.sigma_px"),
    SIGMA(px, -0.5, SF_STATUS_UNCERTAINTY_SIGMA_PX_NEGATIVE, "uncertainty.sigma_px"),
    SIGMA(yaw_deg, INFINITY, SF_STATUS_UNCERTAINTY_SIGMA_YAW_NOT_FINITE, "uncertainty.sigma_yaw"),
    SIGMA(yaw_deg, -1e-9, SF_STATUS_UNCERTAINTY_SIGMA_YAW_NEGATIVE, "uncertainty.sigma_yaw"),
    SIGMA(pitch_deg, NAN, SF_STATUS_UNCERTAINTY_SIGMA_PITCH_NOT_FINITE,
          "uncertainty.sigma_pitch"),
    SIGMA(pitch_deg, -2.0, SF_STATUS_UNCERTAINTY_SIGMA_PITCH_NEGATIVE, "uncertainty.sigma_pitch"),
    SIGMA(roll_deg, -INFINITY, SF_STATUS_UNCERTAINTY_SIGMA_ROLL_NOT_FINITE,
          "uncertainty.sigma_roll"),
    SIGMA(roll_deg, -0.1, SF_STATUS_UNCERTAINTY_SIGMA_ROLL_NEGATIVE, "uncertainty.sigma_roll"),
    SIGMA(camera_h_m, NAN, SF_STATUS_UNCERTAINTY_SIGMA_CAMERA_H_NOT_FINITE,
          "uncertainty.sigma_camera_h"),
    SIGMA(camera_h_m, -0.2, SF_STATUS_UNCERTAINTY_SIGMA_CAMERA_H_NEGATIVE,
          "uncertainty.sigma_camera_h"),
    SIGMA(water_m, INFINITY, SF_STATUS_UNCERTAINTY_SIGMA_WATER_NOT_FINITE,
          "uncertainty.sigma_water"),
    SIGMA(water_m, -0.3, SF_STATUS_UNCERTAINTY_SIGMA_WATER_NEGATIVE, "uncertainty.sigma_water"),
};

static const SfSigmas GOOD_SIGMAS = {0.5, 0.011, 0.023, 0.037, 0.13, 0.29};

/* The uncertainty calls: every sigma fault, pointers, what is written. */
static void uncertainty_tests(const SfCamera *cam, const SfCamera *zero)
{
    SfFix fix;
    SfUncertainty unc;
    char what[160];
    for (size_t i = 0; i < sizeof SIGMA_FAULTS / sizeof SIGMA_FAULTS[0]; i++) {
        SfSigmas sg = GOOD_SIGMAS;
        memcpy((unsigned char *)&sg + SIGMA_FAULTS[i].offset, &SIGMA_FAULTS[i].value,
               sizeof(double));
        memset(&fix, 0xCD, sizeof fix);
        memset(&unc, 0xCD, sizeof unc);
        SfStatus s = sf_locate_with_uncertainty(cam, 960, 900, &sg, &fix, &unc);
        snprintf(what, sizeof what, "sigma fault %s = %g", SIGMA_FAULTS[i].field,
                 SIGMA_FAULTS[i].value);
        expect(s, SIGMA_FAULTS[i].want, what);
        const char *field = sf_status_field(s);
        check(field != NULL && strcmp(field, SIGMA_FAULTS[i].field) == 0, what);
        check(strncmp(sf_status_str(s), SIGMA_FAULTS[i].field, strlen(SIGMA_FAULTS[i].field)) ==
                  0,
              what);
        check(untouched(&fix, sizeof fix, 0xCD) && untouched(&unc, sizeof unc, 0xCD),
              "nothing written for a bad sigma");
    }
    memset(&fix, 0xCD, sizeof fix);
    memset(&unc, 0xCD, sizeof unc);
    expect(sf_locate_with_uncertainty(NULL, 960, 900, &GOOD_SIGMAS, &fix, &unc),
           SF_STATUS_NULL_POINTER, "uncertainty NULL camera");
    expect(sf_locate_with_uncertainty(cam, 960, 900, NULL, &fix, &unc), SF_STATUS_NULL_POINTER,
           "uncertainty NULL sigmas");
    expect(sf_locate_with_uncertainty(cam, 960, 900, &GOOD_SIGMAS, NULL, &unc),
           SF_STATUS_NULL_POINTER, "uncertainty NULL fix");
    expect(sf_locate_with_uncertainty(cam, 960, 900, &GOOD_SIGMAS, &fix, NULL),
           SF_STATUS_NULL_POINTER, "uncertainty NULL uncertainty");
    {
        union {
            SfUncertainty u;
            unsigned char bytes[sizeof(SfUncertainty) + 8];
        } mis;
        expect(sf_locate_with_uncertainty(cam, 960, 900, &GOOD_SIGMAS, &fix,
                                          (SfUncertainty *)(void *)(mis.bytes + 4)),
               SF_STATUS_MISALIGNED, "uncertainty misaligned output");
    }
    expect(sf_locate_with_uncertainty(zero, 960, 900, &GOOD_SIGMAS, &fix, &unc),
           SF_STATUS_CAMERA_NOT_INITIALIZED, "uncertainty zeroed camera");
    expect(sf_locate_with_uncertainty(cam, 960, 10, &GOOD_SIGMAS, &fix, &unc),
           SF_STATUS_ABOVE_HORIZON, "uncertainty sky pixel");
    expect(sf_locate_with_uncertainty(cam, NAN, 900, &GOOD_SIGMAS, &fix, &unc),
           SF_STATUS_INVALID_INPUT, "uncertainty NaN pixel");
    check(untouched(&fix, sizeof fix, 0xCD) && untouched(&unc, sizeof unc, 0xCD),
          "nothing written by a failed uncertainty call");
    expect(sf_locate_with_uncertainty(cam, 960, 900, &GOOD_SIGMAS, &fix, &unc), SF_STATUS_OK,
           "uncertainty water pixel");
    check(unc.sigma_along_m > 0 && unc.sigma_cross_m > 0 &&
              unc.covariance_en[0][1] == unc.covariance_en[1][0],
          "a positive, symmetric ellipse");
    SfSigmas none = {0, 0, 0, 0, 0, 0};
    expect(sf_locate_with_uncertainty(cam, 960, 900, &none, &fix, &unc), SF_STATUS_OK,
           "uncertainty zero sigmas");
    check(unc.sigma_along_m == 0 && unc.covariance_en[1][1] == 0, "zero sigmas, zero ellipse");

    /* batch */
    SfPixel pix[3] = {{960, 900}, {960, 10}, {NAN, 0}};
    SfFix out[3];
    SfUncertainty uo[3];
    SfStatus st[3];
    SfSigmas bad = GOOD_SIGMAS;
    bad.water_m = -1.0;
    memset(out, 0xCD, sizeof out);
    memset(uo, 0xCD, sizeof uo);
    memset(st, 0xCD, sizeof st);
    expect(sf_locate_with_uncertainty_batch(cam, &GOOD_SIGMAS, pix, 0, out, 3, uo, 3, st, 3),
           SF_STATUS_BAD_LENGTH, "uncertainty batch n = 0");
    expect(sf_locate_with_uncertainty_batch(cam, &GOOD_SIGMAS, pix, 3, out, 3, uo, 2, st, 3),
           SF_STATUS_BAD_LENGTH, "uncertainty batch short uncertainties");
    expect(sf_locate_with_uncertainty_batch(cam, &bad, pix, 3, out, 3, uo, 3, st, 3),
           SF_STATUS_UNCERTAINTY_SIGMA_WATER_NEGATIVE, "uncertainty batch bad sigma");
    expect(sf_locate_with_uncertainty_batch(cam, &GOOD_SIGMAS, pix, 3, out, 3, NULL, 3, st, 3),
           SF_STATUS_NULL_POINTER, "uncertainty batch NULL uncertainties");
    check(untouched(out, sizeof out, 0xCD) && untouched(uo, sizeof uo, 0xCD) &&
              untouched(st, sizeof st, 0xCD),
          "nothing written by a refused uncertainty batch");
    expect(sf_locate_with_uncertainty_batch(cam, &GOOD_SIGMAS, pix, 3, out, 3, uo, 3, st, 3),
           SF_STATUS_OK, "uncertainty batch");
    expect(st[0], SF_STATUS_OK, "ubatch [0]");
    expect(st[1], SF_STATUS_ABOVE_HORIZON, "ubatch [1]");
    expect(st[2], SF_STATUS_INVALID_INPUT, "ubatch [2]");
    check(untouched(&uo[1], 2 * sizeof uo[0], 0xCD) && untouched(&out[1], 2 * sizeof out[0], 0xCD),
          "uncertainty batch writes only where ok");
    expect(sf_locate_with_uncertainty(cam, 960, 900, &GOOD_SIGMAS, &fix, &unc), SF_STATUS_OK,
           "uncertainty single for the batch");
    check(memcmp(&uo[0], &unc, sizeof unc) == 0 && memcmp(&out[0], &fix, sizeof fix) == 0,
          "uncertainty batch equals the single call");
}

/* Layered maps: levels.exr holds levels -0.5, 0, 0.5 m (a datum
 * 31.4 m below the ellipsoid: level_h 30.9, 31.4, 31.9). */
static void level_tests(const char *dir)
{
    char path[4096], message[512];
    SfLut *lut = NULL;
    snprintf(path, sizeof path, "%s/levels.exr", dir);
    expect(sf_lut_open(path, message, sizeof message, &lut), SF_STATUS_OK, "open layered map");
    if (lut == NULL)
        return;
    size_t n = 99;
    expect(sf_lut_level_count(lut, &n), SF_STATUS_OK, "level count");
    check(n == 3, "three levels");
    expect(sf_lut_level_count(NULL, &n), SF_STATUS_NULL_POINTER, "level count NULL map");
    expect(sf_lut_level_count(lut, NULL), SF_STATUS_NULL_POINTER, "level count NULL out");
    double lv[5];
    memset(lv, 0xCD, sizeof lv);
    expect(sf_lut_levels(lut, lv, 2), SF_STATUS_BAD_LENGTH, "levels, buffer too short");
    expect(sf_lut_levels(lut, NULL, 3), SF_STATUS_NULL_POINTER, "levels NULL");
    expect(sf_lut_levels(NULL, lv, 3), SF_STATUS_NULL_POINTER, "levels NULL map");
    {
        union {
            double d[4];
            unsigned char bytes[4 * sizeof(double)];
        } mis;
        expect(sf_lut_levels(lut, (double *)(void *)(mis.bytes + 1), 3), SF_STATUS_MISALIGNED,
               "levels misaligned");
    }
    check(untouched(lv, sizeof lv, 0xCD), "levels untouched on failure");
    expect(sf_lut_levels(lut, lv, 5), SF_STATUS_OK, "levels");
    check(lv[0] == -0.5 && lv[1] == 0.0 && lv[2] == 0.5, "levels in the file's convention");
    check(untouched(&lv[3], 2 * sizeof lv[0], 0xCD), "levels writes only n");

    SfLutSample x, lo, hi;
    memset(&x, 0xCD, sizeof x);
    expect(sf_lut_sample_at_level(lut, 96, 100, 0.5000001, &x), SF_STATUS_LEVEL_OUT_OF_RANGE,
           "level above the layers");
    expect(sf_lut_sample_at_level(lut, 96, 100, -0.75, &x), SF_STATUS_LEVEL_OUT_OF_RANGE,
           "level below the layers");
    expect(sf_lut_sample_at_level(lut, 96, 100, 31.4, &x), SF_STATUS_LEVEL_OUT_OF_RANGE,
           "an ellipsoidal height is not a level of this map");
    expect(sf_lut_sample_at_level(lut, 96, 100, NAN, &x), SF_STATUS_INVALID_INPUT, "level NaN");
    expect(sf_lut_sample_at_level(lut, 96, 100, -INFINITY, &x), SF_STATUS_INVALID_INPUT,
           "level -inf");
    expect(sf_lut_sample_at_level(lut, NAN, 100, 0.25, &x), SF_STATUS_INVALID_INPUT,
           "level sample NaN pixel");
    expect(sf_lut_sample_at_level(lut, 96, 2, 0.25, &x), SF_STATUS_NO_INTERSECTION,
           "level sample the sky");
    expect(sf_lut_sample_at_level(lut, 96, 107.6, 0.25, &x), SF_STATUS_OUTSIDE_IMAGE,
           "level sample below the map");
    expect(sf_lut_sample_at_level(NULL, 96, 100, 0.25, &x), SF_STATUS_NULL_POINTER,
           "level sample NULL map");
    expect(sf_lut_sample_at_level(lut, 96, 100, 0.25, NULL), SF_STATUS_NULL_POINTER,
           "level sample NULL out");
    {
        union {
            SfLutSample s;
            unsigned char bytes[sizeof(SfLutSample) + 8];
        } mis;
        expect(sf_lut_sample_at_level(lut, 96, 100, 0.25, (SfLutSample *)(void *)(mis.bytes + 4)),
               SF_STATUS_MISALIGNED, "level sample misaligned out");
    }
    check(untouched(&x, sizeof x, 0xCD), "level sample untouched on failure");
    expect(sf_lut_sample_at_level(lut, 96, 100, -0.5, &lo), SF_STATUS_OK, "sample lowest layer");
    expect(sf_lut_sample_at_level(lut, 96, 100, 0.5, &hi), SF_STATUS_OK, "sample highest layer");
    expect(sf_lut_sample_at_level(lut, 96, 100, 0.25, &x), SF_STATUS_OK, "sample between layers");
    check(fabs(lo.h_m - 30.9) < 1e-6 && fabs(hi.h_m - 31.9) < 1e-6 &&
              fabs(x.h_m - 31.65) < 1e-6,
          "h_m is the level's ellipsoidal height (to the surface point's 1e-9 m)");
    check(hi.range_m < x.range_m && x.range_m < lo.range_m,
          "a rising sea brings the fix toward the camera");

    SfPixel pix[3] = {{96, 100}, {96, 2}, {500, 0}};
    SfLutSample xs[3];
    SfStatus st[3];
    memset(xs, 0xCD, sizeof xs);
    memset(st, 0xCD, sizeof st);
    expect(sf_lut_sample_at_level_batch(lut, pix, 0, 0.25, xs, 3, st, 3), SF_STATUS_BAD_LENGTH,
           "level batch n = 0");
    expect(sf_lut_sample_at_level_batch(lut, pix, 3, 0.25, xs, 3, st, 2), SF_STATUS_BAD_LENGTH,
           "level batch short statuses");
    expect(sf_lut_sample_at_level_batch(lut, NULL, 3, 0.25, xs, 3, st, 3), SF_STATUS_NULL_POINTER,
           "level batch NULL pixels");
    check(untouched(xs, sizeof xs, 0xCD) && untouched(st, sizeof st, 0xCD),
          "nothing written by a refused level batch");
    expect(sf_lut_sample_at_level_batch(lut, pix, 3, 0.25, xs, 3, st, 3), SF_STATUS_OK,
           "level batch");
    expect(st[0], SF_STATUS_OK, "lbatch [0]");
    expect(st[1], SF_STATUS_NO_INTERSECTION, "lbatch [1]");
    expect(st[2], SF_STATUS_OUTSIDE_IMAGE, "lbatch [2]");
    check(memcmp(&xs[0], &x, sizeof x) == 0 && untouched(&xs[1], 2 * sizeof xs[0], 0xCD),
          "level batch writes only where ok, the single call's sample");
    memset(xs, 0xCD, sizeof xs);
    expect(sf_lut_sample_at_level_batch(lut, pix, 3, 9.0, xs, 3, st, 3), SF_STATUS_OK,
           "level batch, level out of range");
    check(st[0] == SF_STATUS_LEVEL_OUT_OF_RANGE && st[1] == SF_STATUS_LEVEL_OUT_OF_RANGE &&
              st[2] == SF_STATUS_LEVEL_OUT_OF_RANGE && untouched(xs, sizeof xs, 0xCD),
          "a level out of range is every pixel's status");
    check(strcmp(sf_status_str(SF_STATUS_LEVEL_OUT_OF_RANGE), "level_out_of_range") == 0 &&
              sf_status_field(SF_STATUS_LEVEL_OUT_OF_RANGE) == NULL,
          "level_out_of_range text");
    sf_lut_close(lut);
}

/* The lookup-map calls: every open fault, the message, handles, samples. */
static void lut_tests(const char *dir)
{
    static const struct {
        const char *file;
        SfStatus want;
    } OPEN_FAULTS[] = {
        {"missing.exr", SF_STATUS_LUT_IO},
        {"text.exr", SF_STATUS_LUT_FORMAT},
        {"truncated.exr", SF_STATUS_LUT_FORMAT},
        {"channels.exr", SF_STATUS_LUT_CHANNELS},
        {"size.exr", SF_STATUS_LUT_SIZE},
        {"attribute.exr", SF_STATUS_LUT_ATTRIBUTE},
        {"compression.exr", SF_STATUS_LUT_COMPRESSION},
        {"camera.exr", SF_STATUS_LUT_CAMERA},
        {".", SF_STATUS_LUT_IO}, /* a folder */
    };
    char path[4096], message[512], what[256];
    SfLut *lut;
    for (size_t i = 0; i < sizeof OPEN_FAULTS / sizeof OPEN_FAULTS[0]; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, OPEN_FAULTS[i].file);
        lut = (SfLut *)(void *)&path; /* a sentinel that must stay */
        memset(message, 0x55, sizeof message);
        SfStatus s = sf_lut_open(path, message, sizeof message, &lut);
        snprintf(what, sizeof what, "open %s", OPEN_FAULTS[i].file);
        expect(s, OPEN_FAULTS[i].want, what);
        check(lut == (SfLut *)(void *)&path, "handle untouched on failure");
        check(memchr(message, 0, sizeof message) != NULL && strlen(message) > 0 &&
                  strstr(message, OPEN_FAULTS[i].file) != NULL,
              what);
        check(sf_status_field(s) == NULL, "lut statuses name no field");
    }
    /* The message is cut to the buffer (NUL-terminated) or not asked for. */
    snprintf(path, sizeof path, "%s/missing.exr", dir);
    memset(message, 0x55, sizeof message);
    expect(sf_lut_open(path, message, 6, &lut), SF_STATUS_LUT_IO, "open, short message");
    check(strlen(message) == 5 && (unsigned char)message[6] == 0x55, "message cut to 5 + NUL");
    expect(sf_lut_open(path, NULL, 100, &lut), SF_STATUS_LUT_IO, "open, no message");
    expect(sf_lut_open("\xff\xfe.exr", message, sizeof message, &lut),
           SF_STATUS_LUT_PATH_NOT_UTF8, "open, path not UTF-8");
    expect(sf_lut_open(NULL, message, sizeof message, &lut), SF_STATUS_NULL_POINTER,
           "open NULL path");
    expect(sf_lut_open(path, message, sizeof message, NULL), SF_STATUS_NULL_POINTER,
           "open NULL out-pointer");
    {
        union {
            SfLut *p;
            unsigned char bytes[2 * sizeof(SfLut *)];
        } mis;
        expect(sf_lut_open(path, message, sizeof message, (SfLut **)(void *)(mis.bytes + 1)),
               SF_STATUS_MISALIGNED, "open misaligned out-pointer");
    }

    snprintf(path, sizeof path, "%s/good.exr", dir);
    lut = NULL;
    memset(message, 0x55, sizeof message);
    expect(sf_lut_open(path, message, sizeof message, &lut), SF_STATUS_OK, "open good map");
    check(lut != NULL && message[0] == 0, "a handle, an empty message");
    if (lut == NULL)
        return;
    uint32_t w = 0, h = 0;
    expect(sf_lut_dimensions(lut, &w, &h), SF_STATUS_OK, "dimensions");
    check(w == 192 && h == 108, "192 x 108");
    expect(sf_lut_dimensions(NULL, &w, &h), SF_STATUS_NULL_POINTER, "dimensions NULL map");
    expect(sf_lut_dimensions(lut, NULL, &h), SF_STATUS_NULL_POINTER, "dimensions NULL width");

    SfLutSample x;
    memset(&x, 0xCD, sizeof x);
    expect(sf_lut_sample(lut, 96, 2, &x), SF_STATUS_NO_INTERSECTION, "sample the sky");
    expect(sf_lut_sample(lut, -0.6, 50, &x), SF_STATUS_OUTSIDE_IMAGE, "sample left of the map");
    expect(sf_lut_sample(lut, 96, 107.6, &x), SF_STATUS_OUTSIDE_IMAGE, "sample below the map");
    expect(sf_lut_sample(lut, NAN, 50, &x), SF_STATUS_INVALID_INPUT, "sample NaN");
    expect(sf_lut_sample(lut, 96, INFINITY, &x), SF_STATUS_INVALID_INPUT, "sample inf");
    expect(sf_lut_sample(NULL, 96, 100, &x), SF_STATUS_NULL_POINTER, "sample NULL map");
    expect(sf_lut_sample(lut, 96, 100, NULL), SF_STATUS_NULL_POINTER, "sample NULL out");
    check(untouched(&x, sizeof x, 0xCD), "sample untouched on failure");
    {
        union {
            SfLutSample s;
            unsigned char bytes[sizeof(SfLutSample) + 8];
        } mis;
        expect(sf_lut_sample(lut, 96, 100, (SfLutSample *)(void *)(mis.bytes + 2)),
               SF_STATUS_MISALIGNED, "sample misaligned out");
    }
    expect(sf_lut_sample(lut, 96, 100, &x), SF_STATUS_OK, "sample the sea");
    check(x.h_m > 31.39 && x.h_m < 31.41 && x.range_m > 0, "a sample on the water");

    SfPixel pix[3] = {{96, 100}, {96, 2}, {500, 0}};
    SfLutSample xs[3];
    SfStatus st[3];
    memset(xs, 0xCD, sizeof xs);
    memset(st, 0xCD, sizeof st);
    expect(sf_lut_sample_batch(lut, pix, 0, xs, 3, st, 3), SF_STATUS_BAD_LENGTH,
           "sample batch n = 0");
    expect(sf_lut_sample_batch(lut, pix, 3, xs, 2, st, 3), SF_STATUS_BAD_LENGTH,
           "sample batch short samples");
    expect(sf_lut_sample_batch(lut, pix, 3, xs, 3, NULL, 3), SF_STATUS_NULL_POINTER,
           "sample batch NULL statuses");
    check(untouched(xs, sizeof xs, 0xCD) && untouched(st, sizeof st, 0xCD),
          "nothing written by a refused sample batch");
    expect(sf_lut_sample_batch(lut, pix, 3, xs, 3, st, 3), SF_STATUS_OK, "sample batch");
    expect(st[0], SF_STATUS_OK, "sbatch [0]");
    expect(st[1], SF_STATUS_NO_INTERSECTION, "sbatch [1]");
    expect(st[2], SF_STATUS_OUTSIDE_IMAGE, "sbatch [2]");
    check(xs[0].lat_deg == x.lat_deg && untouched(&xs[1], 2 * sizeof xs[0], 0xCD),
          "sample batch writes only where ok");

    SfGeodetic o;
    SfCamera mc;
    SfFix f;
    expect(sf_lut_frame_origin(lut, &o), SF_STATUS_OK, "map origin");
    expect(sf_lut_frame_origin(lut, NULL), SF_STATUS_NULL_POINTER, "map origin NULL");
    expect(sf_lut_camera(lut, &mc), SF_STATUS_OK, "map camera");
    expect(sf_lut_camera(NULL, &mc), SF_STATUS_NULL_POINTER, "map camera NULL map");
    expect(sf_locate(&mc, 96, 100, &f), SF_STATUS_OK, "locate on the map's camera");
    check(fabs(f.east_m - x.east_m) < 1e-3 && fabs(f.north_m - x.north_m) < 1e-3,
          "the map's camera locates what the map holds");

    /* A map of one surface height has one level, its surface height, and
     * sampling at it is sf_lut_sample. */
    size_t nl = 99;
    double lv[4];
    expect(sf_lut_level_count(lut, &nl), SF_STATUS_OK, "level count, one-height map");
    check(nl == 1, "one level");
    expect(sf_lut_levels(lut, lv, 1), SF_STATUS_OK, "levels, one-height map");
    check(lv[0] > 31.39 && lv[0] < 31.41, "the level is the surface height");
    SfLutSample y;
    expect(sf_lut_sample_at_level(lut, 96, 100, lv[0], &y), SF_STATUS_OK, "sample at its level");
    check(memcmp(&x, &y, sizeof x) == 0, "at its one level, sf_lut_sample's sample");
    expect(sf_lut_sample_at_level(lut, 96, 100, lv[0] + 0.01, &y), SF_STATUS_LEVEL_OUT_OF_RANGE,
           "one-height map, another level");
    sf_lut_close(lut);
    sf_lut_close(NULL);
    level_tests(dir);
}

/* The camera of base() as a camera file's text. */
static const char BASE_TOML[] =
    "[camera]\n"
    "width = 1920\n"
    "height = 1080\n"
    "fx = 2201.5\n"
    "fy = 2198.25\n"
    "cx = 961.25\n"
    "cy = 538.75\n"
    "distortion = [-0.12, 0.03, 0.0, 0.0, 0.0]\n"
    "[pose]\n"
    "camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }\n"
    "target = { lat = 54.5420, lon = 18.5900, h = 31.4 }\n"
    "[surface]\n"
    "refraction = 0.13\n";

/* base()'s text with the first `from` replaced by `to`. */
static void edited(char *out, size_t n, const char *from, const char *to)
{
    const char *at = strstr(BASE_TOML, from);
    if (!at) {
        snprintf(out, n, "%s", BASE_TOML);
        return;
    }
    snprintf(out, n, "%.*s%s%s", (int)(at - BASE_TOML), BASE_TOML, to, at + strlen(from));
}

/* sf_camera_from_toml: the same camera as sf_camera_init of the same
 * description (every fix bit for bit), a bad text named by its key with the
 * camera untouched, the call errors. */
static void camera_file_tests(const SfCamera *cam)
{
    SfCamera out;
    char msg[256], text[1024];
    memset(msg, 0x55, sizeof msg);
    expect(sf_camera_from_toml(BASE_TOML, strlen(BASE_TOML), msg, sizeof msg, &out),
           SF_STATUS_OK, "camera from toml");
    check(msg[0] == '\0', "camera from toml: empty message on success");
    static const double PIXELS[][2] = {{960.0, 700.0}, {0.25, 1079.0}, {1919.0, 600.5}};
    for (size_t i = 0; i < sizeof PIXELS / sizeof PIXELS[0]; i++) {
        SfFix a, b;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        SfStatus sa = sf_locate(cam, PIXELS[i][0], PIXELS[i][1], &a);
        SfStatus sb = sf_locate(&out, PIXELS[i][0], PIXELS[i][1], &b);
        check(sa == SF_STATUS_OK && sb == sa && memcmp(&a, &b, sizeof a) == 0,
              "camera from toml locates as sf_camera_init's camera, bit for bit");
    }

    static const struct {
        const char *from, *to;
        SfStatus want;
        const char *starts;
    } BAD[] = {
        {"fx = 2201.5", "fx = 0.0", SF_STATUS_CAMERA_FX_NOT_POSITIVE,
         "camera.fx: must be greater than 0"},
        {"cx = 961.25\n", "", SF_STATUS_CAMERA_FILE, "camera: missing field `cx`"},
        {"fy = 2198.25", "fy = \"long\"", SF_STATUS_CAMERA_FILE, "camera.fy: invalid type"},
        {"refraction = 0.13", "refraktion = 0.13", SF_STATUS_CAMERA_FILE,
         "surface.refraktion: unknown field"},
        {"[pose]", "[pose", SF_STATUS_CAMERA_FILE, ""},
    };
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        char what[160];
        edited(text, sizeof text, BAD[i].from, BAD[i].to);
        memset(&out, 0xAB, sizeof out);
        memset(msg, 0x55, sizeof msg);
        SfStatus s = sf_camera_from_toml(text, strlen(text), msg, sizeof msg, &out);
        snprintf(what, sizeof what, "camera from toml, %s -> %s", BAD[i].from, BAD[i].to);
        expect(s, BAD[i].want, what);
        check(memchr(msg, '\0', sizeof msg) != NULL && msg[0] != '\0' &&
                  strchr(msg, '\n') == NULL &&
                  strncmp(msg, BAD[i].starts, strlen(BAD[i].starts)) == 0,
              what);
        if (s != SF_STATUS_OK && strncmp(msg, BAD[i].starts, strlen(BAD[i].starts)) != 0)
            printf("    message: %s\n", msg);
        check(untouched(&out, sizeof out, 0xAB), "camera untouched after a bad camera file");
    }
    memset(msg, 0x55, sizeof msg);
    expect(sf_camera_from_toml(NULL, 10, msg, sizeof msg, &out), SF_STATUS_NULL_POINTER,
           "camera from toml, NULL text");
    expect(sf_camera_from_toml(BASE_TOML, 0, msg, sizeof msg, &out), SF_STATUS_BAD_LENGTH,
           "camera from toml, empty text");
    expect(sf_camera_from_toml(BASE_TOML, strlen(BASE_TOML), msg, sizeof msg, NULL),
           SF_STATUS_NULL_POINTER, "camera from toml, NULL camera");
    check(untouched(msg, sizeof msg, 0x55), "message untouched on a call error");
    expect(sf_camera_from_toml("\xff", 1, NULL, 0, &out), SF_STATUS_CAMERA_FILE,
           "camera from toml, not UTF-8, no message buffer");
}

/* The header's version is the library's. */
static void version_tests(void)
{
    char want[64];
    snprintf(want, sizeof want, "%d.%d.%d", SF_VERSION_MAJOR, SF_VERSION_MINOR,
             SF_VERSION_PATCH);
    check(strcmp(sf_version(), want) == 0, "sf_version() is SF_VERSION_MAJOR.MINOR.PATCH");
    check(sf_version_number() == SF_VERSION_NUMBER, "sf_version_number() == SF_VERSION_NUMBER");
    check(SF_VERSION_NUMBER ==
              SF_VERSION_MAJOR * 10000 + SF_VERSION_MINOR * 100 + SF_VERSION_PATCH,
          "SF_VERSION_NUMBER packs major, minor, patch");
    if (strcmp(sf_version(), want) != 0)
        printf("    header %s, library %s\n", want, sf_version());
}

int main(int argc, char **argv)
{
    SfCameraConfig c;
    SfCamera cam, zero;
    SfFix fix;
    SfPixel px;
    SfEcef e;
    SfGeodetic g;
    char what[128];

    /* ---- camera description: every field fault, field name, nothing written ---- */
    base(&c);
    expect(sf_camera_init(&cam, &c), SF_STATUS_OK, "valid camera");
    for (int i = 0; i < (int)(sizeof FAULTS / sizeof FAULTS[0]); i++) {
        SfCameraConfig bad;
        SfCamera out;
        base(&bad);
        apply(i, &bad);
        memset(&out, 0xAB, sizeof out);
        SfStatus s = sf_camera_init(&out, &bad);
        snprintf(what, sizeof what, "init with %s", FAULTS[i].name);
        expect(s, FAULTS[i].want, what);
        const char *field = sf_status_field(s);
        check(field != NULL && strcmp(field, FAULTS[i].field) == 0, what);
        check(strncmp(sf_status_str(s), FAULTS[i].field, strlen(FAULTS[i].field)) == 0, what);
        check(untouched(&out, sizeof out, 0xAB), "camera untouched after a failed init");
    }
    /* The defaults name the first field that must be set. */
    sf_camera_config_default(&c);
    expect(sf_camera_init(&cam, &c), SF_STATUS_CAMERA_WIDTH_NOT_POSITIVE, "untouched defaults");
    base(&c);
    expect(sf_camera_init(&cam, &c), SF_STATUS_OK, "valid camera again");

    /* ---- pointers ---- */
    expect(sf_camera_config_default(NULL), SF_STATUS_NULL_POINTER, "default NULL");
    expect(sf_camera_init(NULL, &c), SF_STATUS_NULL_POINTER, "init NULL camera");
    expect(sf_camera_init(&cam, NULL), SF_STATUS_NULL_POINTER, "init NULL config");
    expect(sf_locate(NULL, 960, 900, &fix), SF_STATUS_NULL_POINTER, "locate NULL camera");
    expect(sf_locate(&cam, 960, 900, NULL), SF_STATUS_NULL_POINTER, "locate NULL fix");
    expect(sf_project(&cam, 54.54, 18.59, 31.4, NULL), SF_STATUS_NULL_POINTER, "project NULL");
    expect(sf_camera_frame_origin(&cam, NULL), SF_STATUS_NULL_POINTER, "origin NULL");
    expect(sf_geodetic_to_ecef(NULL, 0, 0, 0, &e), SF_STATUS_NULL_POINTER, "ecef NULL");
    expect(sf_ecef_to_geodetic(&c.ellipsoid, 1, 2, 3, NULL), SF_STATUS_NULL_POINTER,
           "geodetic NULL");

    /* Misaligned: pointers into a byte buffer off their alignment. */
    union {
        SfCamera cam;
        SfFix fix;
        unsigned char bytes[sizeof(SfCamera) + 16];
    } buf;
    memcpy(buf.bytes, &cam, sizeof cam);
    expect(sf_locate((const SfCamera *)(const void *)(buf.bytes + 4), 960, 900, &fix),
           SF_STATUS_MISALIGNED, "locate misaligned camera");
    expect(sf_locate(&cam, 960, 900, (SfFix *)(void *)(buf.bytes + 1)), SF_STATUS_MISALIGNED,
           "locate misaligned fix");
    expect(sf_camera_init((SfCamera *)(void *)(buf.bytes + 2), &c), SF_STATUS_MISALIGNED,
           "init misaligned camera");

    /* Not initialized: zero-filled memory. A byte copy of a camera is one. */
    memset(&zero, 0, sizeof zero);
    expect(sf_locate(&zero, 960, 900, &fix), SF_STATUS_CAMERA_NOT_INITIALIZED, "zeroed camera");
    expect(sf_project(&zero, 54.54, 18.59, 31.4, &px), SF_STATUS_CAMERA_NOT_INITIALIZED,
           "zeroed camera project");
    SfCamera copy;
    memcpy(&copy, &cam, sizeof cam);
    expect(sf_locate(&copy, 960, 900, &fix), SF_STATUS_OK, "copied camera");

    /* ---- pixel and point results, and what is written ---- */
    memset(&fix, 0xCD, sizeof fix);
    expect(sf_locate(&cam, 960, 10, &fix), SF_STATUS_ABOVE_HORIZON, "sky pixel");
    check(untouched(&fix, sizeof fix, 0xCD), "fix untouched above the horizon");
    expect(sf_locate(&cam, NAN, 500, &fix), SF_STATUS_INVALID_INPUT, "NaN pixel");
    expect(sf_locate(&cam, 500, INFINITY, &fix), SF_STATUS_INVALID_INPUT, "inf pixel");
    check(untouched(&fix, sizeof fix, 0xCD), "fix untouched on invalid input");
    /* A strong barrel lens (k1 = -0.5) folds: x_d = x (1 - x^2/2) never exceeds
     * 0.544, so a pixel at x_d = 0.926 has no undistorted preimage. */
    {
        SfCameraConfig fold = c;
        SfCamera fc;
        fold.lens.distortion[0] = -0.5;
        fold.lens.distortion[1] = 0.0;
        expect(sf_camera_init(&fc, &fold), SF_STATUS_OK, "folding lens");
        expect(sf_locate(&fc, 3000.0, 538.75, &fix), SF_STATUS_NO_CONVERGENCE, "lens fold");
        check(untouched(&fix, sizeof fix, 0xCD), "fix untouched on no convergence");
    }
    expect(sf_locate(&cam, 960, 900, &fix), SF_STATUS_OK, "water pixel");
    check(fix.h_m > 31.39 && fix.h_m < 31.41, "fix on the water");

    memset(&px, 0xCD, sizeof px);
    expect(sf_project(&cam, 54.5250, 18.5400, 31.4, &px), SF_STATUS_BEHIND_CAMERA, "behind");
    expect(sf_project(&cam, 54.5420, 18.5900, 1e8, &px), SF_STATUS_NO_CONVERGENCE,
           "no refracted ray");
    expect(sf_project(&cam, 91, 18.59, 31.4, &px), SF_STATUS_INVALID_INPUT, "lat 91");
    expect(sf_project(&cam, 54.54, NAN, 31.4, &px), SF_STATUS_INVALID_INPUT, "NaN lon");
    check(untouched(&px, sizeof px, 0xCD), "pixel untouched on failure");
    expect(sf_project(&cam, 54.5330, 18.6000, 31.4, &px), SF_STATUS_OUTSIDE_IMAGE, "outside");
    check(px.u > 1919.5, "outside_image still gives the pixel");
    expect(sf_project(&cam, 54.5420, 18.5900, 31.4, &px), SF_STATUS_OK, "target");

    /* ---- batches: lengths, per-point statuses, writes ---- */
    {
        SfPixel pix[3] = {{960, 900}, {960, 10}, {NAN, 0}};
        SfFix out[3];
        SfStatus st[3];
        memset(out, 0xCD, sizeof out);
        memset(st, 0xCD, sizeof st);
        expect(sf_locate_batch(&cam, pix, 0, out, 3, st, 3), SF_STATUS_BAD_LENGTH, "n = 0");
        expect(sf_locate_batch(&cam, pix, 3, out, 2, st, 3), SF_STATUS_BAD_LENGTH, "short fixes");
        expect(sf_locate_batch(&cam, pix, 3, out, 3, st, 2), SF_STATUS_BAD_LENGTH,
               "short statuses");
        expect(sf_locate_batch(&cam, pix, SIZE_MAX, out, SIZE_MAX, st, SIZE_MAX),
               SF_STATUS_BAD_LENGTH, "huge n");
        expect(sf_locate_batch(&cam, NULL, 3, out, 3, st, 3), SF_STATUS_NULL_POINTER,
               "NULL pixels");
        expect(sf_locate_batch(&zero, pix, 3, out, 3, st, 3), SF_STATUS_CAMERA_NOT_INITIALIZED,
               "batch zeroed camera");
        check(untouched(out, sizeof out, 0xCD) && untouched(st, sizeof st, 0xCD),
              "nothing written by a refused batch");
        expect(sf_locate_batch(&cam, pix, 3, out, 3, st, 3), SF_STATUS_OK, "locate batch");
        expect(st[0], SF_STATUS_OK, "batch [0]");
        expect(st[1], SF_STATUS_ABOVE_HORIZON, "batch [1]");
        expect(st[2], SF_STATUS_INVALID_INPUT, "batch [2]");
        check(untouched(&out[1], 2 * sizeof out[0], 0xCD), "batch fixes only where ok");

        SfGeodetic pts[3] = {{54.5420, 18.5900, 31.4}, {54.5330, 18.6000, 31.4},
                             {54.5250, 18.5400, 31.4}};
        SfPixel pout[3];
        memset(pout, 0xCD, sizeof pout);
        expect(sf_project_batch(&cam, pts, 3, pout, 3, NULL, 3), SF_STATUS_NULL_POINTER,
               "NULL statuses");
        expect(sf_project_batch(&cam, pts, 3, pout, 1, st, 3), SF_STATUS_BAD_LENGTH,
               "short pixels");
        expect(sf_project_batch(&cam, pts, 3, pout, 3, st, 3), SF_STATUS_OK, "project batch");
        expect(st[0], SF_STATUS_OK, "pbatch [0]");
        expect(st[1], SF_STATUS_OUTSIDE_IMAGE, "pbatch [1]");
        expect(st[2], SF_STATUS_BEHIND_CAMERA, "pbatch [2]");
        check(pout[1].u > 1919.5 && untouched(&pout[2], sizeof pout[2], 0xCD),
              "batch pixels where ok or outside");
        expect(sf_project_batch(&cam, pts, 3, (SfPixel *)(void *)((unsigned char *)pout + 4), 2,
                                st, 3),
               SF_STATUS_MISALIGNED, "misaligned pixels");
    }

    /* ---- uncertainty and the water-level sensitivity ---- */
    uncertainty_tests(&cam, &zero);
    expect(sf_locate(&cam, 960, 900, &fix), SF_STATUS_OK, "water pixel for the sensitivity");
    check(isfinite(fix.d_east_d_level) && isfinite(fix.d_north_d_level) &&
              fix.east_m * fix.d_east_d_level + fix.north_m * fix.d_north_d_level < 0,
          "a rising sea moves the fix toward the camera");

    /* ---- a camera from a camera file's text, the version ---- */
    camera_file_tests(&cam);
    version_tests();

    /* ---- lookup maps ---- */
    int with_lut = argc > 1;
    if (with_lut)
        lut_tests(argv[1]);
    else
        printf("lookup-map statuses: skipped (no fixture folder given)\n");

    /* ---- frame and geodesy ---- */
    expect(sf_camera_frame_origin(&cam, &g), SF_STATUS_OK, "origin");
    check(g.lat_deg == 54.5330 && g.h_m == 31.4, "origin is the nadir on the water");
    expect(sf_camera_surface_point(&cam, 100.0, 200.0, &g), SF_STATUS_OK, "surface point");
    expect(sf_camera_surface_point(&cam, NAN, 200.0, &g), SF_STATUS_INVALID_INPUT,
           "surface point NaN");
    expect(sf_camera_surface_point(&cam, 4e7, 0.0, &g), SF_STATUS_NO_CONVERGENCE,
           "surface point beyond a quarter of the earth");
    SfEllipsoid grs80 = {SF_GRS80_A_M, SF_GRS80_INV_F}, sphere = {6371000.0, 1.0};
    expect(sf_geodetic_to_ecef(&grs80, 54.5, 18.5, 10.0, &e), SF_STATUS_OK, "to ecef");
    expect(sf_ecef_to_geodetic(&grs80, e.x_m, e.y_m, e.z_m, &g), SF_STATUS_OK, "to geodetic");
    check(fabs(g.lat_deg - 54.5) < 1e-12 && fabs(g.h_m - 10.0) < 1e-8, "ecef round trip");
    expect(sf_ecef_to_geodetic_bowring_1976(&grs80, e.x_m, e.y_m, NAN, &g),
           SF_STATUS_INVALID_INPUT, "bowring NaN");
    expect(sf_ecef_to_geodetic(&grs80, 1e155, 5e154, 3e154, &g), SF_STATUS_INVALID_INPUT,
           "ECEF beyond 1e12 m");
    expect(sf_ecef_to_geodetic(&grs80, 1e-200, 1e-200, 1e-200, &g), SF_STATUS_OK,
           "ECEF at the centre");
    check(isfinite(g.lat_deg) && isfinite(g.h_m), "ECEF at the centre is finite");
    expect(sf_geodetic_to_ecef(&sphere, 0, 0, 0, &e), SF_STATUS_ELLIPSOID_INV_F_OUT_OF_RANGE,
           "sphere refused");
    expect(sf_geodetic_to_ecef(&grs80, -90.5, 0, 0, &e), SF_STATUS_INVALID_INPUT, "lat -90.5");

    /* ---- texts ---- */
    check(strcmp(sf_status_str(SF_STATUS_ABOVE_HORIZON), "above_horizon") == 0, "status word");
    check(strcmp(sf_status_str(12345), "unknown status") == 0, "unknown status text");
    check(sf_status_field(SF_STATUS_OK) == NULL && sf_status_field(12345) == NULL,
          "no field for non-description statuses");
    check(strcmp(sf_version(), "") != 0, "version");

    /* ---- every status of the header was provoked ---- */
    for (size_t i = 0; i < sizeof ALL / sizeof ALL[0]; i++) {
        if (ALL[i] == SF_STATUS_INVALID_CONFIG)
            continue; /* reserved: not returned by this library */
        if (!with_lut && is_lut_status(ALL[i]))
            continue;
        int found = 0;
        for (size_t j = 0; j < n_seen; j++)
            found |= seen[j] == ALL[i];
        snprintf(what, sizeof what, "status %u (%s) provoked", (unsigned)ALL[i],
                 sf_status_str(ALL[i]));
        check(found, what);
    }

    printf("status_test: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
