/* The C ABI replays the conformance corpus (the files golden/conformance/CASE.txt, made by
 * the Rust crate: cargo run --example conformance_corpus), every case, and
 * requires every number it returns to have the corpus's bits:
 *   - the reference model's desired state (asv_reference_new with the case's
 *     vessel, thrust, t0 and max_step; asv_reference_desired, and the value
 *     asv_reference_advance returns against the next sample's);
 *   - Theta_d of asv_desired_of_model on the reference vessel;
 *   - s (asv_controller_surface, before the step), tau (asv_controller_step),
 *     the state and its flag (asv_controller_state) and the clock
 *     (asv_controller_time) of the controller of the case's law, observer,
 *     gains, vessel, max_substep and limits, fed the corpus's desired state;
 *   - a reset's forgotten state and restarted clock.
 * It also produces ASV_INVALID_KIND (a law, an observer out of range) and
 * the last-error message's truncation into a buffer of exactly its capacity
 * (under AddressSanitizer a NUL one byte past it would be reported).
 *
 *   cc -std=c11 -Wall -Wextra -Werror -I bindings/c/include \
 *      bindings/c/tests/conformance.c target/debug/libasv_fixed_time_c.a \
 *      -lm -lpthread -ldl -o conformance
 *   ./conformance golden/conformance/CASE.txt ...
 * Prints one line per case; exits 1 at the first difference, naming it.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "asv_fixed_time.h"

#define MAX_LINE 16384
#define MAX_NUMBERS 64

typedef struct {
    uint32_t law, observer;
    AsvFixedTimeGains fixed_time;
    AsvReachingGains reaching;
    AsvObserverGains paper;
    AsvUniformObserverGains uniform;
    double max_substep;
    AsvVesselParams model, reference_model;
    int limits;
    AsvActuatorLimits limit;
    AsvPeriodicThrust thrust;
    double reference[8]; /* t0, eta_d0[3], nu_d0[3], max_step */
    double start, period;
    uint32_t timing; /* ASV_TIMING_* */
    int samples;
    uint32_t seen; /* bit k: header key k was read */
} Header;

static const char *file;
static int line_number;

static int fail(const char *what) {
    fprintf(stderr, "%s:%d: %s\n", file, line_number, what);
    return 1;
}

static int check(AsvStatus status, const char *what) {
    if (status == ASV_OK) return 0;
    char message[512];
    asv_last_error_message(message, sizeof message);
    fprintf(stderr, "%s:%d: %s failed (%d): %s\n", file, line_number, what, status, message);
    return 1;
}

/* Equal bit for bit (so -0.0 and 0.0 differ, as the corpus writes them). */
static int same(const double *got, const double *want, int n, const char *what) {
    if (memcmp(got, want, (size_t)n * sizeof(double)) == 0) return 0;
    for (int i = 0; i < n; i++)
        if (memcmp(&got[i], &want[i], sizeof(double)) != 0)
            fprintf(stderr, "%s:%d: %s[%d] = %.17g, the corpus has %.17g\n", file, line_number,
                    what, i, got[i], want[i]);
    return 1;
}

/* The numbers after the keyword; their count, or -1 if one does not parse. */
static int numbers(char *rest, double *out) {
    int n = 0;
    for (char *w = strtok(rest, " \t\n"); w; w = strtok(NULL, " \t\n")) {
        char *end;
        if (n == MAX_NUMBERS) return -1;
        out[n] = strtod(w, &end);
        if (*end != '\0') return -1;
        n++;
    }
    return n;
}

static void copy(double *dst, const double *src, int n) { memcpy(dst, src, (size_t)n * sizeof(double)); }

static void vessel(AsvVesselParams *p, const double *x) {
    /* The declaration order of the `model` line (docs/conformance.md). */
    double *f[23] = {&p->m, &p->i_z, &p->x_g, &p->x_u_dot, &p->y_v_dot, &p->y_r_dot,
                     &p->n_v_dot, &p->n_r_dot, &p->x_u, &p->x_abs_u_u, &p->x_uuu, &p->y_v,
                     &p->y_abs_v_v, &p->y_abs_r_v, &p->y_r, &p->y_abs_v_r, &p->y_abs_r_r,
                     &p->n_v, &p->n_abs_v_v, &p->n_abs_r_v, &p->n_r, &p->n_abs_v_r,
                     &p->n_abs_r_r};
    for (int i = 0; i < 23; i++) *f[i] = x[i];
}

#define HEADER_KEYS 19

