/* integrator.c -- the simulator's loops in C, compiled into every model library.
 *
 * Part of robodyn (see robodyn/sim/integrate.py and robodyn/sim/rollout.py for the
 * Python side). Nothing here knows the robot: the generated dynamics come in as
 * function pointers (the library's own robodyn_* entry points), so this file is the
 * same for every model.
 *
 *   rd_integrate  one simulation: an embedded explicit Runge-Kutta pair with adaptive
 *                 steps (Dormand-Prince 5(4), Bogacki-Shampine 3(2), or Dormand-Prince
 *                 8(5,3)), tableaux passed in; dense output on the output grid; the
 *                 built-in controllers, reference trajectories (piecewise polynomials),
 *                 torque limits, smoothed Coulomb friction and joint-limit events.
 *   rd_rhs        the same right-hand side for one state (for SciPy's stiff solvers).
 *   rd_torque     the applied torque of one state.
 *   rd_rollout    N fixed-step simulations at once (RK4 or semi-implicit Euler),
 *                 OpenMP over groups of rollouts, each group one batch call per stage.
 *
 * The step-size control follows Hairer, Norsett & Wanner (Solving ODEs I, II.4): RMS
 * error norm scaled by atol + rtol max(|y_old|, |y_new|), factor 0.9 err^(-1/(p+1))
 * within [0.2, 10], no increase right after a rejection; the initial step is their
 * estimate from f(t0, y0) and one Euler trial.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

typedef void (*rd_f1)(const double *, double *);
typedef void (*rd_f3)(const double *, const double *, const double *, double *);
typedef void (*rd_b1)(long, const double *, double *, int);
typedef void (*rd_b3)(long, const double *, const double *, const double *, double *, int);

enum { RD_NONE = 0, RD_PD = 1, RD_PDG = 2, RD_PID = 3, RD_CT = 4 };
enum { RD_AW_NONE = 0, RD_AW_CLAMP = 1, RD_AW_BACK = 2 };

/* Everything one simulation needs; the layout is mirrored by a ctypes.Structure. */
typedef struct {
    int n, nz;
    /* plant: q'' = forward_dynamics(q, q', tau - b_sim(q') + b_model(q')) */
    rd_f3 fd;
    const double *Fvm, *Fcm;        /* the model's own b(q') = Fvm q' + Fcm sign(q'), or NULL */
    const double *Fv, *Fc;          /* the friction the simulation applies, or NULL */
    double eps;                     /* Coulomb sign(x) ~ tanh(x / eps); 0: exact sign */
    /* controller */
    int kind;
    const double *tau0;             /* RD_NONE: the constant torque (n) */
    const double *Kp, *Kd, *Ki;     /* n x n, row-major */
    rd_f3 ctl_id;                   /* computed torque: the controller's inverse dynamics */
    rd_f1 ctl_g;                    /* PD+G, PID with gravity: the controller's gravity */
    int anti_windup;
    const double *i_limit, *t_track, *ctl_limits;   /* PID (n each; ctl_limits may be NULL) */
    /* reference: a piecewise polynomial with `pieces` intervals (pieces 0: constant) */
    int pieces, degree;
    const double *breaks;           /* pieces + 1 */
    const double *coef;             /* (degree + 1, pieces, n): highest power first */
    const double *q_start, *q_end;  /* held before the first and after the last break */
    /* limits */
    const double *tau_max;          /* n or NULL */
    const double *lo, *hi;          /* n or NULL; +-inf for none */
} rd_system;

typedef struct {
    int stages;                     /* s */
    int kind;                       /* 0: interpolant Q = K^T P; 1: DOP853's */
    int error_order;                /* of the embedded estimate */
    const double *A, *B, *C;        /* s x s, s, s */
    const double *E;                /* s + 1 (kind 0) */
    const double *E3, *E5;          /* s + 1 (kind 1) */
    int p;                          /* kind 0: columns of P ((s + 1) x p) */
    const double *P;
    int extra;                      /* kind 1: extra stages for the interpolant */
    const double *A_extra;          /* extra x (s + 1 + extra) */
    const double *C_extra;
    const double *D;                /* 4 x (s + 1 + extra) */
} rd_tableau;

