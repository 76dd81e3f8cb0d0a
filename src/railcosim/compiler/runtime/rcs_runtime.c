/*
 * rcs_runtime.c -- hand-written FMI 2.0 Co-Simulation runtime of railcosim.
 *
 * This file is compiled as part of ONE translation unit together with the
 * generated "model_data.h" (sizes, tables, start values) and the CasADi
 * generated "model_casadi.c" (functions rcs_param, rcs_start, rcs_init,
 * rcs_ode, rcs_jvp).  See CONTRACT.md in this directory for the interface.
 *
 *     <modelIdentifier>.c:
 *         #include "model_data.h"
 *         #include "model_casadi.c"
 *         #include "rcs_runtime.c"
 *
 * Features
 *   - all FMI 2.0 functions (Model-Exchange ones return fmi2Error),
 *   - no global mutable state: every instance owns its data and work arrays,
 *   - adaptive Dormand-Prince 5(4) with FSAL, standard error control and the
 *     4th-order continuous extension for event location (method 1),
 *   - classic fixed-step Runge-Kutta 4 with cubic Hermite interpolation for
 *     event location (method 2),
 *   - state events located by an Illinois-modified regula falsi,
 *   - get/set/serialize FMU state (bit-exact), directional derivatives.
 *
 * Numerical references (coefficients are mathematical facts):
 *   J.R. Dormand, P.J. Prince: "A family of embedded Runge-Kutta formulae",
 *       J. Comp. Appl. Math. 6 (1980) 19-26.
 *   E. Hairer, S.P. Norsett, G. Wanner: "Solving Ordinary Differential
 *       Equations I", 2nd ed., Springer 1993, Sect. II.4 (step size control,
 *       starting step size) and II.6 (dense output of DOPRI5).
 *   M. Dowell, P. Jarratt: "A modified regula falsi method for computing the
 *       root of an equation", BIT 11 (1971) 168-174 (Illinois method).
 *
 * The per-DoStep path performs no memory allocation: all work arrays are
 * allocated in fmi2Instantiate.
 */

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"

/* The standard header attaches FMI2_Export to the declarations; we also put
 * default visibility on the definitions so that the functions are exported
 * even with -fvisibility=hidden and a header that does not do it. */
#if defined(__GNUC__) && !defined(_WIN32) && !defined(__CYGWIN__)
#define RCS_API __attribute__((visibility("default")))
#else
#define RCS_API
#endif

/* ------------------------------------------------------------------------ */
/* Sizes and compile-time consistency checks                                  */
/* ------------------------------------------------------------------------ */

#define RCS_N1(n) ((n) > 0 ? (n) : 1)
#define RCS_NX1 RCS_N1(RCS_NX)
#define RCS_NW1 RCS_N1(RCS_NW)
#define RCS_NZ1 RCS_N1(RCS_NZ)
#ifndef RCS_NEV
#define RCS_NEV 0 /* when-clauses with reinit() (rcs_event) */
#endif
#ifndef RCS_NLEVEL
#define RCS_NLEVEL 0 /* of those, level-triggered updates (Booleans through their own pre()) */
#endif
#define RCS_NG1 RCS_N1(RCS_NG)
#define RCS_NV1 RCS_N1(RCS_NV)
/* directional-derivative workspace: seeds of x and u, then d(dx), d(w) */
#define RCS_NJ1 RCS_N1(2 * RCS_NX + RCS_NU + RCS_NW)

/* negative array size = compile error when the generated tables are inconsistent */
typedef char rcs_check_nv[(RCS_NV == 2 * RCS_NX + RCS_NW + RCS_NU + RCS_NP + RCS_NPC) ? 1 : -1];
typedef char rcs_check_real[(sizeof(casadi_real) == sizeof(double) && sizeof(fmi2Real) == sizeof(double)) ? 1 : -1];
#ifdef RCS_SLOT_SOLVER_TOL
/* the solver parameter slots are indices into v[] that lie in the p block */
typedef char rcs_check_slot_tol[((RCS_SLOT_SOLVER_TOL) >= RCS_OFF_P && (RCS_SLOT_SOLVER_TOL) < RCS_OFF_PC) ? 1 : -1];
#endif
#ifdef RCS_SLOT_SOLVER_METHOD
typedef char rcs_check_slot_method[((RCS_SLOT_SOLVER_METHOD) >= RCS_OFF_P && (RCS_SLOT_SOLVER_METHOD) < RCS_OFF_PC) ? 1 : -1];
#endif
#ifdef RCS_SLOT_SOLVER_H
typedef char rcs_check_slot_h[((RCS_SLOT_SOLVER_H) >= RCS_OFF_P && (RCS_SLOT_SOLVER_H) < RCS_OFF_PC) ? 1 : -1];
#endif

/* ------------------------------------------------------------------------ */
/* Constants                                                                  */
/* ------------------------------------------------------------------------ */

#define RCS_INST_MAGIC   0x52435331u  /* "RCS1" */
#define RCS_STATE_MAGIC  0x52435353u  /* "RCSS" */
static const char rcs_ser_magic[8] = {'R', 'C', 'S', 'F', 'M', 'U', '2', '\0'};

#define RCS_MAX_STEPS        1000000L  /* internal steps (incl. rejected) per DoStep */
#define RCS_MAX_SW_PASSES    10        /* fix-point passes for relation values */
#define RCS_MAX_SAME_EVENTS  100       /* chattering guard */
#define RCS_MAX_ROOT_ITER    300       /* event location iterations */
#define RCS_NL_TOL           1e-6      /* limit for nl_res */
#define RCS_INIT_TOL         1e-8      /* limit for init_res (scaled by 1+max|x|) */
#define RCS_DEFAULT_TOL      1e-6

enum { RCS_MODE_INSTANTIATED = 1, RCS_MODE_INIT = 2, RCS_MODE_STEP = 3,
       RCS_MODE_TERMINATED = 4, RCS_MODE_ERROR = 5 };
#define RCS_M(mode) (1u << (mode))
#define RCS_M_ANY (RCS_M(RCS_MODE_INSTANTIATED) | RCS_M(RCS_MODE_INIT) | RCS_M(RCS_MODE_STEP) | \
                   RCS_M(RCS_MODE_TERMINATED) | RCS_M(RCS_MODE_ERROR))

/* log categories */
#define RCS_LOG_ALL    1u
#define RCS_LOG_ERROR  2u
#define RCS_LOG_EVENTS 4u

/* evaluation return codes */
#define RCS_EV_OK      0
#define RCS_EV_FAIL    1  /* CasADi function returned nonzero */
#define RCS_EV_NONFIN  2  /* NaN/Inf in dx, w or g */
#define RCS_EV_NL      3  /* nonlinear block did not converge */

/* Dormand-Prince 5(4) tableau (Dormand & Prince 1980; HNW I, Table II.5.2) */
#define DP_C2 (1.0 / 5.0)
#define DP_C3 (3.0 / 10.0)
#define DP_C4 (4.0 / 5.0)
#define DP_C5 (8.0 / 9.0)
#define DP_A21 (1.0 / 5.0)
#define DP_A31 (3.0 / 40.0)
#define DP_A32 (9.0 / 40.0)
#define DP_A41 (44.0 / 45.0)
#define DP_A42 (-56.0 / 15.0)
#define DP_A43 (32.0 / 9.0)
#define DP_A51 (19372.0 / 6561.0)
#define DP_A52 (-25360.0 / 2187.0)
#define DP_A53 (64448.0 / 6561.0)
#define DP_A54 (-212.0 / 729.0)
#define DP_A61 (9017.0 / 3168.0)
#define DP_A62 (-355.0 / 33.0)
#define DP_A63 (46732.0 / 5247.0)
#define DP_A64 (49.0 / 176.0)
#define DP_A65 (-5103.0 / 18656.0)
#define DP_B1 (35.0 / 384.0)
#define DP_B3 (500.0 / 1113.0)
#define DP_B4 (125.0 / 192.0)
#define DP_B5 (-2187.0 / 6784.0)
#define DP_B6 (11.0 / 84.0)
/* error coefficients e_i = b_i - bhat_i */
#define DP_E1 (71.0 / 57600.0)
#define DP_E3 (-71.0 / 16695.0)
#define DP_E4 (71.0 / 1920.0)
#define DP_E5 (-17253.0 / 339200.0)
#define DP_E6 (22.0 / 525.0)
#define DP_E7 (-1.0 / 40.0)
/* dense output (continuous extension of order 4), HNW I, Sect. II.6 */
#define DP_D1 (-12715105075.0 / 11282082432.0)
#define DP_D3 (87487479700.0 / 32700410799.0)
#define DP_D4 (-10690763975.0 / 1880347072.0)
#define DP_D5 (701980252875.0 / 199316789632.0)
#define DP_D6 (-1453857185.0 / 822651844.0)
#define DP_D7 (69997945.0 / 29380423.0)

/* ------------------------------------------------------------------------ */
/* Instance data                                                              */
/* ------------------------------------------------------------------------ */

/* Everything that makes up the dynamic state of an instance.  Plain data
 * (no pointers) so that FMU states are a memcpy and serialization is a byte
 * copy. */
typedef struct {
    double v[RCS_NV1];      /* all Real slots */
    double sw[RCS_NZ1];     /* frozen truth values of the relations */
    double zg[RCS_NG1];     /* guess of the nonlinear block iteration variables */
    double g[RCS_NZ1];      /* indicators at the current point (consistent with v, sw) */
    double time;            /* internal time */
    double tolerance;       /* fmi2SetupExperiment tolerance */
    double start_time;
    double stop_time;
    double h_next;          /* proposed next DOPRI step (0: unknown) */
    double t_last_event;
    long   n_steps;         /* statistics: accepted internal steps */
    long   n_events;        /* statistics: located events */
    int    n_same_events;   /* events at (numerically) the same time */
    int    have_last_event;
    int    assert_warned;   /* a level-warning assert has been reported */
    int    tol_defined;
    int    stop_defined;
    int    mode;
    int    need_eval;       /* inputs/parameters changed: v (dx, w) not current */
} rcs_dyn_t;

typedef struct {
    unsigned magic;
    rcs_dyn_t d;
} rcs_fmustate_t;

typedef struct {
    unsigned magic;
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory alloc_mem;
    fmi2CallbackFreeMemory free_mem;
    fmi2ComponentEnvironment env;
    char* name;
    unsigned log_mask;

    rcs_dyn_t d;

    /* CasADi work arrays */
    const casadi_real** arg;
    casadi_real** res;
    casadi_int* iw;
    casadi_real* cw;

    /* integrator scratch (one block, sliced) */
    double* buf;
    double *k2, *k3, *k4, *k5, *k6, *k7;
    double *xs, *xn, *xb, *fd;
    double *wd, *w7;
    double *gd, *g7, *ga, *gb;
    double *swp; /* switches before the event being applied */
    double *zs;
    double *jac;
} rcs_inst_t;

/* ------------------------------------------------------------------------ */
/* Logging                                                                    */
/* ------------------------------------------------------------------------ */

static const char* rcs_cat_name(unsigned cat)
{
    if (cat == RCS_LOG_ERROR) return "logError";
    if (cat == RCS_LOG_EVENTS) return "logEvents";
    return "logAll";
}

