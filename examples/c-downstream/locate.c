/*
 * A program outside the shorefix tree that uses the installed C library:
 *
 *   locate CAMERA.toml U V [U V ...]
 *
 * reads the camera file (sf_camera_from_toml), locates each pixel and prints
 * one line per pixel, in input order, with the fields of `shorefix locate
 * --json` and every number as %.17g (which reads back to the same double):
 *
 *   {"u":960,"v":700,"status":"ok","lat":54.53...,"lon":18.56...,...}
 *   {"u":960,"v":10,"status":"above_horizon"}
 *
 * It checks first that the library it runs with is one its header allows
 * (the same major version, a minor version at least the header's). Exit
 * status 0 on success, 1 with one line on stderr on an error.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <shorefix.h>

/* The camera file's text: at most 1 MiB, as the library accepts. */
static char text[1 << 20];

static int usage(void)
{
    fprintf(stderr, "usage: locate CAMERA.toml U V [U V ...]\n");
    return 1;
}

static int parse_number(const char *arg, double *out)
{
    char *end;
    *out = strtod(arg, &end);
    return end != arg && *end == '\0';
}

int main(int argc, char **argv)
{
    if (argc < 4 || (argc - 2) % 2 != 0)
        return usage();

    uint32_t lib = sf_version_number();
    if (lib / 10000 != SF_VERSION_MAJOR || lib < SF_VERSION_NUMBER) {
        fprintf(stderr, "locate: built against shorefix %d.%d.%d, runs with %s\n",
                SF_VERSION_MAJOR, SF_VERSION_MINOR, SF_VERSION_PATCH, sf_version());
        return 1;
    }

    FILE *f = fopen(argv[1], "rb");
    if (!f) {
        fprintf(stderr, "locate: %s: cannot open\n", argv[1]);
        return 1;
    }
    size_t len = fread(text, 1, sizeof text, f);
    int err = ferror(f);
    fclose(f);
    if (err || len == 0) {
        fprintf(stderr, "locate: %s: cannot read, or empty\n", argv[1]);
        return 1;
    }

    SfCamera camera;
    char message[512];
    SfStatus s = sf_camera_from_toml(text, len, message, sizeof message, &camera);
    if (s != SF_STATUS_OK) {
        fprintf(stderr, "locate: %s: %s\n", argv[1], message);
        return 1;
    }

    for (int i = 2; i + 1 < argc; i += 2) {
        double u, v;
        if (!parse_number(argv[i], &u) || !parse_number(argv[i + 1], &v)) {
            fprintf(stderr, "locate: pixel %d: not a number: %s %s\n", (i - 2) / 2 + 1, argv[i],
                    argv[i + 1]);
            return 1;
        }
        SfFix fix;
        s = sf_locate(&camera, u, v, &fix);
        printf("{\"u\":%.17g,\"v\":%.17g,\"status\":\"%s\"", u, v, sf_status_str(s));
        if (s == SF_STATUS_OK)
            printf(",\"lat\":%.17g,\"lon\":%.17g,\"h\":%.17g,\"range\":%.17g,\"east\":%.17g,"
                   "\"north\":%.17g,\"footprint_along\":%.17g,\"footprint_cross\":%.17g,"
                   "\"d_east_d_level\":%.17g,\"d_north_d_level\":%.17g",
                   fix.lat_deg, fix.lon_deg, fix.h_m, fix.range_m, fix.east_m, fix.north_m,
                   fix.footprint_along_m, fix.footprint_cross_m, fix.d_east_d_level,
                   fix.d_north_d_level);
        printf("}\n");
    }
    return 0;
}