/* -- the reference ------------------------------------------------------------------ */
static void reference(const rd_system *s, double t, double *qr, double *qdr, double *qddr)
{
    int n = s->n, j, k, i;
    if (s->pieces <= 0 || t < s->breaks[0] || t > s->breaks[s->pieces]) {
        const double *hold = (s->pieces <= 0 || t < s->breaks[0]) ? s->q_start : s->q_end;
        for (j = 0; j < n; ++j) { qr[j] = hold[j]; qdr[j] = 0.0; qddr[j] = 0.0; }
        return;
    }
    /* the interval: breaks[i] <= t < breaks[i + 1] (the last one closed) */
    {
        int lo = 0, hi = s->pieces;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (t >= s->breaks[mid]) lo = mid; else hi = mid;
        }
        i = lo;
    }
    {
        double x = t - s->breaks[i];
        int deg = s->degree;
        for (j = 0; j < n; ++j) {
            double p = 0.0, dp = 0.0, ddp = 0.0;
            for (k = 0; k <= deg; ++k) {        /* Horner for p, p', p'' together */
                double c = s->coef[((long)k * s->pieces + i) * n + j];
                ddp = ddp * x + 2.0 * dp;
                dp = dp * x + p;
                p = p * x + c;
            }
            qr[j] = p; qdr[j] = dp; qddr[j] = ddp;
        }
    }
}

static void matvec_add(int n, const double *M, const double *x, double *y)
{
    int i, j;
    for (i = 0; i < n; ++i) {
        double acc = 0.0;
        for (j = 0; j < n; ++j) acc += M[i * n + j] * x[j];
        y[i] += acc;
    }
}

static double clip(double x, double lim) { return x > lim ? lim : (x < -lim ? -lim : x); }

static double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

/* The applied torque at (t, y) and, for the PID, the integral's rate (zdot, may be NULL).
   work: 5 n doubles. */
static void torque_of(const rd_system *s, double t, const double *y, double *tau, double *zdot,
                      double *work)
{
    int n = s->n, j;
    const double *q = y, *qd = y + n, *z = y + 2 * n;
    double *qr = work, *qdr = work + n, *qddr = work + 2 * n, *e = work + 3 * n,
           *ed = work + 4 * n;
    if (s->kind == RD_NONE) {
        for (j = 0; j < n; ++j) tau[j] = s->tau0 ? s->tau0[j] : 0.0;
    } else {
        reference(s, t, qr, qdr, qddr);
        for (j = 0; j < n; ++j) { e[j] = qr[j] - q[j]; ed[j] = qdr[j] - qd[j]; }
        if (s->kind == RD_CT) {
            double *v = qr;                         /* qr is no longer needed */
            for (j = 0; j < n; ++j) v[j] = qddr[j];
            matvec_add(n, s->Kd, ed, v);
            matvec_add(n, s->Kp, e, v);
            s->ctl_id(q, qd, v, tau);
        } else {
            for (j = 0; j < n; ++j) tau[j] = 0.0;
            matvec_add(n, s->Kp, e, tau);
            matvec_add(n, s->Kd, ed, tau);
            if (s->kind == RD_PID)
                for (j = 0; j < n; ++j) tau[j] += clip(z[j], s->i_limit[j]);
            if (s->ctl_g && (s->kind == RD_PDG || s->kind == RD_PID)) {
                double *g = qddr;
                s->ctl_g(q, g);
                for (j = 0; j < n; ++j) tau[j] += g[j];
            }
            if (s->kind == RD_PID) {
                for (j = 0; j < n; ++j) {
                    double raw = tau[j];
                    if (s->ctl_limits) tau[j] = clip(raw, s->ctl_limits[j]);
                    qdr[j] = raw;                   /* keep the unsaturated torque */
                }
                if (zdot) {
                    for (j = 0; j < n; ++j) zdot[j] = 0.0;
                    matvec_add(n, s->Ki, e, zdot);
                    for (j = 0; j < n; ++j) {
                        if (s->anti_windup == RD_AW_CLAMP) {
                            if (fabs(z[j]) >= s->i_limit[j] && sgn(zdot[j]) == sgn(z[j]))
                                zdot[j] = 0.0;
                        } else if (s->anti_windup == RD_AW_BACK) {
                            zdot[j] += (tau[j] - qdr[j]) / s->t_track[j];
                        }
                    }
                }
            }
        }
    }
    if (s->tau_max)
        for (j = 0; j < n; ++j) tau[j] = clip(tau[j], s->tau_max[j]);
}