static void rcs_log(const rcs_inst_t* I, fmi2Status st, unsigned cat, const char* fmt, ...)
{
    char raw[1024];
    char esc[2048];
    size_t i, j;
    va_list ap;
    if (I == NULL || I->logger == NULL) return;
    if (st != fmi2Error && st != fmi2Fatal) {
        if (!(I->log_mask & (cat | RCS_LOG_ALL))) return;
    }
    va_start(ap, fmt);
    vsnprintf(raw, sizeof(raw), fmt, ap);
    va_end(ap);
    /* the logger may interpret the message as a printf format: escape '%' */
    for (i = 0, j = 0; raw[i] != '\0' && j + 2 < sizeof(esc); i++) {
        esc[j++] = raw[i];
        if (raw[i] == '%') esc[j++] = '%';
    }
    esc[j] = '\0';
    I->logger(I->env, I->name ? I->name : "?", st, rcs_cat_name(cat), esc);
}

#define RCS_ERR(I, ...) rcs_log((I), fmi2Error, RCS_LOG_ERROR, __VA_ARGS__)

static const char* rcs_mode_name(int mode)
{
    switch (mode) {
    case RCS_MODE_INSTANTIATED: return "instantiated";
    case RCS_MODE_INIT: return "initialization mode";
    case RCS_MODE_STEP: return "step mode";
    case RCS_MODE_TERMINATED: return "terminated";
    case RCS_MODE_ERROR: return "error";
    default: return "unknown";
    }
}

static rcs_inst_t* rcs_get(fmi2Component c)
{
    rcs_inst_t* I = (rcs_inst_t*)c;
    if (I == NULL || I->magic != RCS_INST_MAGIC) return NULL;
    return I;
}

static int rcs_mode_ok(const rcs_inst_t* I, const char* fn, unsigned mask)
{
    if (I->d.mode >= 1 && I->d.mode <= 5 && (mask & RCS_M(I->d.mode))) return 1;
    RCS_ERR(I, "%s: not allowed in state '%s'", fn, rcs_mode_name(I->d.mode));
    return 0;
}

static const char* rcs_slot_name(int slot)
{
    if (slot < 0 || slot >= RCS_NV) return "?";
    return rcs_real_name[slot] ? rcs_real_name[slot] : "?";
}

/* ------------------------------------------------------------------------ */
/* Small helpers                                                              */
/* ------------------------------------------------------------------------ */

static double rcs_rel(int kind, double g)
{
    switch (kind) {
    case 0: return g > 0.0 ? 1.0 : 0.0;
    case 1: return g >= 0.0 ? 1.0 : 0.0;
    case 2: return g < 0.0 ? 1.0 : 0.0;
    case 3: return g <= 0.0 ? 1.0 : 0.0;
    default: return 0.0;
    }
}

/* index of the first relation whose truth value at indicators g differs
 * from sw, or -1 */
static int rcs_first_change(const double* sw, const double* g)
{
    int k;
    for (k = 0; k < RCS_NZ; k++)
        if (rcs_rel(rcs_zc_kind[k], g[k]) != sw[k]) return k;
    return -1;
}

/* lo <= r < lo + n, written as a function so that empty ranges (n == 0)
 * do not trigger "comparison is always false" warnings */
static int rcs_vr_in(fmi2ValueReference r, long lo, long n)
{
    return (long)r >= lo && (long)r < lo + n;
}

static double rcs_time_tol(double t)
{
    return 1e-12 * fmax(1.0, fabs(t)) + 1e-14;
}

static double rcs_par_tol(const rcs_inst_t* I)
{
#ifdef RCS_SLOT_SOLVER_TOL
    return I->d.v[RCS_SLOT_SOLVER_TOL];
#else
    (void)I;
    return 0.0;
#endif
}

static int rcs_par_method(const rcs_inst_t* I)
{
#ifdef RCS_SLOT_SOLVER_METHOD
    double m = I->d.v[RCS_SLOT_SOLVER_METHOD];
    if (m == 1.0) return 1;
    if (m == 2.0) return 2;
    return 0;
#else
    (void)I;
    return 1;
#endif
}

static double rcs_par_h(const rcs_inst_t* I)
{
#ifdef RCS_SLOT_SOLVER_H
    double h = I->d.v[RCS_SLOT_SOLVER_H];
    return (h > 0.0 && isfinite(h)) ? h : 0.0;
#else
    (void)I;
    return 0.0;
#endif
}

/* Effective local error target of the adaptive integrator.  The FMI tolerance
 * (or _solver_tol) is read as the target for the *global* relative error; an
 * embedded Runge-Kutta pair controls the error per step, and on long or
 * oscillatory runs the global error exceeds the local target by one to two
 * orders of magnitude, so steps are controlled to RCS_LOCAL_TOL_FACTOR*tol. */
#define RCS_LOCAL_TOL_FACTOR 0.1
static double rcs_eff_tol(const rcs_inst_t* I)
{
    double t = rcs_par_tol(I);
    if (!(t > 0.0)) t = (I->d.tol_defined && I->d.tolerance > 0.0) ? I->d.tolerance : RCS_DEFAULT_TOL;
    return RCS_LOCAL_TOL_FACTOR * t;
}

/* ------------------------------------------------------------------------ */
/* Model evaluation                                                           */
/* ------------------------------------------------------------------------ */

/* Evaluate rcs_ode at (t, x) with the instance's u, p, pc, sw, zg.
 * strict: check finiteness of dx, w, g and nl_res, log errors.
 * On success zs is stored as the next zg. */
/* 1 when every entry of the three arrays is finite.  One pass of additions: a NaN or an
 * infinity makes the sum non-finite; a finite sum that overflows only sends the caller to
 * its per-entry scan, which then finds nothing.  (About ten times cheaper than isfinite()
 * on each of the ~1000 entries of a large model at every stage of every step.) */
static int rcs_all_finite(const double* a, int na, const double* b, int nb, const double* c,
                          int nc)
{
    double s0 = 0.0, s1 = 0.0;
    int i;
    for (i = 0; i + 1 < na; i += 2) { s0 += a[i]; s1 += a[i + 1]; }
    if (i < na) s0 += a[i];
    for (i = 0; i + 1 < nb; i += 2) { s0 += b[i]; s1 += b[i + 1]; }
    if (i < nb) s0 += b[i];
    for (i = 0; i < nc; i++) s0 += c[i];
    return isfinite(s0 + s1) ? 1 : 0;
}

static int rcs_eval(rcs_inst_t* I, double t, const double* x, double* dx, double* w,
                    double* g, int strict)
{
    rcs_dyn_t* d = &I->d;
    double tt = t;
    double nlres = 0.0;
    int i, rc;
    I->arg[0] = x;
    I->arg[1] = d->v + RCS_OFF_U;
    I->arg[2] = d->v + RCS_OFF_P;
    I->arg[3] = d->v + RCS_OFF_PC;
    I->arg[4] = &tt;
    I->arg[5] = d->sw;
    I->arg[6] = d->zg;
    I->res[0] = dx;
    I->res[1] = w;
    I->res[2] = g;
    I->res[3] = I->zs;
    I->res[4] = &nlres;
    rc = rcs_ode(I->arg, I->res, I->iw, I->cw, 0);
    if (rc != 0) {
        if (strict) RCS_ERR(I, "evaluation of the model equations (rcs_ode) failed at t=%.17g", t);
        return RCS_EV_FAIL;
    }
#if RCS_NPHASE > 0
    /* initial() and terminal(): indicators that no integration step can cross, held by the
     * mode; their switches flip in the events that end the initialization
     * (fmi2ExitInitializationMode) and the run (fmi2Terminate) */
    for (i = 0; i < RCS_NPHASE; i++) {
        int on = rcs_phase_kind[i] == 1
                     ? (d->mode == RCS_MODE_INSTANTIATED || d->mode == RCS_MODE_INIT)
                     : d->mode == RCS_MODE_TERMINATED;
        g[rcs_phase_rel[i]] = on ? 1.0 : -1.0;
    }
#endif
    if (strict && !rcs_all_finite(dx, RCS_NX, w, RCS_NW, g, RCS_NZ)) {
        /* slow path only on failure.  A violated level-error assert of the same evaluation
         * is the cause to report (e.g. a function's assert on the argument of a sqrt). */
        for (i = 0; i < RCS_NA; i++) {
            int slot = rcs_assert_slot[i];
            double value = (slot >= RCS_OFF_W && slot < RCS_OFF_W + RCS_NW) ? w[slot - RCS_OFF_W]
                                                                           : d->v[slot];
            if (rcs_assert_level[i] == 0 && !(value >= 0.5)) {
                RCS_ERR(I, "assertion failed at t=%.17g: %s (condition '%s')", t,
                        rcs_assert_text[i], rcs_assert_cond[i]);
                return RCS_EV_NONFIN;
            }
        }
        /* name the first non-finite variable */
        for (i = 0; i < RCS_NX; i++) {
            if (!isfinite(dx[i])) {
                RCS_ERR(I, "variable '%s' is %s at t=%.17g", rcs_slot_name(RCS_OFF_DX + i),
                        isnan(dx[i]) ? "NaN" : "Inf", t);
                return RCS_EV_NONFIN;
            }
        }
        for (i = 0; i < RCS_NW; i++) {
            if (!isfinite(w[i])) {
                RCS_ERR(I, "variable '%s' is %s at t=%.17g", rcs_slot_name(RCS_OFF_W + i),
                        isnan(w[i]) ? "NaN" : "Inf", t);
                return RCS_EV_NONFIN;
            }
        }
        for (i = 0; i < RCS_NZ; i++) {
            if (!isfinite(g[i])) {
                RCS_ERR(I, "zero-crossing function of relation '%s' is %s at t=%.17g",
                        rcs_zc_text[i] ? rcs_zc_text[i] : "?", isnan(g[i]) ? "NaN" : "Inf", t);
                return RCS_EV_NONFIN;
            }
        }
    }
    if (!(nlres <= RCS_NL_TOL)) {
        if (strict) RCS_ERR(I, "nonlinear system failed to converge at t=%.17g (residual %g)", t, nlres);
        return RCS_EV_NL;
    }
    for (i = 0; i < RCS_NG; i++)
        if (isfinite(I->zs[i])) d->zg[i] = I->zs[i];
    return RCS_EV_OK;
}

/* Fix-point of the relation truth values at (t, x): evaluate with the current
 * sw, set sw from the indicators, repeat until stable.  On return dx, w, g
 * belong to the final sw.  strict: see rcs_eval; in non-strict mode a
 * non-converged iteration is only a warning. */
