/*
 * Steps a squall atmosphere through the C ABI along a straight 3-degree approach and prints
 * one CSV row per step (the inputs, then the 14 disturbance values, "%.17g" so that every
 * double round-trips), then the steady field at a line of points ("field" rows). Also
 * checks the error paths. The Rust test c_abi.rs compiles this file against squall.h and
 * both libraries and compares the rows with squall::atmosphere::Atmosphere::step_point.
 *
 * usage: step_sr1 SCENARIO.toml [STEPS [DT_S]]
 */
#include "squall.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0) {
        fclose(f);
        return NULL;
    }
    long len = ftell(f);
    if (len < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    char *text = malloc((size_t)len + 1);
    if (text && fread(text, 1, (size_t)len, f) != (size_t)len) {
        free(text);
        text = NULL;
    }
    if (text) {
        text[len] = '\0';
    }
    fclose(f);
    return text;
}

static int check(int ok, const char *what) {
    if (!ok) {
        fprintf(stderr, "check failed: %s\n", what);
    }
    return ok ? 0 : 1;
}

/* The error paths: a bad scenario, NULL pointers, non-finite input, messages. */
static int error_paths(SquallAtmosphere *atm) {
    int failures = 0;
    char error[256];
    memset(error, 'x', sizeof error);
    SquallAtmosphere *bad = squall_atmosphere_new("[atmosphere.mean_wind]\nspeed_m_s = -1.0\n", 1, error, sizeof error);
    failures += check(bad == NULL, "a negative wind speed is rejected");
    failures += check(memchr(error, '\0', sizeof error) != NULL && strlen(error) > 0, "with a message");
    failures += check(squall_atmosphere_new(NULL, 1, NULL, 0) == NULL, "NULL text is rejected");

    SquallKinematics k = {0.0, {0.0, 0.0, -100.0}, {70.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    SquallDisturbance d;
    failures += check(squall_atmosphere_step(NULL, &k, 0.0, &d) == SQUALL_STATUS_NULL_POINTER, "NULL handle");
    failures += check(squall_atmosphere_step(atm, NULL, 0.0, &d) == SQUALL_STATUS_NULL_POINTER, "NULL kinematics");
    failures += check(squall_atmosphere_step(atm, &k, 0.0, NULL) == SQUALL_STATUS_NULL_POINTER, "NULL output");
    k.position_ned_m[1] = NAN;
    failures += check(squall_atmosphere_step(atm, &k, 0.0, &d) == SQUALL_STATUS_NON_FINITE, "NaN position");
    failures += check(strlen(squall_atmosphere_last_error(atm)) > 0, "a last-error message");
    failures += check(squall_atmosphere_step(atm, &k, INFINITY, &d) == SQUALL_STATUS_NON_FINITE, "infinite dt");
    failures += check(strlen(squall_error_message(SQUALL_STATUS_NON_FINITE)) > 0, "a code's message");
    failures += check(strlen(squall_error_message(12345)) > 0, "an unknown code's message");
    failures += check(strlen(squall_version()) > 0, "a version");
    squall_atmosphere_free(NULL);
    return failures;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s SCENARIO.toml [STEPS [DT_S]]\n", argv[0]);
        return 2;
    }
    long steps = argc > 2 ? strtol(argv[2], NULL, 10) : 1000;
    double dt_s = argc > 3 ? strtod(argv[3], NULL) : 0.05;
    char *text = read_file(argv[1]);
    if (!text) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 2;
    }
    char error[512];
    SquallAtmosphere *atm = squall_atmosphere_new(text, 1, error, sizeof error);
    free(text);
    if (!atm) {
        fprintf(stderr, "squall_atmosphere_new: %s\n", error);
        return 1;
    }

    /* A straight 3-degree glide path to the threshold at the F_E origin, landing north,
     * from 6 km out at 77 m/s; slightly banked and yawed so the body axes differ from F_E. */
    const double pi = 3.14159265358979323846;
    const double gamma_rad = 3.0 * pi / 180.0;
    const double v_m_s = 77.0;
    const double x0_m = -6000.0;
    const double h0_m = -x0_m * tan(gamma_rad);
    for (long i = 0; i < steps; i++) {
        double t_s = (double)i * dt_s;
        SquallKinematics k;
        k.t_s = t_s;
        k.position_ned_m[0] = x0_m + v_m_s * cos(gamma_rad) * t_s;
        k.position_ned_m[1] = 5.0;
        k.position_ned_m[2] = -(h0_m - v_m_s * sin(gamma_rad) * t_s);
        k.velocity_ned_m_s[0] = v_m_s * cos(gamma_rad);
        k.velocity_ned_m_s[1] = 0.0;
        k.velocity_ned_m_s[2] = v_m_s * sin(gamma_rad);
        k.euler_rad[0] = 0.01;
        k.euler_rad[1] = 0.02;
        k.euler_rad[2] = 0.005;
        SquallDisturbance d;
        int status = squall_atmosphere_step(atm, &k, i == 0 ? 0.0 : dt_s, &d);
        if (status != SQUALL_STATUS_OK) {
            fprintf(stderr, "step %ld: %s: %s\n", i, squall_error_message(status), squall_atmosphere_last_error(atm));
            squall_atmosphere_free(atm);
            return 1;
        }
        double row[24] = {k.t_s,
                          k.position_ned_m[0],
                          k.position_ned_m[1],
                          k.position_ned_m[2],
                          k.velocity_ned_m_s[0],
                          k.velocity_ned_m_s[1],
                          k.velocity_ned_m_s[2],
                          k.euler_rad[0],
                          k.euler_rad[1],
                          k.euler_rad[2],
                          d.wind_ned_m_s[0],
                          d.wind_ned_m_s[1],
                          d.wind_ned_m_s[2],
                          d.wind_body_m_s[0],
                          d.wind_body_m_s[1],
                          d.wind_body_m_s[2],
                          d.gust_rates_rad_s[0],
                          d.gust_rates_rad_s[1],
                          d.gust_rates_rad_s[2],
                          d.gust_rates_rad_s[3],
                          d.wind_rate_body_m_s2[0],
                          d.wind_rate_body_m_s2[1],
                          d.wind_rate_body_m_s2[2],
                          d.f_factor};
        printf("step");
        for (int j = 0; j < 24; j++) {
            printf(",%.17g", row[j]);
        }
        printf("\n");
    }

    /* The steady field along a horizontal line through the cell at 150 m, in one call. */
    enum { N = 64 };
    double *p = malloc(sizeof(double) * 3 * N);
    double *w = malloc(sizeof(double) * 3 * N);
    if (!p || !w) {
        return 2;
    }
    for (int i = 0; i < N; i++) {
        p[3 * i] = -6000.0 + 100.0 * i;
        p[3 * i + 1] = 30.0;
        p[3 * i + 2] = -150.0;
    }
    int status = squall_atmosphere_sample_field(atm, 0.0, N, p, w);
    if (status != SQUALL_STATUS_OK) {
        fprintf(stderr, "sample_field: %s\n", squall_error_message(status));
        return 1;
    }
    for (int i = 0; i < N; i++) {
        printf("field,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p[3 * i], p[3 * i + 1], p[3 * i + 2], w[3 * i],
               w[3 * i + 1], w[3 * i + 2]);
    }
    free(p);
    free(w);

    int failures = error_paths(atm);
    squall_atmosphere_free(atm);
    return failures == 0 ? 0 : 1;
}