/* The friction the simulation applies, minus the model's own (which the generated forward
   dynamics subtracts, with the exact sign), added to tau. */
static void friction_fix(int n, const double *Fvm, const double *Fcm, const double *Fv,
                         const double *Fc, double eps, const double *qd, double *tau)
{
    int j;
    if (Fvm)
        for (j = 0; j < n; ++j) tau[j] += Fvm[j] * qd[j] + Fcm[j] * sgn(qd[j]);
    if (Fv)
        for (j = 0; j < n; ++j) {
            double c = Fc[j] == 0.0 ? 0.0 : Fc[j] * (eps > 0 ? tanh(qd[j] / eps) : sgn(qd[j]));
            tau[j] -= Fv[j] * qd[j] + c;
        }
}

/* work: 7 n doubles */
static void rhs(const rd_system *s, double t, const double *y, double *ydot, double *work)
{
    int n = s->n, j;
    double *tau = work, *w = work + n;
    double *zdot = s->nz ? ydot + 2 * n : NULL;
    torque_of(s, t, y, tau, zdot, w);
    friction_fix(n, s->Fvm, s->Fcm, s->Fv, s->Fc, s->eps, y + n, tau);
    for (j = 0; j < n; ++j) ydot[j] = y[n + j];
    s->fd(y, y + n, tau, ydot + n);
}

void rd_rhs(const rd_system *s, double t, const double *y, double *ydot)
{
    double work[7 * 64];
    double *w = s->n <= 64 ? work : (double *)malloc(7 * (size_t)s->n * sizeof(double));
    rhs(s, t, y, ydot, w);
    if (w != work) free(w);
}

void rd_torque(const rd_system *s, long count, const double *t, const double *y, double *tau)
{
    int dim = 2 * s->n + s->nz;
    long k;
    double *w = (double *)malloc(5 * (size_t)s->n * sizeof(double));
    for (k = 0; k < count; ++k) torque_of(s, t[k], y + k * dim, tau + k * s->n, NULL, w);
    free(w);
}

/* -- one adaptive simulation -------------------------------------------------------- */
static double rms_scaled(int dim, const double *x, const double *y0, const double *y1,
                         double rtol, double atol)
{
    double acc = 0.0;
    int i;
    for (i = 0; i < dim; ++i) {
        double sc = atol + rtol * fmax(fabs(y0[i]), y1 ? fabs(y1[i]) : 0.0);
        double r = x[i] / sc;
        acc += r * r;
    }
    return sqrt(acc / dim);
}

typedef struct {
    const rd_tableau *tb;
    int dim, ready;
    double t_old, h;
    double *y_old, *F;              /* F: coefficient vectors of the interpolant */
} dense_t;

static void dense_prepare(const rd_system *s, dense_t *d, double *K, const double *y_new,
                          const double *f_new, double *tmp, double *work, long *nfev)
{
    const rd_tableau *tb = d->tb;
    int dim = d->dim, i, j, r;
    if (d->ready) return;
    if (tb->kind == 0) {
        for (j = 0; j < tb->p; ++j) {
            double *Fj = d->F + (long)j * dim;
            for (i = 0; i < dim; ++i) Fj[i] = 0.0;
            for (r = 0; r <= tb->stages; ++r) {
                double c = tb->P[r * tb->p + j];
                if (c != 0.0)
                    for (i = 0; i < dim; ++i) Fj[i] += c * K[(long)r * dim + i];
            }
        }
    } else {
        int total = tb->stages + 1 + tb->extra, st;
        double h = d->h;
        for (st = tb->stages + 1; st < total; ++st) {
            const double *a = tb->A_extra + (long)(st - tb->stages - 1) * total;
            for (i = 0; i < dim; ++i) {
                double acc = 0.0;
                for (r = 0; r < st; ++r) acc += a[r] * K[(long)r * dim + i];
                tmp[i] = d->y_old[i] + h * acc;
            }
            rhs(s, d->t_old + tb->C_extra[st - tb->stages - 1] * h, tmp, K + (long)st * dim, work);
            ++*nfev;
        }
        for (i = 0; i < dim; ++i) {
            double dy = y_new[i] - d->y_old[i];
            d->F[i] = dy;
            d->F[dim + i] = h * K[i] - dy;
            d->F[2 * dim + i] = 2.0 * dy - h * (f_new[i] + K[i]);
        }
        for (j = 0; j < 4; ++j) {
            double *Fj = d->F + (long)(3 + j) * dim;
            for (i = 0; i < dim; ++i) {
                double acc = 0.0;
                for (r = 0; r < total; ++r) acc += tb->D[j * total + r] * K[(long)r * dim + i];
                Fj[i] = h * acc;
            }
        }
    }
    d->ready = 1;
}