static fmi2Status rcs_sw_fixpoint(rcs_inst_t* I, double t, const double* x, double* dx,
                                  double* w, double* g, int strict, int log_events)
{
    rcs_dyn_t* d = &I->d;
    int pass, k, rc, changed = -1;
    for (pass = 0; pass < RCS_MAX_SW_PASSES; pass++) {
        rc = rcs_eval(I, t, x, dx, w, g, strict);
        if (rc != RCS_EV_OK) {
            if (strict) return fmi2Error;
            if (rc == RCS_EV_FAIL) {
                RCS_ERR(I, "evaluation of the model equations (rcs_ode) failed at t=%.17g", t);
                return fmi2Error;
            }
        }
        changed = rcs_first_change(d->sw, g);
        if (changed < 0) return fmi2OK;
        for (k = 0; k < RCS_NZ; k++) {
            double s = rcs_rel(rcs_zc_kind[k], g[k]);
            if (s != d->sw[k]) {
                if (log_events)
                    rcs_log(I, fmi2OK, RCS_LOG_EVENTS, "t=%.17g: relation '%s' becomes %s",
                            t, rcs_zc_text[k] ? rcs_zc_text[k] : "?", s != 0.0 ? "true" : "false");
                d->sw[k] = s;
            }
        }
    }
    /* last pass changed sw: one final evaluation for consistent outputs */
    rc = rcs_eval(I, t, x, dx, w, g, strict);
    if (rc != RCS_EV_OK && (strict || rc == RCS_EV_FAIL)) {
        if (!strict) RCS_ERR(I, "evaluation of the model equations (rcs_ode) failed at t=%.17g", t);
        return fmi2Error;
    }
    changed = rcs_first_change(d->sw, g);
    if (changed < 0) return fmi2OK;
    if (strict) {
        RCS_ERR(I, "event iteration did not converge after %d passes at t=%.17g (relation '%s')",
                RCS_MAX_SW_PASSES, t, rcs_zc_text[changed] ? rcs_zc_text[changed] : "?");
        return fmi2Error;
    }
    rcs_log(I, fmi2Warning, RCS_LOG_ALL,
            "relation values did not settle before initialization at t=%.17g (relation '%s')",
            t, rcs_zc_text[changed] ? rcs_zc_text[changed] : "?");
    return fmi2OK;
}

/* Full initialization from p, u and the start time (idempotent). */
static fmi2Status rcs_event_iteration(rcs_inst_t* I, double tb);
static fmi2Status rcs_check_asserts(rcs_inst_t* I);

static fmi2Status rcs_initialize(rcs_inst_t* I)
{
    rcs_dyn_t* d = &I->d;
    double* v = d->v;
    double t = d->time;
    double init_res = 0.0, xmax = 0.0, xstart = 0.0, tol;
    int i, rc;

    /* solver settings */
    tol = rcs_par_tol(I);
    if (!(tol >= 0.0) || !isfinite(tol)) {
        RCS_ERR(I, "parameter _solver_tol = %g is invalid (must be >= 0)", tol);
        return fmi2Error;
    }
    if (rcs_par_method(I) == 0) {
        RCS_ERR(I, "parameter _solver_method must be 1 (Dormand-Prince 5(4)) or 2 (RK4)");
        return fmi2Error;
    }
    if (d->tol_defined && !(d->tolerance > 0.0 && isfinite(d->tolerance)) && !(tol > 0.0)) {
        RCS_ERR(I, "tolerance %g given in fmi2SetupExperiment is invalid", d->tolerance);
        return fmi2Error;
    }

    /* calculated parameters */
    I->arg[0] = v + RCS_OFF_P;
    I->res[0] = v + RCS_OFF_PC;
    if (rcs_param(I->arg, I->res, I->iw, I->cw, 0) != 0) {
        RCS_ERR(I, "evaluation of the calculated parameters (rcs_param) failed");
        return fmi2Error;
    }
    for (i = 0; i < RCS_NPC; i++) {
        if (!isfinite(v[RCS_OFF_PC + i])) {
            RCS_ERR(I, "variable '%s' is %s at t=%.17g", rcs_slot_name(RCS_OFF_PC + i),
                    isnan(v[RCS_OFF_PC + i]) ? "NaN" : "Inf", t);
            return fmi2Error;
        }
    }

    /* start values of states and iteration variables */
    I->arg[0] = v + RCS_OFF_P;
    I->arg[1] = v + RCS_OFF_PC;
    I->res[0] = v + RCS_OFF_X;
    I->res[1] = d->zg;
    if (rcs_start(I->arg, I->res, I->iw, I->cw, 0) != 0) {
        RCS_ERR(I, "evaluation of the start values (rcs_start) failed");
        return fmi2Error;
    }
    for (i = 0; i < RCS_NX; i++) {
        if (!isfinite(v[RCS_OFF_X + i])) {
            RCS_ERR(I, "start value of '%s' is %s", rcs_slot_name(RCS_OFF_X + i),
                    isnan(v[RCS_OFF_X + i]) ? "NaN" : "Inf");
            return fmi2Error;
        }
    }
    for (i = 0; i < RCS_NG; i++)
        if (!isfinite(d->zg[i])) d->zg[i] = 0.0;

    /* relation values at the start point (lenient) */
    for (i = 0; i < RCS_NZ1; i++) d->sw[i] = 0.0;
    if (rcs_sw_fixpoint(I, t, v + RCS_OFF_X, v + RCS_OFF_DX, v + RCS_OFF_W, d->g, 0, 0) != fmi2OK)
        return fmi2Error;

    /* initial equations */
    for (i = 0; i < RCS_NX; i++)
        if (fabs(v[RCS_OFF_X + i]) > xstart) xstart = fabs(v[RCS_OFF_X + i]);
    {
        double tt = t;
        memcpy(I->xs, v + RCS_OFF_X, sizeof(double) * RCS_NX1);
        I->arg[0] = I->xs;
        I->arg[1] = v + RCS_OFF_U;
        I->arg[2] = v + RCS_OFF_P;
        I->arg[3] = v + RCS_OFF_PC;
        I->arg[4] = &tt;
        I->arg[5] = d->sw;
        I->arg[6] = d->zg;
        I->res[0] = I->xn;
        I->res[1] = &init_res;
        rc = rcs_init(I->arg, I->res, I->iw, I->cw, 0);
    }
    if (rc != 0) {
        RCS_ERR(I, "initialization failed: evaluation of rcs_init failed at t=%.17g", t);
        return fmi2Error;
    }
    for (i = 0; i < RCS_NX; i++) {
        if (!isfinite(I->xn[i])) {
            RCS_ERR(I, "initialization failed: variable '%s' is %s at t=%.17g",
                    rcs_slot_name(RCS_OFF_X + i), isnan(I->xn[i]) ? "NaN" : "Inf", t);
            return fmi2Error;
        }
        if (fabs(I->xn[i]) > xmax) xmax = fabs(I->xn[i]);
    }
    /* the tolerance grows with the size of the solution (rounding of its terms), but a
     * solution more than 1e3 times the start values' size does not widen it further: a
     * Newton iteration that diverged on a singular system (x + y = 1, 3x + 3y = 2 ends
     * near 1e16 with residuals 1 and 2) must not pass as converged */
    if (xmax > 1e3 * (1.0 + xstart)) xmax = 1e3 * (1.0 + xstart);
    if (!(init_res <= RCS_INIT_TOL * (1.0 + xmax))) {
        RCS_ERR(I, "initialization failed: residual of the initial equations %g > %g at t=%.17g "
                   "(inconsistent or singular initial equations?)",
                init_res, RCS_INIT_TOL * (1.0 + xmax), t);
        return fmi2Error;
    }
    memcpy(v + RCS_OFF_X, I->xn, sizeof(double) * RCS_NX);

    /* consistent relation values and outputs */
    if (rcs_sw_fixpoint(I, t, v + RCS_OFF_X, v + RCS_OFF_DX, v + RCS_OFF_W, d->g, 1, 1) != fmi2OK)
        return fmi2Error;
#if RCS_NEV > 0
    /* the initial tick of sample(): relations flagged in rcs_zc_init_edge count as false
     * before initialization, so their clauses fire now; all others as they are.  The
     * level-triggered updates (Booleans defined through their own pre()) settle here. */
    {
        int k, any = RCS_NLEVEL > 0;
        for (k = 0; k < RCS_NZ; k++) {
            I->swp[k] = rcs_zc_init_edge[k] ? 0.0 : d->sw[k];
            any |= rcs_zc_init_edge[k];
        }
        if (any && rcs_event_iteration(I, t) != fmi2OK) return fmi2Error;
    }
#endif

    d->h_next = 0.0;
    d->n_same_events = 0;
    d->have_last_event = 0;
    d->t_last_event = 0.0;
    d->n_steps = 0;
    d->n_events = 0;
    d->need_eval = 0;
    return fmi2OK;
}

/* Bring v (dx, w) up to date after inputs/parameters changed. */
static fmi2Status rcs_ensure(rcs_inst_t* I)
{
    rcs_dyn_t* d = &I->d;
    fmi2Status st;
    if (!d->need_eval) return fmi2OK;
    if (d->mode == RCS_MODE_INIT) {
        st = rcs_initialize(I);
    } else if (d->mode == RCS_MODE_STEP) {
        /* inputs changed at a communication point: relations may switch */
        st = rcs_sw_fixpoint(I, d->time, d->v + RCS_OFF_X, d->v + RCS_OFF_DX, d->v + RCS_OFF_W,
                             d->g, 1, 1);
    } else {
        return fmi2OK;
    }
    if (st == fmi2OK) d->need_eval = 0;
    return st;
}

/* ------------------------------------------------------------------------ */
/* Integration                                                                */
/* ------------------------------------------------------------------------ */

/* State at t0 + theta*h of the current step.  method 1: DOPRI5 dense output
 * (x0 = v[x], k1 = v[dx], k3..k7, x1 = xn); method 2: cubic Hermite between
 * (x0, k1) and (xn, k7). */
static void rcs_interp(const rcs_inst_t* I, int method, double h, double th, double* out)
{
    const double* x0 = I->d.v + RCS_OFF_X;
    const double* k1 = I->d.v + RCS_OFF_DX;
    const double* x1 = I->xn;
    int i;
    if (method == 1) {
        double s = 1.0 - th;
        for (i = 0; i < RCS_NX; i++) {
            double r2 = x1[i] - x0[i];
            double r3 = h * k1[i] - r2;
            double r4 = r2 - h * I->k7[i] - r3;
            double r5 = h * (DP_D1 * k1[i] + DP_D3 * I->k3[i] + DP_D4 * I->k4[i] +
                             DP_D5 * I->k5[i] + DP_D6 * I->k6[i] + DP_D7 * I->k7[i]);
            out[i] = x0[i] + th * (r2 + s * (r3 + th * (r4 + s * r5)));
        }
    } else {
        double s = 1.0 - th;
        double h00 = (1.0 + 2.0 * th) * s * s;
        double h10 = th * s * s;
        double h01 = th * th * (3.0 - 2.0 * th);
        double h11 = th * th * (th - 1.0);
        for (i = 0; i < RCS_NX; i++)
            out[i] = h00 * x0[i] + h10 * h * k1[i] + h01 * x1[i] + h11 * h * I->k7[i];
    }
}

/* Locate the earliest relation change in (t0, t0+h].  d->g are the
 * indicators at t0 (consistent with sw), g1 those at t0+h.  On success
 * *tb is the right end of the final bracket, I->xb the interpolated state
 * and I->gb the indicators there (with the old sw). */
