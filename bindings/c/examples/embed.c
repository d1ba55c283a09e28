/* FTUO-ISMC of Section 5.3 at 50 Hz in a C loop, through the C ABI.
 *
 * The vessel software samples eta and nu every 20 ms, the law (39) with the
 * observer (37) computes tau, and tau is held until the next sample. The
 * "real" vessel is written here in C: CyberShip II by eqs. (6)-(7) with M
 * (10), C(nu) (11), D(nu) (12), under the disturbance (42), by this file's
 * own RK4 at 1 ms. It prints the tracking error each second.
 *
 * With a file argument it also writes one line per sample: the six measured
 * numbers (eta, nu) and the three of tau, in %.17g (exact for doubles), so
 * that a test can feed the same measurements to the Rust sampled loop and
 * compare tau. A second argument `distinct` runs gains whose every pair
 * differs (k1 != k1', xi_1 != xi_2, lambda_1 != lambda_2, ...), so that a
 * gain passed to the wrong field shows in that comparison.
 *
 * It also checks the ABI's failure paths: a gain out of its domain is
 * refused with a message naming it, and a panic provoked inside the library
 * comes back as ASV_PANIC instead of unwinding into C.
 *
 *   cc -Wall -Werror -I bindings/c/include bindings/c/examples/embed.c \
 *      target/debug/libasv_fixed_time_c.a -lm -lpthread -ldl -o embed
 *   ./embed [measurements.txt]
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "asv_fixed_time.h"

#define PERIOD 0.02
#define SUBSTEPS 20
#define SECONDS 20

static AsvVesselParams p;
static double M_inv[3][3];

static int check(AsvStatus status, const char *what) {
    if (status != ASV_OK) {
        char message[512];
        asv_last_error_message(message, sizeof message);
        fprintf(stderr, "%s failed (%d): %s\n", what, status, message);
        return 1;
    }
    return 0;
}

static void invert3(double a[3][3], double out[3][3]) {
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            out[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
        }
}

/* The plant (6)-(7): x = (eta, nu), returns xdot. */
static void plant(double t, const double x[6], const double tau[3], double xdot[6]) {
    double phi = x[2], u = x[3], v = x[4], r = x[5];
    double c = cos(phi), s = sin(phi);
    double m = p.m, xg = p.x_g;
    /* eq. (11) */
    double c13 = -(m - p.y_v_dot) * v - (m * xg - p.y_r_dot) * r;
    double c23 = (m - p.x_u_dot) * u;
    /* eq. (12) */
    double au = fabs(u), av = fabs(v), ar = fabs(r);
    double d11 = -p.x_u - p.x_abs_u_u * au - p.x_uuu * u * u;
    double d22 = -p.y_v - p.y_abs_v_v * av - p.y_abs_r_v * ar;
    double d23 = -p.y_r - p.y_abs_v_r * av - p.y_abs_r_r * ar;
    double d32 = -p.n_v - p.n_abs_v_v * av - p.n_abs_r_v * ar;
    double d33 = -p.n_r - p.n_abs_v_r * av - p.n_abs_r_r * ar;
    double n[3] = {
        c13 * r + d11 * u,
        c23 * r + d22 * v + d23 * r,
        -c13 * u - c23 * v + d32 * v + d33 * r,
    };
    /* eq. (42), rotated into the body frame: R(phi)^T d */
    const double pi = 3.14159265358979323846;
    double d[3] = {9.0 * sin(0.1 * pi * t - pi / 5.0), 6.0 * sin(0.3 * pi * t + pi / 6.0),
                   3.0 * sin(0.2 * pi * t + pi / 3.0)};
    double db[3] = {c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]};
    xdot[0] = c * u - s * v;
    xdot[1] = s * u + c * v;
    xdot[2] = r;
    for (int i = 0; i < 3; i++) {
        double a = 0.0;
        for (int j = 0; j < 3; j++) a += M_inv[i][j] * (tau[j] - n[j]);
        xdot[3 + i] = a + db[i];
    }
}