static void dense_eval(const dense_t *d, double t, double *y)
{
    const rd_tableau *tb = d->tb;
    int dim = d->dim, i, j;
    double x = (t - d->t_old) / d->h;
    if (tb->kind == 0) {
        for (i = 0; i < dim; ++i) {
            double acc = 0.0;
            for (j = tb->p - 1; j >= 0; --j) acc = (acc + d->F[(long)j * dim + i]) * x;
            y[i] = d->y_old[i] + d->h * acc;
        }
    } else {
        for (i = 0; i < dim; ++i) {
            double acc = 0.0;
            for (j = 6; j >= 0; --j) {
                acc += d->F[(long)j * dim + i];
                acc *= ((6 - j) % 2 == 0) ? x : 1.0 - x;
            }
            y[i] = d->y_old[i] + acc;
        }
    }
}

/* the event functions: g = q_k - lo_k (index 2k) and hi_k - q_k (2k + 1); they fire
   going from positive to zero or below */
static double event_g(const rd_system *s, int e, const double *y)
{
    int k = e / 2;
    return (e % 2 == 0) ? y[k] - s->lo[k] : s->hi[k] - y[k];
}

/* Status: 0 done, 1 a joint limit reached (event_*), -1 step size too small,
   -2 a non-finite state, -3 too many steps, -4 out of memory; on -1..-3 event_out holds
   the time and the last accepted state. */