static fmi2Status rcs_locate(rcs_inst_t* I, int method, double t0, double h, const double* g1,
                             double* tb_out)
{
    rcs_dyn_t* d = &I->d;
    double ta = t0, tb = t0 + h;
    double wa = 1.0, wb = 1.0;
    double tolt = rcs_time_tol(t0 + h);
    int last_side = 0, nslow = 0, bisect = 0, it, k;

    memcpy(I->ga, d->g, sizeof(double) * RCS_NZ1);
    memcpy(I->gb, g1, sizeof(double) * RCS_NZ1);

    for (it = 0; it < RCS_MAX_ROOT_ITER; it++) {
        double width = tb - ta, tm, delta;
        if (width <= tolt) break;
        tm = tb;
        if (!bisect) {
            for (k = 0; k < RCS_NZ; k++) {
                int kind = rcs_zc_kind[k];
                if (rcs_rel(kind, I->ga[k]) == d->sw[k] && rcs_rel(kind, I->gb[k]) != d->sw[k]) {
                    double fa = wa * I->ga[k], fb = wb * I->gb[k];
                    double den = fa - fb, s;
                    if (den != 0.0 && isfinite(den))
                        s = ta + width * (fa / den);
                    else
                        s = ta + 0.5 * width;
                    if (!(s >= ta)) s = ta;
                    if (s < tm) tm = s;
                }
            }
        } else {
            tm = ta + 0.5 * width;
        }
        delta = 0.5 * tolt;
        if (delta > 0.25 * width) delta = 0.25 * width;
        if (tm < ta + delta) tm = ta + delta;
        if (tm > tb - delta) tm = tb - delta;

        rcs_interp(I, method, h, (tm - t0) / h, I->xb);
        if (rcs_eval(I, tm, I->xb, I->fd, I->wd, I->gd, 1) != RCS_EV_OK) return fmi2Error;

        if (rcs_first_change(d->sw, I->gd) >= 0) {
            tb = tm;
            memcpy(I->gb, I->gd, sizeof(double) * RCS_NZ1);
            wb = 1.0;
            if (last_side == 2) wa *= 0.5;
            last_side = 2;
        } else {
            ta = tm;
            memcpy(I->ga, I->gd, sizeof(double) * RCS_NZ1);
            wa = 1.0;
            if (last_side == 1) wb *= 0.5;
            last_side = 1;
        }
        /* safeguard: fall back to bisection when the bracket shrinks slowly */
        if (tb - ta > 0.5 * width) nslow++; else nslow = 0;
        bisect = (nslow >= 2);
    }
    /* state and indicators at the right end of the bracket */
    if (tb != t0 + h) {
        rcs_interp(I, method, h, (tb - t0) / h, I->xb);
        if (rcs_eval(I, tb, I->xb, I->fd, I->wd, I->gb, 1) != RCS_EV_OK) return fmi2Error;
        if (rcs_first_change(d->sw, I->gb) < 0) {
            /* cannot happen in exact arithmetic (tb was tested); be safe */
            tb = t0 + h;
            memcpy(I->xb, I->xn, sizeof(double) * RCS_NX1);
            memcpy(I->gb, g1, sizeof(double) * RCS_NZ1);
        }
    } else {
        memcpy(I->xb, I->xn, sizeof(double) * RCS_NX1);
    }
    *tb_out = tb;
    return fmi2OK;
}

/* Event iteration at tb: apply the reinit() of every when-clause whose condition
 * became true (switches now vs. I->swp before), re-run the relation fix-point with
 * the new states, and repeat until no clause fires (pre values settle). */
static fmi2Status rcs_event_iteration(rcs_inst_t* I, double tb)
{
#if RCS_NEV > 0
    rcs_dyn_t* d = &I->d;
    double* v = d->v;
    int iter, i;
    for (iter = 0; iter < RCS_MAX_SW_PASSES; iter++) {
        double fired = 0.0, tt = tb, level_on = 0.0;
        I->arg[0] = v + RCS_OFF_X;
        I->arg[1] = v + RCS_OFF_U;
        I->arg[2] = v + RCS_OFF_P;
        I->arg[3] = v + RCS_OFF_PC;
        I->arg[4] = &tt;
        I->arg[5] = d->sw;
        I->arg[6] = I->swp;
        I->arg[7] = v + RCS_OFF_W;
        I->arg[8] = &level_on;
        I->res[0] = I->xb;
        I->res[1] = &fired;
        if (rcs_event(I->arg, I->res, I->iw, I->cw, 0) != 0) {
            RCS_ERR(I, "evaluation of the event actions (rcs_event) failed at t=%.17g", tb);
            return fmi2Error;
        }
        if (fired == 0.0) {
            /* no edge-triggered clause fires any more: now the level-triggered updates
             * (Booleans defined through their own pre()), from the settled state */
            if (RCS_NLEVEL == 0) return fmi2OK;
            level_on = 1.0;
            if (rcs_event(I->arg, I->res, I->iw, I->cw, 0) != 0) {
                RCS_ERR(I, "evaluation of the event actions (rcs_event) failed at t=%.17g", tb);
                return fmi2Error;
            }
            if (fired == 0.0) return fmi2OK;
        }
        for (i = 0; i < RCS_NX; i++) {
            if (!isfinite(I->xb[i])) {
                RCS_ERR(I, "reinit() made '%s' %s at t=%.17g", rcs_slot_name(RCS_OFF_X + i),
                        isnan(I->xb[i]) ? "NaN" : "Inf", tb);
                return fmi2Error;
            }
        }
        rcs_log(I, fmi2OK, RCS_LOG_EVENTS, "t=%.17g: %g when-clause(s) fired (reinit)", tb,
                fired);
        memcpy(v + RCS_OFF_X, I->xb, sizeof(double) * RCS_NX);
        memcpy(I->swp, d->sw, sizeof(double) * RCS_NZ1);
        if (rcs_sw_fixpoint(I, tb, v + RCS_OFF_X, v + RCS_OFF_DX, v + RCS_OFF_W, d->g, 1, 1)
            != fmi2OK)
            return fmi2Error;
    }
    RCS_ERR(I, "event iteration did not settle after %d passes at t=%.17g (when-clause '%s')",
            RCS_MAX_SW_PASSES, tb, rcs_ev_text[0]);
    return fmi2Error;
#else
    (void)I;
    (void)tb;
    return fmi2OK;
#endif
}

/* Apply the event found by rcs_locate: move to (tb, xb), flip relations, run
 * the relation fix-point (gives dx, w, g at tb with the new sw). */
static fmi2Status rcs_apply_event(rcs_inst_t* I, double tb)
{
    rcs_dyn_t* d = &I->d;
    double* v = d->v;
    double tolt = rcs_time_tol(tb);
    int k, first = rcs_first_change(d->sw, I->gb);

    if (d->have_last_event && fabs(tb - d->t_last_event) <= tolt) {
        d->n_same_events++;
        if (d->n_same_events > RCS_MAX_SAME_EVENTS) {
            RCS_ERR(I, "chattering: more than %d events at t=%.17g (relation '%s')",
                    RCS_MAX_SAME_EVENTS, tb,
                    (first >= 0 && rcs_zc_text[first]) ? rcs_zc_text[first] : "?");
            return fmi2Error;
        }
    } else {
        d->n_same_events = 1;
    }
    d->have_last_event = 1;
    d->t_last_event = tb;
    d->n_events++;

    memcpy(v + RCS_OFF_X, I->xb, sizeof(double) * RCS_NX);
    d->time = tb;
    memcpy(I->swp, d->sw, sizeof(double) * RCS_NZ1);
    for (k = 0; k < RCS_NZ; k++) {
        double s = rcs_rel(rcs_zc_kind[k], I->gb[k]);
        if (s != d->sw[k]) {
            rcs_log(I, fmi2OK, RCS_LOG_EVENTS, "state event at t=%.17g: relation '%s' becomes %s",
                    tb, rcs_zc_text[k] ? rcs_zc_text[k] : "?", s != 0.0 ? "true" : "false");
            d->sw[k] = s;
        }
    }
    if (rcs_sw_fixpoint(I, tb, v + RCS_OFF_X, v + RCS_OFF_DX, v + RCS_OFF_W, d->g, 1, 1) != fmi2OK)
        return fmi2Error;
    if (rcs_event_iteration(I, tb) != fmi2OK) return fmi2Error;
    /* asserts also hold at events: e.g. the index-reduction guard of a state selection
     * that became singular is reported here, before the integrator runs into it */
    return rcs_check_asserts(I);
}

/* RMS norm of a[i]/(atol_i + rtol*|x[i]|) with atol_i = tol*nominal_i */
static double rcs_wnorm(const double* a, const double* x, double tol)
{
    double s = 0.0;
    int i;
    if (RCS_NX == 0) return 0.0;
    for (i = 0; i < RCS_NX; i++) {
        double q = a[i] / (tol * rcs_x_nominal[i] + tol * fabs(x[i]));
        s += q * q;
    }
    return sqrt(s / (double)RCS_NX1);
}

/* Starting step size (HNW I, Sect. II.4), limited to hlim. */
static double rcs_initial_step(rcs_inst_t* I, double t, double hlim, double tol)
{
    const double* x0 = I->d.v + RCS_OFF_X;
    const double* f0 = I->d.v + RCS_OFF_DX;
    double d0, d1, d2, h0, h1, h;
    int i;
    if (RCS_NX == 0) return hlim;
    d0 = rcs_wnorm(x0, x0, tol);
    d1 = rcs_wnorm(f0, x0, tol);
    h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    if (h0 > hlim) h0 = hlim;
    for (i = 0; i < RCS_NX; i++) I->xs[i] = x0[i] + h0 * f0[i];
    if (rcs_eval(I, t + h0, I->xs, I->fd, I->wd, I->gd, 0) != RCS_EV_OK) {
        h = 0.01 * hlim;
    } else {
        for (i = 0; i < RCS_NX; i++) I->xb[i] = I->fd[i] - f0[i];
        d2 = rcs_wnorm(I->xb, x0, tol) / h0;
        if (!isfinite(d2)) {
            h = 0.01 * hlim;
        } else {
            double m = d1 > d2 ? d1 : d2;
            h1 = (m <= 1e-15) ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / m, 0.2);
            h = fmin(100.0 * h0, h1);
        }
    }
    if (!(h > 0.0) || !isfinite(h)) h = 0.01 * hlim;
    if (h > hlim) h = hlim;
    return h;
}