/* One header line into h; 0 if it was one, 1 on a bad line, -1 if not a header key. */
static int header_line(Header *h, const char *key, const double *x, int n) {
    static const struct { const char *key; int n; } keys[] = {
        {"law", 1}, {"observer", 1}, {"fixed_time", 7}, {"reaching", 4}, {"paper_observer", 12},
        {"uniform_observer", 12}, {"max_substep", 1}, {"model", 23}, {"limits", 1},
        {"magnitude", 3}, {"rate", 3}, {"anti_windup", 1}, {"reference_model", 23},
        {"reference_thrust", 4}, {"reference", 8}, {"start", 1}, {"period", 1}, {"timing", 1},
        {"samples", 1}};
    int k = -1;
    for (int i = 0; i < HEADER_KEYS; i++)
        if (strcmp(key, keys[i].key) == 0) k = i;
    if (k < 0) return -1;
    if (n != keys[k].n) return fail("a header line with the wrong count of numbers");
    if (h->seen & (1u << k)) return fail("a header key given twice");
    h->seen |= 1u << k;
    /* The kinds, flags and counts are whole numbers in range. */
    static const double most[] = {2, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 1e6};
    if (most[k] > 0 && !(x[0] >= 0 && x[0] <= most[k] && x[0] == (double)(long)x[0]))
        return fail("a kind, flag or count that is not a whole number in range");
    switch (k) {
    case 0: h->law = (uint32_t)x[0]; break;
    case 1: h->observer = (uint32_t)x[0]; break;
    case 2:
        h->fixed_time = (AsvFixedTimeGains){x[0], x[1], x[2], x[3], x[4], x[5], x[6]};
        break;
    case 3: h->reaching = (AsvReachingGains){x[0], x[1], x[2], x[3]}; break;
    case 4:
        copy(h->paper.lambda_1, x, 3), copy(h->paper.lambda_2, x + 3, 3);
        copy(h->paper.beta, x + 6, 3), copy(h->paper.gamma, x + 9, 3);
        break;
    case 5:
        copy(h->uniform.k_1, x, 3), copy(h->uniform.k_2, x + 3, 3);
        copy(h->uniform.mu_1, x + 6, 3), copy(h->uniform.mu_2, x + 9, 3);
        break;
    case 6: h->max_substep = x[0]; break;
    case 7: vessel(&h->model, x); break;
    case 8: h->limits = (int)x[0]; break;
    case 9: copy(h->limit.magnitude, x, 3); break;
    case 10: copy(h->limit.rate, x, 3); break;
    case 11: h->limit.anti_windup = (int32_t)x[0]; break;
    case 12: vessel(&h->reference_model, x); break;
    case 13: h->thrust = (AsvPeriodicThrust){x[0], x[1], x[2], x[3]}; break;
    case 14: copy(h->reference, x, 8); break;
    case 15: h->start = x[0]; break;
    case 16: h->period = x[0]; break;
    case 17: h->timing = (uint32_t)x[0]; break;
    default: h->samples = (int)x[0]; break;
    }
    return 0;
}

typedef struct {
    Header h;
    AsvController *controller;
    AsvReferenceModel *reference;
    AsvDesired advanced; /* what the last asv_reference_advance returned */
    int samples;
} Replay;

static int start(Replay *r) {
    const Header *h = &r->h;
    AsvControllerConfig config = {h->law, h->fixed_time, h->reaching, h->observer,
                                  h->paper, h->uniform, h->max_substep};
    if (check(asv_controller_new(&h->model, &config, &r->controller), "asv_controller_new"))
        return 1;
    if (h->limits && check(asv_controller_set_limits(r->controller, &h->limit), "set_limits"))
        return 1;
    if (check(asv_controller_set_timing(r->controller, h->timing), "asv_controller_set_timing"))
        return 1;
    if (check(asv_controller_reset(r->controller, h->start), "asv_controller_reset")) return 1;
    if (check(asv_reference_new(&h->reference_model, &h->thrust, h->reference[0],
                                (const double(*)[3])(h->reference + 1),
                                (const double(*)[3])(h->reference + 4), h->reference[7],
                                &r->reference),
              "asv_reference_new"))
        return 1;
    return 0;
}

/* After a reset (or at the start): no state, the clock at t. */
static int forgotten(Replay *r, double t) {
    double state[9], time;
    int32_t has = -1;
    if (check(asv_controller_state(r->controller, &state, &has), "asv_controller_state") ||
        check(asv_controller_time(r->controller, &time), "asv_controller_time"))
        return 1;
    if (has != 0) return fail("a state before the first step after a reset");
    return same(&time, &t, 1, "time after reset");
}