static void rk4(double t, double x[6], const double tau[3], double h) {
    double k1[6], k2[6], k3[6], k4[6], y[6];
    plant(t, x, tau, k1);
    for (int i = 0; i < 6; i++) y[i] = x[i] + h / 2 * k1[i];
    plant(t + h / 2, y, tau, k2);
    for (int i = 0; i < 6; i++) y[i] = x[i] + h / 2 * k2[i];
    plant(t + h / 2, y, tau, k3);
    for (int i = 0; i < 6; i++) y[i] = x[i] + h * k3[i];
    plant(t + h, y, tau, k4);
    for (int i = 0; i < 6; i++) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

static AsvControllerConfig section_5_3(void) {
    AsvControllerConfig config;
    memset(&config, 0, sizeof config);
    config.law = ASV_LAW_FTUO_ISMC;
    config.fixed_time = (AsvFixedTimeGains){0.3, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0};
    config.reaching = (AsvReachingGains){.xi_1 = 4.0, .xi_2 = 4.0, .alpha = 0.1, .beta = 2.0};
    config.observer = ASV_OBSERVER_PAPER;
    config.paper_observer = (AsvObserverGains){
        .lambda_1 = {6.0, 6.0, 6.0},
        .lambda_2 = {6.0, 6.0, 6.0},
        .beta = {9.0, 7.0, 4.0},
        .gamma = {0.3, 0.3, 0.6},
    };
    config.max_substep = 1e-3;
    return config;
}

/* Every pair different: rho, k1 .. k2'', xi_1, xi_2, alpha, beta, then the
 * observer's lambda_1, lambda_2, beta, gamma (compare_tau.py's DISTINCT). */
static AsvControllerConfig distinct(void) {
    AsvControllerConfig config = section_5_3();
    config.fixed_time = (AsvFixedTimeGains){0.4, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
    config.reaching = (AsvReachingGains){.xi_1 = 2.5, .xi_2 = 3.5, .alpha = 0.3, .beta = 1.7};
    config.paper_observer = (AsvObserverGains){
        .lambda_1 = {5.0, 6.0, 7.0},
        .lambda_2 = {8.0, 9.0, 10.0},
        .beta = {9.5, 7.5, 4.5},
        .gamma = {0.4, 0.5, 1.2},
    };
    return config;
}

/* The rest of the ABI, each call checked: the other laws and the uniform
 * observer, state, reset, clock, limits (with a bad anti_windup refused),
 * the sliding surface, and an output buffer that is also an input. */
static int other_calls(void) {
    AsvDesired d;
    double eta[3] = {1.3, 2.4, 0.9}, nu[3] = {0.3, -0.2, 0.1}, tau[3], s[3], x[9];
    double eta_d[3] = {1.0, 2.0, 0.7}, nu_d[3] = {0.2, 0.1, -0.05}, tau_d[3] = {10.0, 5.0, 1.0};
    if (check(asv_desired_of_model(&p, &eta_d, &nu_d, &tau_d, &d), "asv_desired_of_model")) return 1;
    /* The output overlapping its inputs: they are copied first. */
    AsvDesired same = d;
    if (check(asv_desired_of_model(&p, &same.eta, &same.nu, &same.thrust, &same),
              "asv_desired_of_model (aliased)") ||
        memcmp(&same, &d, sizeof d) != 0) {
        fprintf(stderr, "an aliased output changed the result\n");
        return 1;
    }
    for (uint32_t law = ASV_LAW_ISMC; law <= ASV_LAW_FTUO_ISMC; law++) {
        AsvControllerConfig config = distinct();
        config.law = law;
        config.observer = law == ASV_LAW_FTDO_ISMC ? ASV_OBSERVER_UNIFORM : ASV_OBSERVER_PAPER;
        config.uniform_observer = (AsvUniformObserverGains){
            .k_1 = {6.0, 6.0, 6.0}, .k_2 = {18.0, 14.0, 8.0}, .mu_1 = {1.0, 1.0, 1.0}, .mu_2 = {1.0, 1.0, 1.0}};
        AsvController *c = NULL;
        int has = -1;
        double t = -1.0;
        if (check(asv_controller_new(&p, &config, &c), "asv_controller_new (other laws)")) return 1;
        if (check(asv_controller_state(c, &x, &has), "asv_controller_state") || has != 0) return 1;
        if (check(asv_controller_surface(c, &eta, &nu, &d, &s), "asv_controller_surface")) return 1;
        if (check(asv_controller_step(c, 0.02, &eta, &nu, &d, &tau), "asv_controller_step")) return 1;
        if (check(asv_controller_state(c, &x, &has), "asv_controller_state") || has != 1) return 1;
        if (check(asv_controller_time(c, &t), "asv_controller_time") || fabs(t - 0.02) > 1e-15) return 1;
        if (check(asv_controller_reset(c, 0.0), "asv_controller_reset")) return 1;
        if (check(asv_controller_state(c, &x, &has), "asv_controller_state") || has != 0) return 1;
        AsvActuatorLimits limits = {{50.0, 60.0, 5.0}, {INFINITY, INFINITY, INFINITY}, 2};
        if (asv_controller_set_limits(c, &limits) != ASV_INVALID_PARAMETER) {
            fprintf(stderr, "anti_windup = 2 was not refused\n");
            return 1;
        }
        limits.anti_windup = 1;
        double free_tau[3] = {tau[0], tau[1], tau[2]};
        if (check(asv_controller_set_limits(c, &limits), "asv_controller_set_limits")) return 1;
        if (check(asv_controller_step(c, 0.02, &eta, &nu, &d, &tau), "asv_controller_step (limited)")) return 1;
        for (int i = 0; i < 3; i++) {
            double want = fmax(-limits.magnitude[i], fmin(limits.magnitude[i], free_tau[i]));
            if (tau[i] != want) {
                fprintf(stderr, "law %u: tau[%d] = %g, the clipped free tau is %g\n", law, i, tau[i], want);
                return 1;
            }
        }
        asv_controller_free(c);
    }
    printf("the three laws, both observers, state, reset, clock, limits and the surface: as documented\n");
    return 0;
}

/* The failure paths: a named error, and a panic kept inside the library. */
static int failure_paths(void) {
    AsvControllerConfig bad = section_5_3();
    bad.reaching.alpha = 1.5;
    AsvController *never = NULL;
    if (asv_controller_new(&p, &bad, &never) != ASV_INVALID_PARAMETER || never != NULL) {
        fprintf(stderr, "a gain out of its domain was not refused\n");
        return 1;
    }
    char message[256];
    size_t needed = asv_last_error_message(message, sizeof message);
    printf("refused as it should be: %s\n", message);
    if (strstr(message, "`alpha` = 1.5") == NULL || needed != strlen(message) + 1) {
        fprintf(stderr, "the message does not name alpha = 1.5\n");
        return 1;
    }
    if (asv_controller_step(NULL, PERIOD, NULL, NULL, NULL, NULL) != ASV_NULL_POINTER) {
        fprintf(stderr, "a NULL handle was not refused\n");
        return 1;
    }
    if (asv_debug_provoke_panic() != ASV_PANIC) {
        fprintf(stderr, "a panic was not caught at the boundary\n");
        return 1;
    }
    asv_last_error_message(message, sizeof message);
    printf("caught at the boundary: %s\n", message);
    return 0;
}

int main(int argc, char **argv) {
    if (check(asv_vessel_cybership2(&p), "asv_vessel_cybership2")) return 1;
    double M[3][3] = {{p.m - p.x_u_dot, 0.0, 0.0},
                      {0.0, p.m - p.y_v_dot, p.m * p.x_g - p.y_r_dot},
                      {0.0, p.m * p.x_g - p.n_v_dot, p.i_z - p.n_r_dot}};
    invert3(M, M_inv);
    if (failure_paths() || other_calls()) return 1;

    AsvControllerConfig config = argc > 2 && strcmp(argv[2], "distinct") == 0 ? distinct() : section_5_3();
    AsvController *controller = NULL;
    if (check(asv_controller_new(&p, &config, &controller), "asv_controller_new")) return 1;
    AsvPeriodicThrust thrust;
    asv_periodic_thrust_paper(&thrust);
    const double pi = 3.14159265358979323846;
    double eta_d0[3] = {1.0, 2.0, pi / 4.0}, nu_d0[3] = {0.0, 0.0, 0.0};
    AsvReferenceModel *reference = NULL;
    if (check(asv_reference_new(&p, &thrust, 0.0, &eta_d0, &nu_d0, 1e-3, &reference),
              "asv_reference_new"))
        return 1;

    FILE *log = argc > 1 ? fopen(argv[1], "w") : NULL;
    if (argc > 1 && log == NULL) {
        perror(argv[1]);
        return 1;
    }
    double x[6] = {2.0, 1.0, pi / 2.0, 0.0, 0.0, 0.0};
    AsvDesired desired;
    asv_reference_desired(reference, &desired);
    printf("   t (s)   |eta_e|inf (m, rad)\n");
    int status = 0;
    for (int k = 0; k < SECONDS * 50; k++) {
        double t = k * PERIOD;
        double eta[3] = {x[0], x[1], x[2]}, nu[3] = {x[3], x[4], x[5]}, tau[3];
        if (k % 50 == 0) {
            double e = 0.0;
            for (int i = 0; i < 3; i++) e = fmax(e, fabs(eta[i] - desired.eta[i]));
            printf("%8.1f   %18.3e\n", t, e);
        }
        if (check(asv_controller_step(controller, PERIOD, &eta, &nu, &desired, &tau),
                  "asv_controller_step")) {
            status = 1;
            break;
        }
        if (log) fprintf(log, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", eta[0],
                         eta[1], eta[2], nu[0], nu[1], nu[2], tau[0], tau[1], tau[2]);
        for (int j = 0; j < SUBSTEPS; j++) rk4(t + j * (PERIOD / SUBSTEPS), x, tau, PERIOD / SUBSTEPS);
        if (check(asv_reference_advance(reference, PERIOD, &desired), "asv_reference_advance")) {
            status = 1;
            break;
        }
    }
    if (log) fclose(log);
    asv_reference_free(reference);
    asv_controller_free(controller);
    return status;
}