/* Dormand-Prince 5(4) from d->time to tend. */
static fmi2Status rcs_dopri(rcs_inst_t* I, double tend)
{
    rcs_dyn_t* d = &I->d;
    double* v = d->v;
    double* x0 = v + RCS_OFF_X;
    double* k1 = v + RCS_OFF_DX;
    const double tol = rcs_eff_tol(I);
    const double hsolver = rcs_par_h(I);
    const double hmax = hsolver > 0.0 ? hsolver : HUGE_VAL;
    double h = d->h_next;
    long nsteps = 0;
    int i, worst = 0;

    if (!(h > 0.0) || !isfinite(h)) h = rcs_initial_step(I, d->time, fmin(tend - d->time, hmax), tol);

    while (d->time < tend) {
        double t = d->time, rem = tend - t, hh, t1, err, fac, hmin, sq, qmax;
        int last = 0, ev;
        if (rem <= 4.0 * DBL_EPSILON * fmax(1.0, fabs(tend))) break;
        if (++nsteps > RCS_MAX_STEPS) {
            RCS_ERR(I, "maximum number of internal steps (%ld) exceeded in fmi2DoStep at t=%.17g "
                       "(largest error contribution: state '%s')",
                    RCS_MAX_STEPS, t, rcs_slot_name(RCS_OFF_X + worst));
            return fmi2Error;
        }
        hh = fmin(h, hmax);
        if (hh >= rem || (1.01 * hh >= rem && rem <= hmax)) {
            hh = rem;
            last = 1;
        }
        t1 = last ? tend : t + hh;
        hh = t1 - t;

        for (i = 0; i < RCS_NX; i++) I->xs[i] = x0[i] + hh * DP_A21 * k1[i];
        if (rcs_eval(I, t + DP_C2 * hh, I->xs, I->k2, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++)
            I->xs[i] = x0[i] + hh * (DP_A31 * k1[i] + DP_A32 * I->k2[i]);
        if (rcs_eval(I, t + DP_C3 * hh, I->xs, I->k3, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++)
            I->xs[i] = x0[i] + hh * (DP_A41 * k1[i] + DP_A42 * I->k2[i] + DP_A43 * I->k3[i]);
        if (rcs_eval(I, t + DP_C4 * hh, I->xs, I->k4, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++)
            I->xs[i] = x0[i] + hh * (DP_A51 * k1[i] + DP_A52 * I->k2[i] + DP_A53 * I->k3[i] +
                                     DP_A54 * I->k4[i]);
        if (rcs_eval(I, t + DP_C5 * hh, I->xs, I->k5, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++)
            I->xs[i] = x0[i] + hh * (DP_A61 * k1[i] + DP_A62 * I->k2[i] + DP_A63 * I->k3[i] +
                                     DP_A64 * I->k4[i] + DP_A65 * I->k5[i]);
        if (rcs_eval(I, t1, I->xs, I->k6, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++)
            I->xn[i] = x0[i] + hh * (DP_B1 * k1[i] + DP_B3 * I->k3[i] + DP_B4 * I->k4[i] +
                                     DP_B5 * I->k5[i] + DP_B6 * I->k6[i]);
        /* FSAL stage: derivatives, outputs and indicators at the new point */
        if (rcs_eval(I, t1, I->xn, I->k7, I->w7, I->g7, 1)) return fmi2Error;

        /* error estimate */
        sq = 0.0;
        qmax = -1.0;
        for (i = 0; i < RCS_NX; i++) {
            double e = hh * (DP_E1 * k1[i] + DP_E3 * I->k3[i] + DP_E4 * I->k4[i] +
                             DP_E5 * I->k5[i] + DP_E6 * I->k6[i] + DP_E7 * I->k7[i]);
            double sc = tol * rcs_x_nominal[i] + tol * fmax(fabs(x0[i]), fabs(I->xn[i]));
            double q = e / sc;
            sq += q * q;
            if (fabs(q) > qmax || !isfinite(q)) { qmax = fabs(q); worst = i; }
        }
        err = (RCS_NX > 0) ? sqrt(sq / (double)RCS_NX1) : 0.0;

        if (err <= 1.0) {
            double tb;
            fac = (err > 0.0) ? 0.9 * pow(err, -0.2) : 5.0;
            if (fac > 5.0) fac = 5.0;
            if (fac < 0.2) fac = 0.2;
            {
                double hnew = hh * fac;
                /* a step shortened to hit the interval end says little about
                 * the achievable step: keep the larger proposal */
                if (last && h > hnew) hnew = h;
                ev = rcs_first_change(d->sw, I->g7);
                if (ev >= 0) {
                    if (rcs_locate(I, 1, t, hh, I->g7, &tb) != fmi2OK) return fmi2Error;
                    if (rcs_apply_event(I, tb) != fmi2OK) return fmi2Error;
                } else {
                    memcpy(x0, I->xn, sizeof(double) * RCS_NX);
                    memcpy(k1, I->k7, sizeof(double) * RCS_NX);
                    memcpy(v + RCS_OFF_W, I->w7, sizeof(double) * RCS_NW);
                    memcpy(d->g, I->g7, sizeof(double) * RCS_NZ);
                    d->time = t1;
                }
                d->n_steps++;
                h = hnew;
                d->h_next = h;
            }
        } else {
            fac = isfinite(err) ? 0.9 * pow(err, -0.2) : 0.2;
            if (fac < 0.2) fac = 0.2;
            if (fac > 1.0) fac = 1.0;
            h = hh * fac;
            hmin = 1e-14 * fmax(1.0, fabs(t));
            if (h < hmin) {
                RCS_ERR(I, "step size %g below minimum %g at t=%.17g "
                           "(largest error contribution: state '%s')",
                        h, hmin, t, rcs_slot_name(RCS_OFF_X + worst));
                d->h_next = 0.0;
                return fmi2Error;
            }
        }
    }
    d->time = tend;
    return fmi2OK;
}

/* Classic Runge-Kutta 4 with fixed step from d->time to tend. */
static fmi2Status rcs_rk4(rcs_inst_t* I, double tend)
{
    rcs_dyn_t* d = &I->d;
    double* v = d->v;
    double* x0 = v + RCS_OFF_X;
    double* k1 = v + RCS_OFF_DX;
    const double hsolver = rcs_par_h(I);
    const double H = hsolver > 0.0 ? hsolver : (tend - d->time);
    long nsteps = 0;
    int i;

    while (d->time < tend) {
        double t = d->time, rem = tend - t, hh, t1, tb;
        int last = 0;
        if (rem <= 4.0 * DBL_EPSILON * fmax(1.0, fabs(tend))) break;
        if (++nsteps > RCS_MAX_STEPS) {
            RCS_ERR(I, "maximum number of internal steps (%ld) exceeded in fmi2DoStep at t=%.17g "
                       "(fixed step _solver_h=%g too small?)", RCS_MAX_STEPS, t, H);
            return fmi2Error;
        }
        hh = H;
        if (hh * (1.0 + 1e-9) >= rem) {
            hh = rem;
            last = 1;
        }
        t1 = last ? tend : t + hh;
        hh = t1 - t;

        for (i = 0; i < RCS_NX; i++) I->xs[i] = x0[i] + 0.5 * hh * k1[i];
        if (rcs_eval(I, t + 0.5 * hh, I->xs, I->k2, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++) I->xs[i] = x0[i] + 0.5 * hh * I->k2[i];
        if (rcs_eval(I, t + 0.5 * hh, I->xs, I->k3, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++) I->xs[i] = x0[i] + hh * I->k3[i];
        if (rcs_eval(I, t1, I->xs, I->k4, I->wd, I->gd, 1)) return fmi2Error;
        for (i = 0; i < RCS_NX; i++)
            I->xn[i] = x0[i] + hh / 6.0 * (k1[i] + 2.0 * I->k2[i] + 2.0 * I->k3[i] + I->k4[i]);
        for (i = 0; i < RCS_NX; i++) {
            if (!isfinite(I->xn[i])) {
                RCS_ERR(I, "variable '%s' is %s at t=%.17g", rcs_slot_name(RCS_OFF_X + i),
                        isnan(I->xn[i]) ? "NaN" : "Inf", t1);
                return fmi2Error;
            }
        }
        if (rcs_eval(I, t1, I->xn, I->k7, I->w7, I->g7, 1)) return fmi2Error;

        if (rcs_first_change(d->sw, I->g7) >= 0) {
            if (rcs_locate(I, 2, t, hh, I->g7, &tb) != fmi2OK) return fmi2Error;
            if (rcs_apply_event(I, tb) != fmi2OK) return fmi2Error;
        } else {
            memcpy(x0, I->xn, sizeof(double) * RCS_NX);
            memcpy(k1, I->k7, sizeof(double) * RCS_NX);
            memcpy(v + RCS_OFF_W, I->w7, sizeof(double) * RCS_NW);
            memcpy(d->g, I->g7, sizeof(double) * RCS_NZ);
            d->time = t1;
        }
        d->n_steps++;
    }
    d->time = tend;
    return fmi2OK;
}

/* ------------------------------------------------------------------------ */
/* Instance life cycle                                                        */
/* ------------------------------------------------------------------------ */

static void rcs_reset_dyn(rcs_inst_t* I)
{
    rcs_dyn_t* d = &I->d;
    int i;
    memset(d, 0, sizeof(*d));
    for (i = 0; i < RCS_NU; i++) d->v[RCS_OFF_U + i] = rcs_u_start[i];
    for (i = 0; i < RCS_NP; i++) d->v[RCS_OFF_P + i] = rcs_p_start[i];
    d->mode = RCS_MODE_INSTANTIATED;
}

static void rcs_free_all(rcs_inst_t* I)
{
    fmi2CallbackFreeMemory fr = I->free_mem;
    if (fr == NULL) return;
    if (I->name) fr(I->name);
    if (I->arg) fr((void*)I->arg);
    if (I->res) fr(I->res);
    if (I->iw) fr(I->iw);
    if (I->cw) fr(I->cw);
    if (I->buf) fr(I->buf);
    I->magic = 0;
    fr(I);
}

static void rcs_max_work(casadi_int* a, casadi_int* r, casadi_int* iw, casadi_int* w,
                         casadi_int a1, casadi_int r1, casadi_int iw1, casadi_int w1)
{
    if (a1 > *a) *a = a1;
    if (r1 > *r) *r = r1;
    if (iw1 > *iw) *iw = iw1;
    if (w1 > *w) *w = w1;
}

RCS_API const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

RCS_API const char* fmi2GetVersion(void) { return fmi2Version; }

RCS_API fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                                      fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                      const fmi2CallbackFunctions* functions,
                                      fmi2Boolean visible, fmi2Boolean loggingOn)
{
    rcs_inst_t tmp;
    rcs_inst_t* I;
    casadi_int sa = 8, sr = 8, siw = 1, sw = 1;
    size_t nbuf, len;
    double* p;
    (void)fmuResourceLocation;
    (void)visible;

    if (functions == NULL) return NULL;
    /* a temporary instance to be able to log before allocation */
    memset(&tmp, 0, sizeof(tmp));
    tmp.logger = functions->logger;
    tmp.env = functions->componentEnvironment;
    tmp.name = (char*)(instanceName ? instanceName : "?");
    if (functions->allocateMemory == NULL || functions->freeMemory == NULL) {
        RCS_ERR(&tmp, "fmi2Instantiate: allocateMemory and freeMemory callbacks are required");
        return NULL;
    }
    if (instanceName == NULL || instanceName[0] == '\0') {
        RCS_ERR(&tmp, "fmi2Instantiate: missing instance name");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        RCS_ERR(&tmp, "fmi2Instantiate: FMU '%s' supports only Co-Simulation", RCS_MODEL_IDENTIFIER);
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, RCS_GUID) != 0) {
        RCS_ERR(&tmp, "fmi2Instantiate: wrong GUID '%s' (expected '%s')",
                fmuGUID ? fmuGUID : "(null)", RCS_GUID);
        return NULL;
    }

    I = (rcs_inst_t*)functions->allocateMemory(1, sizeof(rcs_inst_t));
    if (I == NULL) {
        RCS_ERR(&tmp, "fmi2Instantiate: out of memory");
        return NULL;
    }
    memset(I, 0, sizeof(*I));
    I->magic = RCS_INST_MAGIC;
    I->logger = functions->logger;
    I->alloc_mem = functions->allocateMemory;
    I->free_mem = functions->freeMemory;
    I->env = functions->componentEnvironment;
    I->log_mask = loggingOn ? (RCS_LOG_ALL | RCS_LOG_ERROR | RCS_LOG_EVENTS) : 0u;

    len = strlen(instanceName);
    I->name = (char*)I->alloc_mem(len + 1, 1);
    if (I->name == NULL) goto oom;
    memcpy(I->name, instanceName, len + 1);

    /* CasADi work sizes: maximum over all functions */
    {
        casadi_int a1, r1, iw1, w1;
        a1 = r1 = iw1 = w1 = 0;
        if (rcs_param_work(&a1, &r1, &iw1, &w1) == 0) rcs_max_work(&sa, &sr, &siw, &sw, a1, r1, iw1, w1);
        a1 = r1 = iw1 = w1 = 0;
        if (rcs_start_work(&a1, &r1, &iw1, &w1) == 0) rcs_max_work(&sa, &sr, &siw, &sw, a1, r1, iw1, w1);
        a1 = r1 = iw1 = w1 = 0;
        if (rcs_init_work(&a1, &r1, &iw1, &w1) == 0) rcs_max_work(&sa, &sr, &siw, &sw, a1, r1, iw1, w1);
        a1 = r1 = iw1 = w1 = 0;
        if (rcs_ode_work(&a1, &r1, &iw1, &w1) == 0) rcs_max_work(&sa, &sr, &siw, &sw, a1, r1, iw1, w1);
        a1 = r1 = iw1 = w1 = 0;
        if (rcs_jvp_work(&a1, &r1, &iw1, &w1) == 0) rcs_max_work(&sa, &sr, &siw, &sw, a1, r1, iw1, w1);
#if RCS_NEV > 0
        a1 = r1 = iw1 = w1 = 0;
        if (rcs_event_work(&a1, &r1, &iw1, &w1) == 0) rcs_max_work(&sa, &sr, &siw, &sw, a1, r1, iw1, w1);
#endif
    }
    I->arg = (const casadi_real**)I->alloc_mem((size_t)sa, sizeof(casadi_real*));
    I->res = (casadi_real**)I->alloc_mem((size_t)sr, sizeof(casadi_real*));
    I->iw = (casadi_int*)I->alloc_mem((size_t)siw, sizeof(casadi_int));
    I->cw = (casadi_real*)I->alloc_mem((size_t)sw, sizeof(casadi_real));
    if (!I->arg || !I->res || !I->iw || !I->cw) goto oom;

    nbuf = 10u * RCS_NX1 + 2u * RCS_NW1 + 5u * RCS_NZ1 + (size_t)RCS_NG1 + (size_t)RCS_NJ1;
    I->buf = (double*)I->alloc_mem(nbuf, sizeof(double));
    if (I->buf == NULL) goto oom;
    p = I->buf;
    I->k2 = p; p += RCS_NX1;
    I->k3 = p; p += RCS_NX1;
    I->k4 = p; p += RCS_NX1;
    I->k5 = p; p += RCS_NX1;
    I->k6 = p; p += RCS_NX1;
    I->k7 = p; p += RCS_NX1;
    I->xs = p; p += RCS_NX1;
    I->xn = p; p += RCS_NX1;
    I->xb = p; p += RCS_NX1;
    I->fd = p; p += RCS_NX1;
    I->wd = p; p += RCS_NW1;
    I->swp = p; p += RCS_NZ1;
    I->w7 = p; p += RCS_NW1;
    I->gd = p; p += RCS_NZ1;
    I->g7 = p; p += RCS_NZ1;
    I->ga = p; p += RCS_NZ1;
    I->gb = p; p += RCS_NZ1;
    I->zs = p; p += RCS_NG1;
    I->jac = p; p += RCS_NJ1;
    memset(I->buf, 0, nbuf * sizeof(double));

    rcs_reset_dyn(I);
    rcs_log(I, fmi2OK, RCS_LOG_ALL, "fmi2Instantiate: instance '%s' of '%s' created",
            I->name, RCS_MODEL_IDENTIFIER);
    return (fmi2Component)I;

oom:
    RCS_ERR(&tmp, "fmi2Instantiate: out of memory");
    rcs_free_all(I);
    return NULL;
}

RCS_API void fmi2FreeInstance(fmi2Component c)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return;
    rcs_free_all(I);
}

RCS_API fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn,
                                       size_t nCategories, const fmi2String categories[])
{
    rcs_inst_t* I = rcs_get(c);
    size_t i;
    unsigned mask = 0;
    if (I == NULL) return fmi2Error;
    if (nCategories == 0) {
        I->log_mask = loggingOn ? (RCS_LOG_ALL | RCS_LOG_ERROR | RCS_LOG_EVENTS) : 0u;
        return fmi2OK;
    }
    if (categories == NULL) {
        RCS_ERR(I, "fmi2SetDebugLogging: categories is NULL");
        return fmi2Error;
    }
    for (i = 0; i < nCategories; i++) {
        const char* s = categories[i];
        if (s == NULL) {
            RCS_ERR(I, "fmi2SetDebugLogging: category %u is NULL", (unsigned)i);
            return fmi2Error;
        } else if (strcmp(s, "logAll") == 0) {
            mask |= RCS_LOG_ALL;
        } else if (strcmp(s, "logError") == 0) {
            mask |= RCS_LOG_ERROR;
        } else if (strcmp(s, "logEvents") == 0) {
            mask |= RCS_LOG_EVENTS;
        } else {
            RCS_ERR(I, "fmi2SetDebugLogging: unknown log category '%s'", s);
            return fmi2Error;
        }
    }
    if (loggingOn)
        I->log_mask |= mask;
    else
        I->log_mask &= ~mask;
    return fmi2OK;
}

RCS_API fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                                       fmi2Real tolerance, fmi2Real startTime,
                                       fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2SetupExperiment", RCS_M(RCS_MODE_INSTANTIATED))) return fmi2Error;
    if (!isfinite(startTime)) {
        RCS_ERR(I, "fmi2SetupExperiment: invalid start time %g", startTime);
        return fmi2Error;
    }
    if (toleranceDefined && !(tolerance > 0.0 && isfinite(tolerance))) {
        RCS_ERR(I, "fmi2SetupExperiment: invalid tolerance %g", tolerance);
        return fmi2Error;
    }
    I->d.tol_defined = toleranceDefined ? 1 : 0;
    I->d.tolerance = toleranceDefined ? tolerance : 0.0;
    I->d.start_time = startTime;
    I->d.time = startTime;
    I->d.stop_defined = stopTimeDefined ? 1 : 0;
    I->d.stop_time = stopTimeDefined ? stopTime : 0.0;
    return fmi2OK;
}

RCS_API fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2EnterInitializationMode", RCS_M(RCS_MODE_INSTANTIATED))) return fmi2Error;
    I->d.mode = RCS_MODE_INIT;
    I->d.need_eval = 1;
    return fmi2OK;
}

/* Modelica assert(): each condition is an algebraic variable (>= 0.5 = true, NaN = false)
 * checked after initialization, after every event and at the end of every communication
 * step. A failed
 * level-error assert is an fmi2Error naming the message, the condition and the time;
 * a level-warning assert is logged once per instance. */
static fmi2Status rcs_check_asserts(rcs_inst_t* I)
{
    int k;
    for (k = 0; k < RCS_NA; k++) {
        double value = I->d.v[rcs_assert_slot[k]];
        if (value >= 0.5) continue;
        if (rcs_assert_level[k] == 0) {
            RCS_ERR(I, "assertion failed at t=%.17g: %s (condition '%s')", I->d.time,
                    rcs_assert_text[k], rcs_assert_cond[k]);
            return fmi2Error;
        }
        if (!I->d.assert_warned) {
            rcs_log(I, fmi2Warning, RCS_LOG_ALL, "assertion (warning) at t=%.17g: %s (condition '%s')",
                    I->d.time, rcs_assert_text[k], rcs_assert_cond[k]);
            I->d.assert_warned = 1;
        }
    }
    return fmi2OK;
}

/* The event where initial() or terminal() changes (the mode, which holds their
 * indicators, was just set): relations, then the when-clauses and the Booleans that read
 * them, then the asserts. An error leaves the instance in error mode. */
static fmi2Status rcs_phase_event(rcs_inst_t* I)
{
#if RCS_NPHASE > 0
    memcpy(I->swp, I->d.sw, sizeof(double) * RCS_NZ1);
    if (rcs_sw_fixpoint(I, I->d.time, I->d.v + RCS_OFF_X, I->d.v + RCS_OFF_DX,
                        I->d.v + RCS_OFF_W, I->d.g, 1, 1) != fmi2OK
        || rcs_event_iteration(I, I->d.time) != fmi2OK || rcs_check_asserts(I) != fmi2OK) {
        I->d.mode = RCS_MODE_ERROR;
        return fmi2Error;
    }
#else
    (void)I;
#endif
    return fmi2OK;
}

RCS_API fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2ExitInitializationMode", RCS_M(RCS_MODE_INIT))) return fmi2Error;
    if (rcs_initialize(I) != fmi2OK) {
        I->d.need_eval = 1;
        return fmi2Error; /* stays in initialization mode */
    }
    if (rcs_check_asserts(I) != fmi2OK) return fmi2Error; /* stays in initialization mode */
    I->d.mode = RCS_MODE_STEP;
    /* initial() becomes false: an event at the start time */
    if (rcs_phase_event(I) != fmi2OK) return fmi2Error;
    rcs_log(I, fmi2OK, RCS_LOG_ALL, "fmi2ExitInitializationMode: initialized at t=%.17g", I->d.time);
    return fmi2OK;
}