int rd_integrate(const rd_system *s, const rd_tableau *tb, double t0, double t1,
                 const double *y0, double rtol, double atol, double max_step, long max_steps,
                 long m, const double *grid, double *Y, long *count, double *event_out,
                 int *event_which, long *nfev_out, double *t_reached)
{
    int n = s->n, dim = 2 * n + s->nz, st, i, r, status = 0;
    int ns = tb->stages, rows = ns + 1 + (tb->kind == 1 ? tb->extra : 0);
    long nfev = 0, out = 0, steps = 0;
    double t = t0, h_abs, err_exp = -1.0 / (tb->error_order + 1);
    size_t need = (size_t)dim * (rows + 6 + 8) + 7 * (size_t)n;
    double *mem = (double *)calloc(need, sizeof(double));
    double *K, *y, *y_new, *tmp, *err, *f_new, *ybuf, *work;
    dense_t dense;
    int nev = (s->lo && s->hi) ? 2 * n : 0;
    if (!mem) return -4;
    K = mem; y = K + (size_t)rows * dim; y_new = y + dim; tmp = y_new + dim; err = tmp + dim;
    f_new = err + dim; ybuf = f_new + dim; dense.F = ybuf + dim; dense.y_old = dense.F + 7 * (size_t)dim;
    work = dense.y_old + dim;
    dense.tb = tb; dense.dim = dim; dense.ready = 0;
    memcpy(y, y0, dim * sizeof(double));
    *event_which = -1;

    while (out < m && grid[out] <= t0) {            /* samples at the start */
        memcpy(Y + out * dim, y, dim * sizeof(double));
        ++out;
    }
    rhs(s, t, y, K, work); ++nfev;                  /* K row 0: f(t, y) */
    {   /* initial step (Hairer, Norsett & Wanner, II.4) */
        double d0 = rms_scaled(dim, y, y, NULL, rtol, atol);
        double d1 = rms_scaled(dim, K, y, NULL, rtol, atol), h0, h1, d2;
        double span = t1 - t0;
        h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
        if (h0 > span) h0 = span;
        for (i = 0; i < dim; ++i) tmp[i] = y[i] + h0 * K[i];
        rhs(s, t + h0, tmp, f_new, work); ++nfev;
        for (i = 0; i < dim; ++i) err[i] = f_new[i] - K[i];
        d2 = rms_scaled(dim, err, y, NULL, rtol, atol) / h0;
        if (d1 <= 1e-15 && d2 <= 1e-15) h1 = fmax(1e-6, h0 * 1e-3);
        else h1 = pow(0.01 / fmax(d1, d2), 1.0 / (tb->error_order + 1));
        h_abs = fmin(fmin(100 * h0, h1), fmin(span, max_step));
    }
    while (t < t1) {
        double min_step = 10.0 * fabs(nextafter(t, INFINITY) - t), h, t_new, error_norm;
        int rejected = 0, accepted = 0;
        if (++steps > max_steps) { status = -3; break; }
        if (h_abs > max_step) h_abs = max_step;
        if (h_abs < min_step) h_abs = min_step;
        while (!accepted) {
            if (h_abs < min_step) { status = -1; break; }
            h = h_abs; t_new = t + h;
            if (t_new > t1) { t_new = t1; h = t_new - t; h_abs = fabs(h); }
            for (st = 1; st < ns; ++st) {
                const double *a = tb->A + st * ns;
                for (i = 0; i < dim; ++i) {
                    double acc = 0.0;
                    for (r = 0; r < st; ++r) acc += a[r] * K[(long)r * dim + i];
                    tmp[i] = y[i] + h * acc;
                }
                rhs(s, t + tb->C[st] * h, tmp, K + (long)st * dim, work); ++nfev;
            }
            for (i = 0; i < dim; ++i) {
                double acc = 0.0;
                for (r = 0; r < ns; ++r) acc += tb->B[r] * K[(long)r * dim + i];
                y_new[i] = y[i] + h * acc;
            }
            rhs(s, t_new, y_new, K + (long)ns * dim, work); ++nfev;
            if (tb->kind == 0) {
                for (i = 0; i < dim; ++i) {
                    double acc = 0.0;
                    for (r = 0; r <= ns; ++r) acc += tb->E[r] * K[(long)r * dim + i];
                    err[i] = h * acc;
                }
                error_norm = rms_scaled(dim, err, y, y_new, rtol, atol);
            } else {
                double e5 = 0.0, e3 = 0.0;
                for (i = 0; i < dim; ++i) {
                    double a5 = 0.0, a3 = 0.0, sc = atol + rtol * fmax(fabs(y[i]), fabs(y_new[i]));
                    for (r = 0; r <= ns; ++r) {
                        a5 += tb->E5[r] * K[(long)r * dim + i];
                        a3 += tb->E3[r] * K[(long)r * dim + i];
                    }
                    a5 /= sc; a3 /= sc;
                    e5 += a5 * a5; e3 += a3 * a3;
                }
                error_norm = (e5 == 0.0 && e3 == 0.0) ? 0.0
                             : fabs(h) * e5 / sqrt((e5 + 0.01 * e3) * dim);
            }
            if (!(error_norm == error_norm)) error_norm = INFINITY;     /* NaN: reject */
            if (error_norm < 1.0) {
                double factor = error_norm == 0.0 ? 10.0
                                : fmin(10.0, 0.9 * pow(error_norm, err_exp));
                if (rejected && factor > 1.0) factor = 1.0;
                h_abs *= factor;
                accepted = 1;
            } else {
                h_abs *= fmax(0.2, 0.9 * pow(error_norm, err_exp));
                rejected = 1;
            }
        }
        if (status) break;
        for (i = 0; i < dim; ++i)
            if (!isfinite(y_new[i])) { status = -2; break; }
        if (status) break;
        /* the step t -> t_new is accepted: events, then the samples inside it */
        memcpy(f_new, K + (long)ns * dim, dim * sizeof(double));
        memcpy(dense.y_old, y, dim * sizeof(double));
        dense.t_old = t; dense.h = t_new - t; dense.ready = 0;
        {
            double t_hit = INFINITY;
            int which = -1, e;
            for (e = 0; e < nev; ++e) {
                double ga, gb, ta = t, tb_ = t_new, gm, tm;
                int it;
                if (!isfinite(e % 2 == 0 ? s->lo[e / 2] : s->hi[e / 2])) continue;
                ga = event_g(s, e, y); gb = event_g(s, e, y_new);
                if (!(ga > 0.0 && gb <= 0.0)) continue;
                dense_prepare(s, &dense, K, y_new, f_new, tmp, work, &nfev);
                for (it = 0; it < 200 && tb_ - ta > 4e-16 * fmax(1.0, fabs(tb_)); ++it) {
                    /* regula falsi (Illinois) with bisection safeguard */
                    tm = tb_ - gb * (tb_ - ta) / (gb - ga);
                    if (!(tm > ta && tm < tb_) || it % 4 == 3) tm = 0.5 * (ta + tb_);
                    dense_eval(&dense, tm, ybuf);
                    gm = event_g(s, e, ybuf);
                    if (gm > 0.0) { ta = tm; ga = gm; gb *= 0.5; }
                    else { tb_ = tm; gb = gm; ga *= 0.5; }
                }
                if (tb_ < t_hit) { t_hit = tb_; which = e; }
            }
            while (out < m && grid[out] <= t_new && grid[out] < t_hit) {
                if (grid[out] == t_new) memcpy(Y + out * dim, y_new, dim * sizeof(double));
                else {
                    dense_prepare(s, &dense, K, y_new, f_new, tmp, work, &nfev);
                    dense_eval(&dense, grid[out], Y + out * dim);
                }
                ++out;
            }
            if (which >= 0) {
                dense_eval(&dense, t_hit, event_out + 1);
                event_out[0] = t_hit;
                *event_which = which;
                t = t_hit;
                status = 1;
                break;
            }
        }
        t = t_new;
        memcpy(y, y_new, dim * sizeof(double));
        memcpy(K, f_new, dim * sizeof(double));         /* FSAL */
    }
    if (status < 0) {                               /* where it gave up: for the message */
        event_out[0] = t;
        memcpy(event_out + 1, y, dim * sizeof(double));
    }
    *count = out;
    *nfev_out = nfev;
    *t_reached = t;
    free(mem);
    return status;
}