static int sample(Replay *r, const double *x) {
    /* dt, eta, nu, eta_d, nu_d, tau_d, theta_d, s, tau, limited, state[9], time */
    double dt = x[0];
    const double *eta = x + 1, *nu = x + 4, *s_want = x + 19, *tau_want = x + 22;
    const double *state_want = x + 26, *time_want = x + 35;
    AsvDesired d, of_model, fed;
    copy(fed.eta, x + 7, 3), copy(fed.nu, x + 10, 3), copy(fed.thrust, x + 13, 3);
    copy(fed.theta, x + 16, 3);
    if (check(asv_reference_desired(r->reference, &d), "asv_reference_desired")) return 1;
    if (same(d.eta, fed.eta, 3, "reference eta_d") || same(d.nu, fed.nu, 3, "reference nu_d") ||
        same(d.thrust, fed.thrust, 3, "reference tau_d") ||
        same(d.theta, fed.theta, 3, "reference theta_d"))
        return 1;
    if (r->samples > 0 && same((const double *)&r->advanced, (const double *)&fed, 12,
                               "asv_reference_advance's desired state"))
        return 1;
    if (check(asv_desired_of_model(&r->h.reference_model, (const double(*)[3])fed.eta,
                                   (const double(*)[3])fed.nu, (const double(*)[3])fed.thrust,
                                   &of_model),
              "asv_desired_of_model") ||
        same((const double *)&of_model, (const double *)&fed, 12, "asv_desired_of_model"))
        return 1;
    double s[3], tau[3], state[9], time;
    int32_t has = -1;
    if (check(asv_controller_surface(r->controller, (const double(*)[3])eta,
                                     (const double(*)[3])nu, &fed, &s),
              "asv_controller_surface") ||
        same(s, s_want, 3, "s"))
        return 1;
    if (check(asv_controller_step(r->controller, dt, (const double(*)[3])eta,
                                  (const double(*)[3])nu, &fed, &tau),
              "asv_controller_step") ||
        same(tau, tau_want, 3, "tau"))
        return 1;
    if (check(asv_controller_state(r->controller, &state, &has), "asv_controller_state") ||
        check(asv_controller_time(r->controller, &time), "asv_controller_time"))
        return 1;
    if (has != 1) return fail("no state after a step");
    if (same(state, state_want, 9, "state") || same(&time, time_want, 1, "time")) return 1;
    if (check(asv_reference_advance(r->reference, dt, &r->advanced), "asv_reference_advance"))
        return 1;
    r->samples++;
    return 0;
}

static int replay(const char *path) {
    static char text[MAX_LINE];
    double x[MAX_NUMBERS];
    Replay r = {0};
    int started = 0, named = 0, status = 0;
    FILE *f = fopen(path, "r");
    file = path, line_number = 0;
    if (!f) return fail("cannot open");
    while (status == 0 && fgets(text, sizeof text, f)) {
        line_number++;
        char *key = strtok(text, " \t\n");
        if (!key || key[0] == '#') continue;
        char *rest = key + strlen(key) + 1;
        if (strcmp(key, "case") == 0) {
            const char *name = strtok(rest, " \t\n"), *base = strrchr(path, '/');
            base = base ? base + 1 : path;
            size_t len = name ? strlen(name) : 0;
            if (!name || strncmp(base, name, len) != 0 || strcmp(base + len, ".txt") != 0)
                status = fail("`case` is not the file's name");
            named = 1;
            continue;
        }
        int n = numbers(rest, x);
        if (n < 0) {
            status = fail("a number that does not parse");
            continue;
        }
        if (!started) {
            int header = header_line(&r.h, key, x, n);
            if (header != -1) {
                status = header;
                continue;
            }
            /* The first event: every header key read, then the controller
             * and the reference model. */
            started = 1;
            if (r.h.seen != (1u << HEADER_KEYS) - 1) {
                status = fail("the header lacks a key (see docs/conformance.md)");
                continue;
            }
            if (r.h.samples < 1) {
                status = fail("`samples` must be at least 1");
                continue;
            }
            status = start(&r) || forgotten(&r, r.h.start);
        }
        if (status != 0) continue;
        if (strcmp(key, "reset") == 0 && n == 1) {
            status = check(asv_controller_reset(r.controller, x[0]), "reset") || forgotten(&r, x[0]);
        } else if (strcmp(key, "sample") == 0 && n == 36) {
            status = sample(&r, x);
        } else {
            status = fail("not a header line, a reset or a sample of 36 numbers");
        }
    }
    fclose(f);
    asv_controller_free(r.controller);
    asv_reference_free(r.reference);
    if (status == 0 && !started) status = fail("no event: a header without samples");
    if (status == 0 && !named) status = fail("no `case` line");
    if (status == 0 && r.samples != r.h.samples)
        status = fail("the count of sample lines is not `samples`");
    if (status == 0) printf("%s: %d samples equal bit for bit\n", path, r.samples);
    return status;
}