RCS_API fmi2Status fmi2Terminate(fmi2Component c)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2Terminate",
                     RCS_M(RCS_MODE_STEP) | RCS_M(RCS_MODE_ERROR) | RCS_M(RCS_MODE_TERMINATED)))
        return fmi2Error;
    if (I->d.mode == RCS_MODE_STEP) {
        /* terminal() becomes true: a last event (when terminal() then ...) */
        I->d.mode = RCS_MODE_TERMINATED;
        if (rcs_phase_event(I) != fmi2OK) return fmi2Error;
    }
    I->d.mode = RCS_MODE_TERMINATED;
    rcs_log(I, fmi2OK, RCS_LOG_ALL, "fmi2Terminate at t=%.17g (%ld steps, %ld events)", I->d.time,
            I->d.n_steps, I->d.n_events);
    return fmi2OK;
}

RCS_API fmi2Status fmi2Reset(fmi2Component c)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    rcs_reset_dyn(I);
    return fmi2OK;
}

/* ------------------------------------------------------------------------ */
/* Get / Set                                                                  */
/* ------------------------------------------------------------------------ */

/* 1: input, 2: parameter, 0: not settable */
static int rcs_slot_kind(int slot)
{
    if (slot >= RCS_OFF_U && slot < RCS_OFF_U + RCS_NU) return 1;
    if (slot >= RCS_OFF_P && slot < RCS_OFF_P + RCS_NP) return 2;
    return 0;
}

static int rcs_slot_is_int_or_bool(int slot)
{
    int k;
    for (k = 0; k < RCS_NINT; k++)
        if (rcs_int_slot[k] == slot) return 1;
    for (k = 0; k < RCS_NBOOL; k++)
        if (rcs_bool_slot[k] == slot) return 1;
    return 0;
}

/* Check that slot may be set now; logs an error otherwise. */
static int rcs_check_settable(rcs_inst_t* I, const char* fn, int slot)
{
    int kind = rcs_slot_kind(slot);
    if (kind == 0) {
        RCS_ERR(I, "%s: variable '%s' is neither an input nor a parameter and cannot be set",
                fn, rcs_slot_name(slot));
        return 0;
    }
    if (kind == 2 && I->d.mode != RCS_MODE_INSTANTIATED && I->d.mode != RCS_MODE_INIT) {
        RCS_ERR(I, "%s: parameter '%s' cannot be changed after initialization (t=%.17g)",
                fn, rcs_slot_name(slot), I->d.time);
        return 0;
    }
    return 1;
}

static void rcs_store(rcs_inst_t* I, int slot, double value)
{
    if (I->d.v[slot] != value || (isnan(value) != isnan(I->d.v[slot]))) {
        I->d.v[slot] = value;
        if (I->d.mode == RCS_MODE_INIT || I->d.mode == RCS_MODE_STEP) I->d.need_eval = 1;
    }
}

#define RCS_M_SET (RCS_M(RCS_MODE_INSTANTIATED) | RCS_M(RCS_MODE_INIT) | RCS_M(RCS_MODE_STEP))