/* -- many fixed-step simulations ----------------------------------------------------- */
typedef struct {
    long N, steps;
    int n, method;                  /* 0 RK4, 1 semi-implicit Euler */
    double dt;
    const double *q0, *qd0;         /* (N, n) */
    int tau_mode;                   /* 0 none, 1 (N, n) constant, 2 (N, steps, n) */
    const double *tau;
    int kind;                       /* RD_NONE, RD_PD, RD_PDG, RD_CT: per-rollout diagonal gains */
    const double *kp, *kd, *target; /* (N, n) */
    const double *tau_max;          /* n or NULL */
    const double *Fv, *Fc;          /* applied friction (NULL: none) */
    double eps;
    const double *Fvm, *Fcm;        /* the model's own friction (NULL: none) */
    rd_b3 fd, id;
    rd_b1 gravity;
    double *q_out, *qd_out;         /* (N, steps + 1, n) */
    double *tau_out;                /* (N, steps, n) */
    int threads, group;
} rd_rollout_args;

static void batch_accel(const rd_rollout_args *a, long B, const double *q, const double *qd,
                        const double *tau, double *tau_eff, double *qdd, double *tmp)
{
    int n = a->n;
    long k;
    const double *use = tau;
    (void)tmp;
    if (a->Fvm || a->Fv) {
        memcpy(tau_eff, tau, (size_t)B * n * sizeof(double));
        for (k = 0; k < B; ++k)
            friction_fix(n, a->Fvm, a->Fcm, a->Fv, a->Fc, a->eps, qd + k * n, tau_eff + k * n);
        use = tau_eff;
    }
    a->fd(B, q, qd, use, qdd, 1);
}