/* ASV_INVALID_KIND for a law and an observer out of range, and the message
 * truncated into a buffer of exactly `capacity` bytes. */
static int failure_paths(void) {
    file = "failure paths", line_number = 0;
    AsvVesselParams model;
    AsvControllerConfig config = {0};
    AsvController *c = NULL;
    asv_vessel_cybership2(&model);
    config.fixed_time = (AsvFixedTimeGains){0.3, 5, 5, 5, 5, 5, 5};
    config.reaching = (AsvReachingGains){4, 4, 0.1, 2};
    for (int i = 0; i < 3; i++) {
        config.paper_observer.lambda_1[i] = config.paper_observer.lambda_2[i] = 6;
        config.paper_observer.beta[i] = 9, config.paper_observer.gamma[i] = 0.3;
        config.uniform_observer.k_1[i] = config.uniform_observer.k_2[i] = 1;
        config.uniform_observer.mu_1[i] = config.uniform_observer.mu_2[i] = 1;
    }
    config.max_substep = 1e-3;
    config.law = 7;
    if (asv_controller_new(&model, &config, &c) != ASV_INVALID_KIND || c != NULL)
        return fail("law = 7 is not ASV_INVALID_KIND");
    size_t needed = asv_last_error_message(NULL, 0);
    char *whole = malloc(needed), *cut = malloc(8);
    if (!whole || !cut) return fail("out of memory");
    if (asv_last_error_message(whole, needed) != needed || strlen(whole) + 1 != needed ||
        strstr(whole, "`law` = 7") == NULL)
        return free(whole), free(cut), fail("the whole message");
    /* Exactly 8 bytes: 7 characters and the NUL, nothing written beyond. */
    if (asv_last_error_message(cut, 8) != needed || strlen(cut) != 7 ||
        strncmp(cut, whole, 7) != 0)
        return free(whole), free(cut), fail("the truncated message");
    free(whole), free(cut);
    config.law = ASV_LAW_FTDO_ISMC, config.observer = 5;
    if (asv_controller_new(&model, &config, &c) != ASV_INVALID_KIND || c != NULL)
        return fail("observer = 5 is not ASV_INVALID_KIND");
    config.observer = ASV_OBSERVER_PAPER;
    if (check(asv_controller_new(&model, &config, &c), "asv_controller_new")) return 1;
    int refused = asv_controller_set_timing(c, 2) == ASV_INVALID_KIND;
    size_t n = asv_last_error_message(NULL, 0);
    char *why = malloc(n);
    int named = why && asv_last_error_message(why, n) == n && strstr(why, "`timing` = 2");
    free(why);
    asv_controller_free(c);
    if (!refused || !named) return fail("timing = 2 is not ASV_INVALID_KIND naming `timing`");
    printf("ASV_INVALID_KIND for law 7, observer 5 and timing 2; the message truncated at capacity 8\n");
    return 0;
}

/* The paper's vessel and thrust the ABI hands out, against the numbers the
 * corpus's Section 5.3 case was written with (by the Rust crate). */
static int paper_values(const char *dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/ftuo-paper-section-5-3.txt", dir);
    Replay r = {0};
    static char text[MAX_LINE];
    double x[MAX_NUMBERS];
    FILE *f = fopen(path, "r");
    file = path, line_number = 0;
    if (!f) return fail("cannot open the Section 5.3 case");
    while (fgets(text, sizeof text, f)) {
        line_number++;
        char *key = strtok(text, " \t\n");
        if (!key || key[0] == '#' || strcmp(key, "case") == 0) continue;
        int n = numbers(key + strlen(key) + 1, x);
        if (n < 0 || header_line(&r.h, key, x, n) == -1) break;
    }
    fclose(f);
    AsvVesselParams cs2;
    AsvPeriodicThrust thrust;
    if (check(asv_vessel_cybership2(&cs2), "asv_vessel_cybership2") ||
        check(asv_periodic_thrust_paper(&thrust), "asv_periodic_thrust_paper"))
        return 1;
    if (same((const double *)&cs2, (const double *)&r.h.model, 23, "asv_vessel_cybership2") ||
        same((const double *)&thrust, (const double *)&r.h.thrust, 4, "asv_periodic_thrust_paper"))
        return 1;
    printf("asv_vessel_cybership2 and asv_periodic_thrust_paper: the corpus's Section 5.3 values\n");
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: conformance CASE.txt...\n");
        return 2;
    }
    if (failure_paths()) return 1;
    /* The folder of the first case holds the Section 5.3 case too. */
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", argv[1]);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0'; else snprintf(dir, sizeof dir, ".");
    if (paper_values(dir)) return 1;
    for (int i = 1; i < argc; i++)
        if (replay(argv[i])) return 1;
    return 0;
}