RCS_API fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                               fmi2Real value[])
{
    rcs_inst_t* I = rcs_get(c);
    size_t i;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2GetReal", RCS_M_ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || value == NULL) {
        RCS_ERR(I, "fmi2GetReal: NULL argument");
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (!rcs_vr_in(vr[i], 0, RCS_NV)) {
            RCS_ERR(I, "fmi2GetReal: unknown value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
    }
    if (rcs_ensure(I) != fmi2OK) return fmi2Error;
    for (i = 0; i < nvr; i++) value[i] = I->d.v[vr[i]];
    return fmi2OK;
}

RCS_API fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                  fmi2Integer value[])
{
    rcs_inst_t* I = rcs_get(c);
    size_t i;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2GetInteger", RCS_M_ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || value == NULL) {
        RCS_ERR(I, "fmi2GetInteger: NULL argument");
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (!rcs_vr_in(vr[i], 0, RCS_NINT) || rcs_int_slot[vr[i]] < 0 ||
            rcs_int_slot[vr[i]] >= RCS_NV) {
            RCS_ERR(I, "fmi2GetInteger: unknown value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
    }
    if (rcs_ensure(I) != fmi2OK) return fmi2Error;
    for (i = 0; i < nvr; i++) {
        int slot = rcs_int_slot[vr[i]];
        double x = I->d.v[slot];
        if (!(x > -2147483648.5 && x < 2147483647.5)) {
            RCS_ERR(I, "fmi2GetInteger: value %g of '%s' is not representable at t=%.17g", x,
                    rcs_slot_name(slot), I->d.time);
            return fmi2Error;
        }
        value[i] = (fmi2Integer)floor(x + 0.5);
    }
    return fmi2OK;
}

RCS_API fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                  fmi2Boolean value[])
{
    rcs_inst_t* I = rcs_get(c);
    size_t i;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2GetBoolean", RCS_M_ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || value == NULL) {
        RCS_ERR(I, "fmi2GetBoolean: NULL argument");
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (!rcs_vr_in(vr[i], 0, RCS_NBOOL) || rcs_bool_slot[vr[i]] < 0 ||
            rcs_bool_slot[vr[i]] >= RCS_NV) {
            RCS_ERR(I, "fmi2GetBoolean: unknown value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
    }
    if (rcs_ensure(I) != fmi2OK) return fmi2Error;
    for (i = 0; i < nvr; i++)
        value[i] = (I->d.v[rcs_bool_slot[vr[i]]] != 0.0) ? fmi2True : fmi2False;
    return fmi2OK;
}

RCS_API fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 fmi2String value[])
{
    rcs_inst_t* I = rcs_get(c);
    (void)value;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2GetString", RCS_M_ANY)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    RCS_ERR(I, "fmi2GetString: the model has no String variables (value reference %u)",
            vr ? (unsigned)vr[0] : 0u);
    return fmi2Error;
}

RCS_API fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                               const fmi2Real value[])
{
    rcs_inst_t* I = rcs_get(c);
    size_t i;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2SetReal", RCS_M_SET)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || value == NULL) {
        RCS_ERR(I, "fmi2SetReal: NULL argument");
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (!rcs_vr_in(vr[i], 0, RCS_NV)) {
            RCS_ERR(I, "fmi2SetReal: unknown value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
        if (!rcs_check_settable(I, "fmi2SetReal", (int)vr[i])) return fmi2Error;
        if (rcs_slot_is_int_or_bool((int)vr[i])) {
            RCS_ERR(I, "fmi2SetReal: variable '%s' is not of type Real", rcs_slot_name((int)vr[i]));
            return fmi2Error;
        }
    }
    for (i = 0; i < nvr; i++) rcs_store(I, (int)vr[i], value[i]);
    return fmi2OK;
}

RCS_API fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                  const fmi2Integer value[])
{
    rcs_inst_t* I = rcs_get(c);
    size_t i;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2SetInteger", RCS_M_SET)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || value == NULL) {
        RCS_ERR(I, "fmi2SetInteger: NULL argument");
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (!rcs_vr_in(vr[i], 0, RCS_NINT) || rcs_int_slot[vr[i]] < 0 ||
            rcs_int_slot[vr[i]] >= RCS_NV) {
            RCS_ERR(I, "fmi2SetInteger: unknown value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
        if (!rcs_check_settable(I, "fmi2SetInteger", rcs_int_slot[vr[i]])) return fmi2Error;
    }
    for (i = 0; i < nvr; i++) rcs_store(I, rcs_int_slot[vr[i]], (double)value[i]);
    return fmi2OK;
}

RCS_API fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                  const fmi2Boolean value[])
{
    rcs_inst_t* I = rcs_get(c);
    size_t i;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2SetBoolean", RCS_M_SET)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || value == NULL) {
        RCS_ERR(I, "fmi2SetBoolean: NULL argument");
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (!rcs_vr_in(vr[i], 0, RCS_NBOOL) || rcs_bool_slot[vr[i]] < 0 ||
            rcs_bool_slot[vr[i]] >= RCS_NV) {
            RCS_ERR(I, "fmi2SetBoolean: unknown value reference %u", (unsigned)vr[i]);
            return fmi2Error;
        }
        if (!rcs_check_settable(I, "fmi2SetBoolean", rcs_bool_slot[vr[i]])) return fmi2Error;
    }
    for (i = 0; i < nvr; i++) rcs_store(I, rcs_bool_slot[vr[i]], value[i] ? 1.0 : 0.0);
    return fmi2OK;
}

RCS_API fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2String value[])
{
    rcs_inst_t* I = rcs_get(c);
    (void)value;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2SetString", RCS_M_SET)) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    RCS_ERR(I, "fmi2SetString: the model has no String variables (value reference %u)",
            vr ? (unsigned)vr[0] : 0u);
    return fmi2Error;
}

/* ------------------------------------------------------------------------ */
/* FMU state                                                                  */
/* ------------------------------------------------------------------------ */

static rcs_fmustate_t* rcs_state_get(fmi2FMUstate s)
{
    rcs_fmustate_t* S = (rcs_fmustate_t*)s;
    if (S == NULL || S->magic != RCS_STATE_MAGIC) return NULL;
    return S;
}

static size_t rcs_ser_size(void)
{
    return sizeof(rcs_ser_magic) + strlen(RCS_GUID) + 1 + sizeof(uint64_t) + sizeof(rcs_dyn_t);
}

RCS_API fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate)
{
    rcs_inst_t* I = rcs_get(c);
    rcs_fmustate_t* S;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2GetFMUstate", RCS_M_ANY)) return fmi2Error;
    if (FMUstate == NULL) {
        RCS_ERR(I, "fmi2GetFMUstate: NULL argument");
        return fmi2Error;
    }
    if (*FMUstate != NULL) {
        S = rcs_state_get(*FMUstate);
        if (S == NULL) {
            RCS_ERR(I, "fmi2GetFMUstate: *FMUstate is not a state of this FMU");
            return fmi2Error;
        }
    } else {
        S = (rcs_fmustate_t*)I->alloc_mem(1, sizeof(rcs_fmustate_t));
        if (S == NULL) {
            RCS_ERR(I, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
        memset(S, 0, sizeof(*S));
        S->magic = RCS_STATE_MAGIC;
        *FMUstate = (fmi2FMUstate)S;
    }
    memcpy(&S->d, &I->d, sizeof(rcs_dyn_t));
    return fmi2OK;
}

RCS_API fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    rcs_inst_t* I = rcs_get(c);
    rcs_fmustate_t* S;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2SetFMUstate", RCS_M_ANY)) return fmi2Error;
    S = rcs_state_get(FMUstate);
    if (S == NULL) {
        RCS_ERR(I, "fmi2SetFMUstate: invalid FMU state");
        return fmi2Error;
    }
    memcpy(&I->d, &S->d, sizeof(rcs_dyn_t));
    return fmi2OK;
}

RCS_API fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate)
{
    rcs_inst_t* I = rcs_get(c);
    rcs_fmustate_t* S;
    if (I == NULL) return fmi2Error;
    if (FMUstate == NULL || *FMUstate == NULL) return fmi2OK;
    S = rcs_state_get(*FMUstate);
    if (S == NULL) {
        RCS_ERR(I, "fmi2FreeFMUstate: invalid FMU state");
        return fmi2Error;
    }
    S->magic = 0;
    I->free_mem(S);
    *FMUstate = NULL;
    return fmi2OK;
}

RCS_API fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (size == NULL || rcs_state_get(FMUstate) == NULL) {
        RCS_ERR(I, "fmi2SerializedFMUstateSize: invalid argument");
        return fmi2Error;
    }
    *size = rcs_ser_size();
    return fmi2OK;
}

RCS_API fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                         fmi2Byte serializedState[], size_t size)
{
    rcs_inst_t* I = rcs_get(c);
    rcs_fmustate_t* S;
    size_t need = rcs_ser_size(), glen = strlen(RCS_GUID) + 1, off = 0;
    uint64_t sz64 = (uint64_t)need;
    if (I == NULL) return fmi2Error;
    S = rcs_state_get(FMUstate);
    if (S == NULL || serializedState == NULL) {
        RCS_ERR(I, "fmi2SerializeFMUstate: invalid argument");
        return fmi2Error;
    }
    if (size < need) {
        RCS_ERR(I, "fmi2SerializeFMUstate: buffer too small (%lu < %lu bytes)",
                (unsigned long)size, (unsigned long)need);
        return fmi2Error;
    }
    memcpy(serializedState + off, rcs_ser_magic, sizeof(rcs_ser_magic));
    off += sizeof(rcs_ser_magic);
    memcpy(serializedState + off, RCS_GUID, glen);
    off += glen;
    memcpy(serializedState + off, &sz64, sizeof(sz64));
    off += sizeof(sz64);
    memcpy(serializedState + off, &S->d, sizeof(rcs_dyn_t));
    return fmi2OK;
}

RCS_API fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                           size_t size, fmi2FMUstate* FMUstate)
{
    rcs_inst_t* I = rcs_get(c);
    rcs_fmustate_t* S;
    size_t need = rcs_ser_size(), glen = strlen(RCS_GUID) + 1, off = 0;
    uint64_t sz64 = 0;
    rcs_dyn_t tmp;
    if (I == NULL) return fmi2Error;
    if (serializedState == NULL || FMUstate == NULL) {
        RCS_ERR(I, "fmi2DeSerializeFMUstate: NULL argument");
        return fmi2Error;
    }
    if (size != need) {
        RCS_ERR(I, "fmi2DeSerializeFMUstate: size %lu does not match the expected %lu bytes",
                (unsigned long)size, (unsigned long)need);
        return fmi2Error;
    }
    if (memcmp(serializedState, rcs_ser_magic, sizeof(rcs_ser_magic)) != 0) {
        RCS_ERR(I, "fmi2DeSerializeFMUstate: not a serialized state of a railcosim FMU");
        return fmi2Error;
    }
    off += sizeof(rcs_ser_magic);
    if (memcmp(serializedState + off, RCS_GUID, glen) != 0) {
        RCS_ERR(I, "fmi2DeSerializeFMUstate: state belongs to a different FMU (GUID mismatch)");
        return fmi2Error;
    }
    off += glen;
    memcpy(&sz64, serializedState + off, sizeof(sz64));
    off += sizeof(sz64);
    if (sz64 != (uint64_t)need) {
        RCS_ERR(I, "fmi2DeSerializeFMUstate: inconsistent size field");
        return fmi2Error;
    }
    memcpy(&tmp, serializedState + off, sizeof(rcs_dyn_t));
    if (tmp.mode < RCS_MODE_INSTANTIATED || tmp.mode > RCS_MODE_ERROR) {
        RCS_ERR(I, "fmi2DeSerializeFMUstate: corrupt state (mode %d)", tmp.mode);
        return fmi2Error;
    }
    if (*FMUstate != NULL) {
        /* re-use a previously returned state */
        S = rcs_state_get(*FMUstate);
        if (S == NULL) {
            RCS_ERR(I, "fmi2DeSerializeFMUstate: *FMUstate is not a state of this FMU");
            return fmi2Error;
        }
    } else {
        S = (rcs_fmustate_t*)I->alloc_mem(1, sizeof(rcs_fmustate_t));
        if (S == NULL) {
            RCS_ERR(I, "fmi2DeSerializeFMUstate: out of memory");
            return fmi2Error;
        }
        memset(S, 0, sizeof(*S));
        S->magic = RCS_STATE_MAGIC;
    }
    memcpy(&S->d, &tmp, sizeof(rcs_dyn_t));
    *FMUstate = (fmi2FMUstate)S;
    return fmi2OK;
}