static void group_run(const rd_rollout_args *a, long first, long B, double *mem)
{
    int n = a->n;
    long bn = B * n, k, j, step, r;
    double *q = mem, *qd = q + bn, *tau = qd + bn, *qs = tau + bn, *qds = qs + bn,
           *acc = qds + bn, *sq = acc + bn, *sqd = sq + bn, *tau_eff = sqd + bn, *tmp = tau_eff + bn,
           *v = tmp + bn;
    double dt = a->dt;
    long stride = (a->steps + 1) * n;
    for (r = 0; r < B; ++r) {
        memcpy(q + r * n, a->q0 + (first + r) * n, n * sizeof(double));
        memcpy(qd + r * n, a->qd0 + (first + r) * n, n * sizeof(double));
        memcpy(a->q_out + (first + r) * stride, q + r * n, n * sizeof(double));
        memcpy(a->qd_out + (first + r) * stride, qd + r * n, n * sizeof(double));
    }
    for (step = 0; step < a->steps; ++step) {
        /* the torque of this step, held over it (zero-order hold) */
        for (r = 0; r < B; ++r)
            for (j = 0; j < n; ++j) {
                long g = (first + r) * n + j;
                double t0 = 0.0;
                if (a->tau_mode == 1) t0 = a->tau[g];
                else if (a->tau_mode == 2) t0 = a->tau[((first + r) * a->steps + step) * n + j];
                tau[r * n + j] = t0;
            }
        if (a->kind != RD_NONE) {
            for (r = 0; r < B; ++r)
                for (j = 0; j < n; ++j) {
                    long g = (first + r) * n + j;
                    double e = a->target[g] - q[r * n + j], ed = -qd[r * n + j];
                    v[r * n + j] = a->kind == RD_CT ? a->kp[g] * e + a->kd[g] * ed : 0.0;
                    if (a->kind != RD_CT) tau[r * n + j] += a->kp[g] * e + a->kd[g] * ed;
                }
            if (a->kind == RD_PDG) {
                a->gravity(B, q, tmp, 1);
                for (k = 0; k < bn; ++k) tau[k] += tmp[k];
            } else if (a->kind == RD_CT) {
                a->id(B, q, qd, v, tmp, 1);
                for (k = 0; k < bn; ++k) tau[k] += tmp[k];
            }
        }
        if (a->tau_max)
            for (r = 0; r < B; ++r)
                for (j = 0; j < n; ++j) tau[r * n + j] = clip(tau[r * n + j], a->tau_max[j]);
        if (a->method == 1) {                       /* semi-implicit (symplectic) Euler */
            batch_accel(a, B, q, qd, tau, tau_eff, acc, tmp);
            for (k = 0; k < bn; ++k) { qd[k] += dt * acc[k]; q[k] += dt * qd[k]; }
        } else {                                    /* classical RK4 */
            static const double cs[4] = {0.0, 0.5, 0.5, 1.0}, ws[4] = {1.0, 2.0, 2.0, 1.0};
            int st;
            memcpy(sq, q, bn * sizeof(double));
            memcpy(sqd, qd, bn * sizeof(double));
            for (st = 0; st < 4; ++st) {
                const double *cq = q, *cqd = qd;
                if (st > 0) {
                    for (k = 0; k < bn; ++k) {
                        qs[k] = q[k] + cs[st] * dt * v[k];     /* v: the previous stage's q' */
                        qds[k] = qd[k] + cs[st] * dt * acc[k];
                    }
                    cq = qs; cqd = qds;
                }
                batch_accel(a, B, cq, cqd, tau, tau_eff, acc, tmp);
                for (k = 0; k < bn; ++k) {
                    v[k] = cqd[k];
                    sq[k] += ws[st] * dt / 6.0 * cqd[k];
                    sqd[k] += ws[st] * dt / 6.0 * acc[k];
                }
            }
            memcpy(q, sq, bn * sizeof(double));
            memcpy(qd, sqd, bn * sizeof(double));
        }
        for (r = 0; r < B; ++r) {
            long at = (first + r) * stride + (step + 1) * n;
            memcpy(a->q_out + at, q + r * n, n * sizeof(double));
            memcpy(a->qd_out + at, qd + r * n, n * sizeof(double));
            memcpy(a->tau_out + ((first + r) * a->steps + step) * n, tau + r * n,
                   n * sizeof(double));
        }
    }
}

int rd_rollout(const rd_rollout_args *a)
{
    long group = a->group > 0 ? a->group : 16;
    long groups = (a->N + group - 1) / group, g;
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(a->threads > 0 ? a->threads : 1) if (a->threads > 1 && groups > 1)
#endif
    for (g = 0; g < groups; ++g) {
        long first = g * group, B = a->N - first < group ? a->N - first : group;
        double *mem = (double *)malloc((size_t)11 * B * a->n * sizeof(double));
        if (!mem) { failed = 1; continue; }
        group_run(a, first, B, mem);
        free(mem);
    }
    return failed ? -4 : 0;
}