/* ------------------------------------------------------------------------ */
/* Directional derivatives                                                    */
/* ------------------------------------------------------------------------ */

RCS_API fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
                                                const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                                const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                                const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    rcs_inst_t* I = rcs_get(c);
    rcs_dyn_t* d;
    size_t i, k;
    double tt;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2GetDirectionalDerivative", RCS_M(RCS_MODE_INIT) | RCS_M(RCS_MODE_STEP)))
        return fmi2Error;
    if ((nUnknown > 0 && (vUnknown_ref == NULL || dvUnknown == NULL)) ||
        (nKnown > 0 && (vKnown_ref == NULL || dvKnown == NULL))) {
        RCS_ERR(I, "fmi2GetDirectionalDerivative: NULL argument");
        return fmi2Error;
    }
    for (i = 0; i < nUnknown; i++) {
        fmi2ValueReference r = vUnknown_ref[i];
        /* states and inputs are accepted too: outputs may be states (d x / d x = seed) */
        if (!rcs_vr_in(r, RCS_OFF_X, 2 * RCS_NX + RCS_NW) && !rcs_vr_in(r, RCS_OFF_U, RCS_NU)) {
            RCS_ERR(I, "fmi2GetDirectionalDerivative: unknown '%s' (value reference %u) is not a "
                       "state, derivative, input or output/algebraic variable",
                    rcs_vr_in(r, 0, RCS_NV) ? rcs_slot_name((int)r) : "?", (unsigned)r);
            return fmi2Error;
        }
    }
    for (k = 0; k < nKnown; k++) {
        fmi2ValueReference r = vKnown_ref[k];
        int ok = rcs_vr_in(r, RCS_OFF_X, RCS_NX) || rcs_vr_in(r, RCS_OFF_U, RCS_NU);
        if (!ok) {
            RCS_ERR(I, "fmi2GetDirectionalDerivative: known '%s' (value reference %u) is not a "
                       "state or input",
                    rcs_vr_in(r, 0, RCS_NV) ? rcs_slot_name((int)r) : "?", (unsigned)r);
            return fmi2Error;
        }
    }
    if (nUnknown == 0) return fmi2OK;
    if (rcs_ensure(I) != fmi2OK) return fmi2Error;
    d = &I->d;
    tt = d->time;
    I->arg[0] = d->v + RCS_OFF_X;
    I->arg[1] = d->v + RCS_OFF_U;
    I->arg[2] = d->v + RCS_OFF_P;
    I->arg[3] = d->v + RCS_OFF_PC;
    I->arg[4] = &tt;
    I->arg[5] = d->sw;
    I->arg[6] = d->zg;
    /* one forward-mode directional derivative: seed = dvKnown at the known slots */
    {
        double* seed_x = I->jac;
        double* seed_u = seed_x + RCS_NX;
        double* out = seed_u + RCS_NU;
        memset(I->jac, 0, sizeof(double) * (size_t)RCS_NJ1);
        for (k = 0; k < nKnown; k++) {
            size_t r = (size_t)vKnown_ref[k];
            if (rcs_vr_in(vKnown_ref[k], RCS_OFF_X, RCS_NX))
                seed_x[r] += dvKnown[k];
            else
                seed_u[r - (size_t)RCS_OFF_U] += dvKnown[k];
        }
        I->arg[7] = seed_x;
        I->arg[8] = seed_u;
        I->res[0] = out;
        I->res[1] = out + RCS_NX;
        if (rcs_jvp(I->arg, I->res, I->iw, I->cw, 0) != 0) {
            RCS_ERR(I, "fmi2GetDirectionalDerivative: evaluation of rcs_jvp failed at t=%.17g",
                    d->time);
            return fmi2Error;
        }
        for (i = 0; i < nUnknown; i++) {
            fmi2ValueReference r = vUnknown_ref[i];
            if (rcs_vr_in(r, RCS_OFF_X, RCS_NX)) /* a state: its derivative is its seed */
                dvUnknown[i] = seed_x[(size_t)r - (size_t)RCS_OFF_X];
            else if (rcs_vr_in(r, RCS_OFF_U, RCS_NU)) /* an input: likewise */
                dvUnknown[i] = seed_u[(size_t)r - (size_t)RCS_OFF_U];
            else /* dx: 0..NX-1, w: NX.. */
                dvUnknown[i] = out[(size_t)r - (size_t)RCS_OFF_DX];
        }
    }
    return fmi2OK;
}

/* ------------------------------------------------------------------------ */
/* Co-Simulation                                                              */
/* ------------------------------------------------------------------------ */

RCS_API fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                               size_t nvr, const fmi2Integer order[],
                                               const fmi2Real value[])
{
    rcs_inst_t* I = rcs_get(c);
    (void)vr;
    (void)order;
    (void)value;
    if (I == NULL) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    RCS_ERR(I, "fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false)");
    return fmi2Error;
}

RCS_API fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                                size_t nvr, const fmi2Integer order[],
                                                fmi2Real value[])
{
    rcs_inst_t* I = rcs_get(c);
    (void)vr;
    (void)order;
    (void)value;
    if (I == NULL) return fmi2Error;
    if (nvr == 0) return fmi2OK;
    RCS_ERR(I, "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0)");
    return fmi2Error;
}

RCS_API fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                              fmi2Real communicationStepSize,
                              fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    rcs_inst_t* I = rcs_get(c);
    rcs_dyn_t* d;
    double tc = currentCommunicationPoint, hc = communicationStepSize, tend;
    fmi2Status st;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (I == NULL) return fmi2Error;
    if (!rcs_mode_ok(I, "fmi2DoStep", RCS_M(RCS_MODE_STEP))) return fmi2Error;
    d = &I->d;
    if (!isfinite(tc) || !isfinite(hc) || hc < 0.0) {
        RCS_ERR(I, "fmi2DoStep: invalid communication point %g or step size %g", tc, hc);
        return fmi2Error;
    }
    if (fabs(tc - d->time) > 1e-9 * fmax(1.0, fabs(d->time))) {
        RCS_ERR(I, "fmi2DoStep: currentCommunicationPoint %.17g does not match the FMU time %.17g",
                tc, d->time);
        return fmi2Error;
    }
    if (rcs_ensure(I) != fmi2OK) {
        d->mode = RCS_MODE_ERROR;
        return fmi2Error;
    }
    if (hc == 0.0) return fmi2OK;
    tend = tc + hc;
    if (!(tend > d->time)) return fmi2OK;
    st = (rcs_par_method(I) == 2) ? rcs_rk4(I, tend) : rcs_dopri(I, tend);
    if (st == fmi2OK) st = rcs_check_asserts(I);
    if (st != fmi2OK) {
        d->mode = RCS_MODE_ERROR;
        return fmi2Error;
    }
    return fmi2OK;
}

RCS_API fmi2Status fmi2CancelStep(fmi2Component c)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    RCS_ERR(I, "fmi2CancelStep: not supported (fmi2DoStep is synchronous)");
    return fmi2Error;
}

RCS_API fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (value == NULL) {
        RCS_ERR(I, "fmi2GetStatus: NULL argument");
        return fmi2Error;
    }
    if (s == fmi2DoStepStatus) {
        *value = (I->d.mode == RCS_MODE_ERROR) ? fmi2Error : fmi2OK;
        return fmi2OK;
    }
    return fmi2Discard;
}

RCS_API fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (value == NULL) {
        RCS_ERR(I, "fmi2GetRealStatus: NULL argument");
        return fmi2Error;
    }
    if (s == fmi2LastSuccessfulTime) {
        *value = I->d.time;
        return fmi2OK;
    }
    return fmi2Discard;
}

RCS_API fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value)
{
    rcs_inst_t* I = rcs_get(c);
    (void)s;
    (void)value;
    if (I == NULL) return fmi2Error;
    return fmi2Discard;
}

RCS_API fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value)
{
    rcs_inst_t* I = rcs_get(c);
    if (I == NULL) return fmi2Error;
    if (value == NULL) {
        RCS_ERR(I, "fmi2GetBooleanStatus: NULL argument");
        return fmi2Error;
    }
    if (s == fmi2Terminated) {
        *value = fmi2False; /* the slave never requests termination */
        return fmi2OK;
    }
    return fmi2Discard;
}

RCS_API fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value)
{
    rcs_inst_t* I = rcs_get(c);
    (void)s;
    (void)value;
    if (I == NULL) return fmi2Error;
    return fmi2Discard;
}

/* ------------------------------------------------------------------------ */
/* Model Exchange: not supported                                              */
/* ------------------------------------------------------------------------ */

static fmi2Status rcs_no_me(fmi2Component c, const char* fn)
{
    rcs_inst_t* I = rcs_get(c);
    if (I != NULL)
        RCS_ERR(I, "%s: Model Exchange is not supported (Co-Simulation only FMU)", fn);
    return fmi2Error;
}

RCS_API fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    return rcs_no_me(c, "fmi2EnterEventMode");
}

RCS_API fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* eventInfo)
{
    (void)eventInfo;
    return rcs_no_me(c, "fmi2NewDiscreteStates");
}

RCS_API fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    return rcs_no_me(c, "fmi2EnterContinuousTimeMode");
}

RCS_API fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                               fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                               fmi2Boolean* enterEventMode,
                                               fmi2Boolean* terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    (void)enterEventMode;
    (void)terminateSimulation;
    return rcs_no_me(c, "fmi2CompletedIntegratorStep");
}

RCS_API fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    (void)time;
    return rcs_no_me(c, "fmi2SetTime");
}

RCS_API fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    (void)x;
    (void)nx;
    return rcs_no_me(c, "fmi2SetContinuousStates");
}

RCS_API fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    (void)derivatives;
    (void)nx;
    return rcs_no_me(c, "fmi2GetDerivatives");
}

RCS_API fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    (void)eventIndicators;
    (void)ni;
    return rcs_no_me(c, "fmi2GetEventIndicators");
}

RCS_API fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    (void)x;
    (void)nx;
    return rcs_no_me(c, "fmi2GetContinuousStates");
}

RCS_API fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[],
                                                     size_t nx)
{
    (void)x_nominal;
    (void)nx;
    return rcs_no_me(c, "fmi2GetNominalsOfContinuousStates");
}
