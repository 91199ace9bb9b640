"""The stabilizer's per-tick update in compiled C: the sensor reading (gather, noise, F/T
centre of pressure), the estimate, the law, the joint offsets, the sole tilt compensation
(:mod:`rh2_sim.balance.posture`: its measured tilt, lag and ankle offsets) and, for a
turning plan, the heading feedback — what :meth:`rh2_sim.balance.stabilizer.Stabilizer.update`
does in Python, bit for bit (docs/performance.md §5, "The stabilized walk"). The step
adjustment (:mod:`rh2_sim.balance.step_adjustment`) is not here: with it on, :func:`bind`
refuses and the Python update runs.

Why: the Python update is some 100 µs of small numpy and float calls per control tick
(≈ 0.3 of the tick's ``mj_step``); this is a few µs.

Bit for bit: the C code computes the Python code's expressions in its order in IEEE double
(compiled by :func:`rh2_sim.native_build.compiled` with no fused multiply-add); ``sin``,
``cos``, ``atan2``, ``pow``, ``sqrt`` and ``fmod`` are libm's, as Python's ``math`` and
float operators call them (through volatile pointers, so the compiler cannot turn
``pow(x, 2)`` into ``x * x`` or ``sin``/``cos`` into ``sincos``). What stays in numpy:
the noise draws (the generator's stream), the soles' ``np.cos``/``np.sin`` of the law
(numpy's SIMD functions: tabulated per distinct sole yaw pair once, by the same numpy
call), and the heading feedback's BLAS products of the landing consistency (the C update
stops before them and Python computes them, on the few ticks after a landing). The
``numpy.einsum`` contractions are done in C in the order numpy's ``einsum`` sums them
(its two-lane SIMD dot product on this build); :func:`_contractions_match` checks that on
random data when the kernel is loaded, and the Python path is kept where it does not match
(another numpy build or CPU); the sole tilt compensation's two contractions have the
estimator's and the law's shapes (``fij,j->fi``, ``fjc,nfc->nj``), so the same check covers
them. ``tests/balance/test_native_update.py`` checks a walk's recordings equal with and
without the kernel (with the sole tilt compensation too).

Where no compiler is found or ``RH2_SIM_NATIVE=0`` is set, :func:`bind` returns ``None``
and the stabilizer keeps its Python update (same numbers, slower).
"""

from __future__ import annotations

import ctypes
import functools

import numpy as np

from rh2_sim.native_build import compiled

__all__ = ["C_SOURCE", "NativeUpdate", "bind", "kernel"]

C_SOURCE = r"""
#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* libm through volatile pointers: the calls Python makes, not the compiler's rewrites */
static double (*volatile f_sin)(double) = sin;
static double (*volatile f_cos)(double) = cos;
static double (*volatile f_atan2)(double, double) = atan2;
static double (*volatile f_pow)(double, double) = pow;
static double (*volatile f_fmod)(double, double) = fmod;

#define RH2_PI 3.141592653589793  /* math.pi */

typedef struct {
    int64_t nj, ns, nv;          /* joints, plan samples, sensor values per tick */
    /* sensor channel (the walk's SensorRecorder, live) */
    int64_t c_sensors;           /* 1: gather, noise and CoP here; 0: read by Python */
    const double* sensordata;
    const int64_t* gather;       /* nv sensordata indices */
    int64_t noisy;
    const double* sigma;         /* nv - 1 */
    const double* draws;         /* nv - 1 standard normals of this tick */
    double* raw;                 /* (n_tick, nv) */
    double* values;              /* (n_tick, nv) */
    double* fz;                  /* (n_tick, 2) */
    double* cop;                 /* (n_tick, 2, 2) */
    const double* foot;          /* per foot: weight (3), its moment (3), h, sole x, y */
    double min_normal_force;
    /* encoders */
    const double* encoder;       /* nj: this tick's */
    const uint8_t* valid;        /* nj */
    double* held;                /* nj: the last valid */
    /* timing */
    double plan_start, plan_dt, t_sc;
    /* the plan's linearisation, per sample */
    const double *q, *r, *J, *Rr, *G, *H, *lift, *both, *xy, *yaw, *cosyaw, *sinyaw, *zmp;
    /* the law */
    double* law;                 /* the 26 state values, StabilizerLaw's order */
    int64_t started;
    double alpha, dt, omega, dcm_gain, ki, leak_time, max_zmp, zmp_gain, com_gain, max_com,
           adm, max_ankle, kf, max_dz, foot_force_min;
    /* outputs */
    double* offset;              /* nj */
    double* rate;                /* nj */
    double *log_com, *log_dcm, *log_zmp, *log_shift, *log_com_offset, *log_ankle, *log_joint;
    /* the heading feedback (0: none) */
    int64_t heading;
    const double* trunk_yaw;     /* ns */
    const double* S;             /* (ns, 2, 3, nj) */
    int64_t n_steps;
    const int64_t* step_foot;
    const double *step_t0, *step_t1;
    double h_alpha, h_gain, contact_force, absorb_time, absorb_window, h_dt, early;
    double* h_error;             /* 1 */
    double* corr;                /* 6 */
    double* corr_rate;           /* 6 */
    double* corr_held;           /* 6 */
    int64_t* swing;              /* 2 */
    int64_t* landed;             /* 2 */
    double* error;               /* nj: the joints' error for the landing consistency */
    /* this tick, between rh2_stab_tick and rh2_stab_finish */
    int64_t k, s, s_now;
    double t, zmp_x, zmp_y;
    /* the sole tilt compensation (0: none; balance/posture.py), its linearisation per
       sample in its own arrays */
    int64_t posture;
    const double* p_q;           /* (ns, nj) */
    const double* p_J;           /* (ns, 2, 3, nj) */
    const double* p_R;           /* (ns, 2, 3, 3) */
    const double* p_up;          /* (ns, 2, 3) */
    const uint8_t* p_ground;     /* (ns, 2) */
    const double* p_planned;     /* (ns, 2, 2) */
    const double* p_gains;       /* roll, pitch gain; roll, pitch feedforward gain */
    double p_alpha, p_dt, p_max, p_min_force;
    double* p_state;             /* offset (2, 2), rate (2, 2), tilt (2, 2) */
    double* log_tilt;            /* (n_tick, 2, 2): the offset above per tick */
} rh2_stab;

static int64_t sample_of(const rh2_stab* p, double t)
{
    int64_t k = (int64_t)rint((t - p->plan_start) / p->plan_dt);  /* round half even */
    if (k < 0) k = 0;
    return k < p->ns - 1 ? k : p->ns - 1;
}

static double clip(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

static double force_n(double v)
{
    const double big = 1.7976931348623157e308;
    return (v != v || v < 0.0) ? 0.0 : (v <= big ? v : big);
}

static double finite_or(double v)  /* numpy.nan_to_num of one float */
{
    const double big = 1.7976931348623157e308;
    if (v != v) return 0.0;
    return fabs(v) <= big ? v : copysign(big, v);
}

/* numpy einsum's dot product of two contiguous vectors (its two-lane SIMD loop:
   lanes of even and odd indices, blocks of eight summed last to first, then the tail),
   added to an output that starts at zero */
static double einsum_dot(const double* a, const double* b, int64_t n)
{
    double l0 = 0.0, l1 = 0.0;
    for (; n >= 8; n -= 8, a += 8, b += 8)
        for (int q = 3; q >= 0; --q) {
            l0 = a[2 * q] * b[2 * q] + l0;
            l1 = a[2 * q + 1] * b[2 * q + 1] + l1;
        }
    for (; n > 0; n -= 2, a += 2, b += 2) {
        l0 = a[0] * b[0] + l0;
        l1 = (n > 1 ? a[1] * b[1] : 0.0 * 0.0) + l1;
    }
    return 0.0 + (l0 + l1);
}

static double pair(double p0, double p1)  /* einsum_dot of two terms, without the output */
{
    return (p0 + 0.0) + (p1 + 0.0);
}

/* joint j of einsum("fjc,nfc->nj", H, Y) for one row Y (2 feet, 2): the ankle mapping H
   (2, nj, 2) of one plan sample */
static double ankle_dot(const double* H, const double* Y, int64_t nj, int64_t j)
{
    const double* h0 = H + 2 * j;
    const double* h1 = H + 2 * nj + 2 * j;
    double e2 = 0.0 + pair(h0[0] * Y[0], h0[1] * Y[1]);
    return e2 + pair(h1[0] * Y[2], h1[1] * Y[3]);
}

/* einsum("fa,faj->j", c, S): per output, c[f, a] * S[f, a, j] added in (f, a) order */
static void einsum_sole(const double* c, const double* S, int64_t nj, double* out)
{
    for (int64_t j = 0; j < nj; ++j) {
        double acc = 0.0;
        for (int i = 0; i < 6; ++i) acc = c[i] * S[i * nj + j] + acc;
        out[j] = acc;
    }
}

/* Python's float % (CPython float_rem) */
static double py_mod(double v, double w)
{
    double m = f_fmod(v, w);
    if (m) {
        if ((w < 0) != (m < 0)) m += w;
    } else {
        m = copysign(0.0, w);
    }
    return m;
}

/* contractions of the Python update, for the check against numpy (see the module) */
void rh2_stab_contractions(int64_t nj, const double* J, const double* v, const double* R,
                           const double* loc, const double* g, const double* X,
                           const double* h, const double* Y, const double* c,
                           const double* S, double* out)
{
    for (int i = 0; i < 6; ++i) *out++ = einsum_dot(J + i * nj, v, nj);          /* fij,j->fi */
    for (int f = 0; f < 2; ++f)
        for (int a = 0; a < 3; ++a) *out++ = einsum_dot(R + 3 * a, loc + 3 * f, 3); /* ab,fb->fa */
    for (int n = 0; n < 2; ++n)
        for (int64_t j = 0; j < nj; ++j) {                                        /* jc,nc->nj */
            double e1 = 0.0 + pair(g[2 * j] * X[2 * n], g[2 * j + 1] * X[2 * n + 1]);
            out[0] = e1;
            out[2 * nj] = ankle_dot(h, Y + 4 * n, nj, j);                          /* fjc,nfc->nj */
            ++out;
        }
    out += 2 * nj;
    einsum_sole(c, S, nj, out);                                                 /* fa,faj->j */
}

static void read_sensors(rh2_stab* p, int64_t k)
{
    const int64_t nv = p->nv;
    double* raw = p->raw + k * nv;
    double* v = p->values + k * nv;
    for (int64_t i = 0; i < nv; ++i) raw[i] = p->sensordata[p->gather[i]];
    if (!p->noisy) {
        for (int64_t i = 0; i < nv; ++i) v[i] = raw[i];
    } else {  /* RobotSensors.with_noise_into */
        double e[64];
        for (int64_t i = 0; i < nv - 1; ++i) e[i] = p->draws[i] * p->sigma[i];
        for (int64_t i = 4; i < nv; ++i) v[i] = raw[i] + e[i - 1];
        double d0 = e[0], d1 = e[1], d2 = e[2];
        double angle = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        double half = 0.5 * angle;
        if (angle > 0) {
            d0 = d0 / angle; d1 = d1 / angle; d2 = d2 / angle;
        } else {
            d0 = d1 = d2 = 0.0;
        }
        double sn = f_sin(half);
        double pw = raw[0], px = raw[1], py = raw[2], pz = raw[3];
        double qw = f_cos(half), qx = sn * d0, qy = sn * d1, qz = sn * d2;
        v[0] = pw * qw - px * qx - py * qy - pz * qz;
        v[1] = pw * qx + px * qw + py * qz - pz * qy;
        v[2] = pw * qy - px * qz + py * qw + pz * qx;
        v[3] = pw * qz + px * qy - py * qx + pz * qw;
    }
    /* the feet's CoP (walk/sensors.py: _TickCop) */
    const double* ft = v + 10;
    for (int i = 0; i < 2; ++i) {
        const double* c = p->foot + 9 * i;
        double fx = ft[6 * i], fy = ft[6 * i + 1], fz = ft[6 * i + 2];
        double tx = ft[6 * i + 3], ty = ft[6 * i + 4];
        double fc_z = -fz - c[2];
        p->fz[2 * k + i] = fc_z;
        double* cop = p->cop + 4 * k + 2 * i;
        if (fc_z < p->min_normal_force) {
            cop[0] = cop[1] = NAN;
            continue;
        }
        double fc_x = -fx - c[0], fc_y = -fy - c[1];
        double tc_x = -tx - c[3], tc_y = -ty - c[4];
        double h = c[6];
        double x = (-tc_y - h * fc_x) / fc_z, y = (tc_x - h * fc_y) / fc_z;
        cop[0] = x - c[7];
        cop[1] = y - c[8];
    }
}

/* StabilizerLaw._step_one */
static void law_step(rh2_stab* p, double rx, double ry, double zx, double zy, double f0,
                     double f1, double c0, double c1, double s0, double s1, int correct)
{
    double* st = p->law;
    double cx = st[0], cy = st[1], vx = st[2], vy = st[3], sx = st[6], sy = st[7];
    double ix = st[8], iy = st[9], ox = st[10], oy = st[11], orx = st[12], ory = st[13];
    double a0 = st[14], a1 = st[15], a2 = st[16], a3 = st[17];
    double r0 = st[18], r1 = st[19], r2 = st[20], r3 = st[21], ex = st[22], ey = st[23];
    double a = p->alpha, dt = p->dt, w = p->omega;
    if (!p->started) {
        cx = rx; cy = ry;
        p->started = 1;
    }
    double px = cx, py = cy;
    cx = cx + a * (rx - cx); cy = cy + a * (ry - cy);
    vx = vx + a * ((cx - px) / dt - vx); vy = vy + a * ((cy - py) / dt - vy);
    double qx = cx + vx / w, qy = cy + vy / w;
    double limit = p->max_zmp;
    double kk = 1.0 + p->dcm_gain / w;
    sx = kk * qx; sy = kk * qy;
    double ki = p->ki;
    if (ki > 0 && correct) {
        double held = limit / ki, tl = p->leak_time;
        ix = clip(ix + dt * (qx - ix / tl), -held, held);
        iy = clip(iy + dt * (qy - iy / tl), -held, held);
        sx = sx + ki * ix; sy = sy + ki * iy;
    }
    sx = clip(sx, -limit, limit); sy = clip(sy, -limit, limit);
    double tx, ty;
    if (isfinite(zx) && isfinite(zy)) {
        ex = ex + a * (zx - ex); ey = ey + a * (zy - ey);
        tx = ex - sx; ty = ey - sy;
    } else {
        tx = ty = 0.0;
    }
    if (correct) {
        double leak = 1.0 / p->leak_time, m = p->max_com;
        double kp = p->zmp_gain, kc = p->com_gain;
        double nx = clip(ox + (kp * tx - kc * cx - leak * ox) * dt, -m, m);
        double ny = clip(oy + (kp * ty - kc * cy - leak * oy) * dt, -m, m);
        orx = (nx - ox) / dt; ory = (ny - oy) / dt; ox = nx; oy = ny;
        f0 = force_n(f0); f1 = force_n(f1);
        double dx = -tx, dy = -ty;
        double lim = p->max_ankle, adm = p->adm;
        double g0 = adm * f0, g1 = adm * f1;
        double n0 = clip(a0 + (-g0 * (-s0 * dx + c0 * dy) - leak * a0) * dt, -lim, lim);
        double n1 = clip(a1 + (g0 * (c0 * dx + s0 * dy) - leak * a1) * dt, -lim, lim);
        double n2 = clip(a2 + (-g1 * (-s1 * dx + c1 * dy) - leak * a2) * dt, -lim, lim);
        double n3 = clip(a3 + (g1 * (c1 * dx + s1 * dy) - leak * a3) * dt, -lim, lim);
        r0 = (n0 - a0) / dt; r1 = (n1 - a1) / dt; r2 = (n2 - a2) / dt; r3 = (n3 - a3) / dt;
        a0 = n0; a1 = n1; a2 = n2; a3 = n3;
    }
    st[0] = cx; st[1] = cy; st[2] = vx; st[3] = vy; st[4] = qx; st[5] = qy;
    st[6] = sx; st[7] = sy; st[8] = ix; st[9] = iy; st[10] = ox; st[11] = oy;
    st[12] = orx; st[13] = ory; st[14] = a0; st[15] = a1; st[16] = a2; st[17] = a3;
    st[18] = r0; st[19] = r1; st[20] = r2; st[21] = r3; st[22] = ex; st[23] = ey;
}

/* StabilizerLaw._foot_force_one */
static void foot_force(rh2_stab* p, double f0, double f1, const double* xy,
                       const double* zmp, int both)
{
    double* st = p->law;
    f0 = force_n(f0); f1 = force_n(f1);
    int l0 = f0 >= p->foot_force_min, l1 = f1 >= p->foot_force_min;
    int active = (both && (l0 || l1)) || (l0 && l1);
    double xl = xy[0], yl = xy[1], xr = xy[2], yr = xy[3];
    double sx = st[6], sy = st[7];
    double dx = xl - xr, dy = yl - yr;
    double d2 = dx * dx + dy * dy;
    double alpha = clip((((zmp[0] + sx) - xr) * dx + ((zmp[1] + sy) - yr) * dy)
                        / (1e-12 > d2 ? 1e-12 : d2), 0.0, 1.0);
    double error = (f0 - f1) - (2.0 * alpha - 1.0) * (f0 + f1);
    double dz = st[24];
    double rate = (active ? p->kf * error : 0.0) - dz / p->leak_time;
    double nw = clip(dz + rate * p->dt, -p->max_dz, p->max_dz);
    st[24] = nw;
    st[25] = (nw - dz) / p->dt;
}

/* SoleTiltCompensation.step (measured_sole_tilt_rad included) at sample s from the held
   encoders, the world vertical in the trunk frame up (R_IMU's third row) and the feet's
   normal forces fz */
static void posture_step(rh2_stab* p, int64_t s, const double* up, const double* fz,
                         int correct)
{
    const int64_t nj = p->nj;
    double dq[64], w[6];
    for (int64_t j = 0; j < nj; ++j) dq[j] = p->held[j] - p->p_q[s * nj + j];
    for (int i = 0; i < 6; ++i) w[i] = einsum_dot(p->p_J + (6 * s + i) * nj, dq, nj);
    double *off = p->p_state, *rate = p->p_state + 4, *tilt = p->p_state + 8;
    double r0 = up[0], r1 = up[1], r2 = up[2];
    for (int f = 0; f < 2; ++f) {
        double wx = w[3 * f], wy = w[3 * f + 1], wz = w[3 * f + 2];
        const double* a = p->p_R + 9 * (2 * s + f);
        double vx = a[0] * r0 + a[3] * r1 + a[6] * r2;
        double vy = a[1] * r0 + a[4] * r1 + a[7] * r2;
        double vz = a[2] * r0 + a[5] * r1 + a[8] * r2;
        double ux = vx - (wy * vz - wz * vy), uy = vy - (wz * vx - wx * vz);
        const double* pu = p->p_up + 3 * (2 * s + f);
        tilt[2 * f] = uy - pu[1];
        tilt[2 * f + 1] = -(ux - pu[0]);
    }
    if (!correct) return;
    const uint8_t* ground = p->p_ground + 2 * s;
    int single = (ground[0] != 0) + (ground[1] != 0) == 1;
    const double* g = p->p_gains;
    const double* planned = p->p_planned + 4 * s;
    double lim = p->p_max;
    for (int f = 0; f < 2; ++f) {
        int active = finite_or(fz[f]) >= p->p_min_force && ground[f] != 0 && single;
        for (int c = 0; c < 2; ++c) {
            int i = 2 * f + c;
            double target = g[2 + c] * planned[i] + (active ? g[c] * tilt[i] : 0.0);
            double o = off[i];
            double n = o + p->p_alpha * (target - o);
            n = n < -lim ? -lim : (n > lim ? lim : n);
            rate[i] = (n - o) / p->p_dt;
            off[i] = n;
        }
    }
}

/* HeadingFeedback.step; 1 (nothing changed) where it needs the soles' mismatch and
   mismatch is NULL */
static int heading_step(rh2_stab* p, int64_t s, double imu_yaw, double t_plan,
                        const double* fz, const double* mismatch, int correct)
{
    double e = py_mod(imu_yaw - p->trunk_yaw[s] + RH2_PI, 2.0 * RH2_PI) - RH2_PI;
    double err = *p->h_error + p->h_alpha * (e - *p->h_error);
    double corr[6], rate[6] = {0, 0, 0, 0, 0, 0}, held[6];
    int64_t swing[2] = {p->swing[0], p->swing[1]}, landed[2] = {p->landed[0], p->landed[1]};
    for (int i = 0; i < 6; ++i) {
        corr[i] = p->corr[i];
        held[i] = p->corr_held[i];
    }
    if (correct) {
        for (int foot = 0; foot < 2; ++foot) {
            int64_t kk = -1;
            for (int64_t i = 0; i < p->n_steps; ++i)
                if (p->step_foot[i] == foot && p->step_t0[i] <= t_plan && t_plan < p->step_t1[i]) {
                    kk = i;
                    break;
                }
            double* c = corr + 3 * foot;
            if (kk >= 0 && swing[foot] != kk) {  /* lift-off */
                swing[foot] = kk;
                landed[foot] = 0;
                for (int i = 0; i < 3; ++i) held[3 * foot + i] = c[i];
            }
            if (!landed[foot] && kk >= 0) {
                double t0 = p->step_t0[kk], t1 = p->step_t1[kk];
                double tau = (t_plan - t0) / (t1 - t0);
                if (tau >= p->early && fz[foot] > p->contact_force) {
                    landed[foot] = 1;  /* an early touchdown */
                } else {
                    double sm = f_pow(tau, 3.0) * (10.0 - 15.0 * tau + 6.0 * f_pow(tau, 2.0));
                    double ds = 30.0 * f_pow(tau, 2.0) * f_pow(1.0 - tau, 2.0) / (t1 - t0);
                    double target[3] = {0.0, 0.0, -p->h_gain * err};
                    for (int i = 0; i < 3; ++i) {
                        double delta = target[i] - held[3 * foot + i];
                        c[i] = held[3 * foot + i] + sm * delta;
                        rate[3 * foot + i] = ds * delta;
                    }
                    continue;
                }
            }
            landed[foot] = 1;
            int64_t last = swing[foot];
            if (last < 0 || t_plan > p->step_t1[last] + p->absorb_window) continue;
            if (mismatch == NULL) return 1;  /* Python computes it (BLAS) and calls again */
            for (int i = 0; i < 3; ++i) {
                double r = (foot == 0 ? mismatch[i] : -mismatch[i]) / p->absorb_time;
                c[i] = c[i] + r * p->h_dt;
                rate[3 * foot + i] = r;
            }
        }
    }
    *p->h_error = err;
    for (int i = 0; i < 6; ++i) {
        p->corr[i] = corr[i];
        p->corr_rate[i] = rate[i];
        p->corr_held[i] = held[i];
    }
    for (int f = 0; f < 2; ++f) {
        p->swing[f] = swing[f];
        p->landed[f] = landed[f];
    }
    return 0;
}

static int finish(rh2_stab* p, const double* mismatch)
{
    const int64_t nj = p->nj, k = p->k;
    if (p->heading) {
        const double* v = p->values + k * p->nv;
        double w = v[0], x = v[1], y = v[2], z = v[3];
        double yaw = f_atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
        int correct = p->t >= p->plan_start - 1e-9;
        if (heading_step(p, p->s, yaw, p->t - p->plan_start, p->fz + 2 * k, mismatch, correct))
            return 1;
        double off[64], rt[64];
        const double* S = p->S + p->s_now * 6 * nj;
        einsum_sole(p->corr, S, nj, off);
        einsum_sole(p->corr_rate, S, nj, rt);
        for (int64_t j = 0; j < nj; ++j) {
            p->offset[j] = p->offset[j] + off[j];
            p->rate[j] = p->rate[j] + rt[j];
        }
    }
    const double* st = p->law;
    p->log_com[2 * k] = st[0]; p->log_com[2 * k + 1] = st[1];
    p->log_dcm[2 * k] = st[4]; p->log_dcm[2 * k + 1] = st[5];
    p->log_zmp[2 * k] = p->zmp_x; p->log_zmp[2 * k + 1] = p->zmp_y;
    p->log_shift[2 * k] = st[6]; p->log_shift[2 * k + 1] = st[7];
    p->log_com_offset[2 * k] = st[10]; p->log_com_offset[2 * k + 1] = st[11];
    for (int i = 0; i < 4; ++i) p->log_ankle[4 * k + i] = st[14 + i];
    for (int64_t j = 0; j < nj; ++j) p->log_joint[nj * k + j] = p->offset[j];
    for (int i = 0; i < 4; ++i) p->log_tilt[4 * k + i] = p->posture ? p->p_state[i] : 0.0;
    return 0;
}

/* Stabilizer.update of tick k at time t [s]: 0 done; 1: the heading feedback needs the
   soles' mismatch from p->error, then rh2_stab_finish */
int64_t rh2_stab_tick(rh2_stab* p, int64_t k, double t)
{
    const int64_t nj = p->nj;
    if (p->c_sensors) read_sensors(p, k);
    const double* v = p->values + k * p->nv;
    const double* fz = p->fz + 2 * k;
    const double* cop = p->cop + 4 * k;
    for (int64_t j = 0; j < nj; ++j)
        if (k == 0 || p->valid[j]) p->held[j] = p->encoder[j];
    int64_t s = sample_of(p, t - p->t_sc);
    /* the estimate (balance/estimator.py: estimate_tick) */
    double dq[64];
    for (int64_t j = 0; j < nj; ++j) dq[j] = p->held[j] - p->q[s * nj + j];
    double local[6];
    for (int i = 0; i < 6; ++i)
        local[i] = p->r[6 * s + i] + einsum_dot(p->J + (6 * s + i) * nj, dq, nj);
    double w = v[0], x = v[1], y = v[2], z = v[3];
    double norm = sqrt(w * w + x * x + y * y + z * z);
    w = w / norm; x = x / norm; y = y / norm; z = z / norm;
    double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                   2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                   2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
    double ex[2], ey[2];
    for (int f = 0; f < 2; ++f) {
        ex[f] = einsum_dot(R, local + 3 * f, 3) - p->Rr[6 * s + 3 * f];
        ey[f] = einsum_dot(R + 3, local + 3 * f, 3) - p->Rr[6 * s + 3 * f + 1];
    }
    double l[2];
    for (int f = 0; f < 2; ++f)
        l[f] = (isfinite(fz[f]) && fz[f] >= p->min_normal_force) ? fz[f] : 0.0;
    double total = l[0] + l[1];
    double w0 = 0.5, w1 = 0.5;
    if (total > 0) {
        w0 = l[0] / total;
        w1 = l[1] / total;
    }
    double cex = w0 * ex[0] + w1 * ex[1], cey = w0 * ey[0] + w1 * ey[1];
    double zmp_x = NAN, zmp_y = NAN;
    if (total > 0) {
        double ax[2], ay[2];
        for (int f = 0; f < 2; ++f) {
            double yw = p->yaw[2 * s + f];
            double c = f_cos(yw), sn = f_sin(yw);
            double cx = finite_or(cop[2 * f]), cy = finite_or(cop[2 * f + 1]);
            ax[f] = p->xy[4 * s + 2 * f] + (c * cx - sn * cy);
            ay[f] = p->xy[4 * s + 2 * f + 1] + (sn * cx + c * cy);
        }
        zmp_x = w0 * ax[0] + w1 * ax[1];
        zmp_y = w0 * ay[0] + w1 * ay[1];
    }
    /* the law */
    int correct = t >= p->plan_start - 1e-9;
    law_step(p, cex, cey, zmp_x - p->zmp[2 * s], zmp_y - p->zmp[2 * s + 1], l[0], l[1],
             p->cosyaw[2 * s], p->cosyaw[2 * s + 1], p->sinyaw[2 * s], p->sinyaw[2 * s + 1],
             correct);
    int64_t s_now = sample_of(p, t);
    /* the offset and its rate: G (Δc, Δċ) + H (ankle offsets, rates) */
    const double* st = p->law;
    const double* G = p->G + s_now * nj * 2;
    const double* H = p->H + s_now * 2 * nj * 2;
    for (int n = 0; n < 2; ++n) {
        double X0 = st[10 + 2 * n], X1 = st[11 + 2 * n];
        const double* Y = st + 14 + 4 * n;
        double* out = n == 0 ? p->offset : p->rate;
        for (int64_t j = 0; j < nj; ++j) {
            double e1 = 0.0 + pair(G[2 * j] * X0, G[2 * j + 1] * X1);
            out[j] = e1 + ankle_dot(H, Y, nj, j);
        }
    }
    if (p->posture) {  /* the stance sole's measured tilt, at its ankle: H (offset, rate) */
        posture_step(p, s, R + 6, fz, correct);
        for (int n = 0; n < 2; ++n) {
            const double* Y = p->p_state + 4 * n;
            double* out = n == 0 ? p->offset : p->rate;
            for (int64_t j = 0; j < nj; ++j) out[j] = out[j] + ankle_dot(H, Y, nj, j);
        }
    }
    if (p->kf > 0 && correct) {
        foot_force(p, fz[0], fz[1], p->xy + 4 * s, p->zmp + 2 * s, p->both[s] != 0.0);
        const double* lift = p->lift + s_now * nj;
        for (int64_t j = 0; j < nj; ++j) {
            p->offset[j] = p->offset[j] + lift[j] * st[24];
            p->rate[j] = p->rate[j] + lift[j] * st[25];
        }
    }
    p->k = k; p->s = s; p->s_now = s_now; p->t = t; p->zmp_x = zmp_x; p->zmp_y = zmp_y;
    if (p->heading) {  /* the joints' error against the reference they got so far */
        double hoff[64];
        einsum_sole(p->corr, p->S + s_now * 6 * nj, nj, hoff);
        for (int64_t j = 0; j < nj; ++j)
            p->error[j] = p->held[j] - ((p->q[s * nj + j] + p->offset[j]) + hoff[j]);
    }
    return finish(p, NULL);
}

/* the rest of tick p->k with the soles' mismatch (3) */
int64_t rh2_stab_finish(rh2_stab* p, const double* mismatch)
{
    return finish(p, mismatch);
}
"""

_P, _L, _D = ctypes.c_void_p, ctypes.c_int64, ctypes.c_double


class _StabStruct(ctypes.Structure):
    _fields_ = [
        ("nj", _L), ("ns", _L), ("nv", _L),
        ("c_sensors", _L), ("sensordata", _P), ("gather", _P), ("noisy", _L), ("sigma", _P),
        ("draws", _P), ("raw", _P), ("values", _P), ("fz", _P), ("cop", _P), ("foot", _P),
        ("min_normal_force", _D),
        ("encoder", _P), ("valid", _P), ("held", _P),
        ("plan_start", _D), ("plan_dt", _D), ("t_sc", _D),
        *((name, _P) for name in ("q", "r", "J", "Rr", "G", "H", "lift", "both", "xy", "yaw",
                                  "cosyaw", "sinyaw", "zmp")),
        ("law", _P), ("started", _L),
        *((name, _D) for name in ("alpha", "dt", "omega", "dcm_gain", "ki", "leak_time",
                                  "max_zmp", "zmp_gain", "com_gain", "max_com", "adm",
                                  "max_ankle", "kf", "max_dz", "foot_force_min")),
        ("offset", _P), ("rate", _P),
        *((name, _P) for name in ("log_com", "log_dcm", "log_zmp", "log_shift",
                                  "log_com_offset", "log_ankle", "log_joint")),
        ("heading", _L), ("trunk_yaw", _P), ("S", _P), ("n_steps", _L), ("step_foot", _P),
        ("step_t0", _P), ("step_t1", _P),
        *((name, _D) for name in ("h_alpha", "h_gain", "contact_force", "absorb_time",
                                  "absorb_window", "h_dt", "early")),
        *((name, _P) for name in ("h_error", "corr", "corr_rate", "corr_held", "swing",
                                  "landed", "error")),
        ("k", _L), ("s", _L), ("s_now", _L), ("t", _D), ("zmp_x", _D), ("zmp_y", _D),
        ("posture", _L),
        *((name, _P) for name in ("p_q", "p_J", "p_R", "p_up", "p_ground", "p_planned",
                                  "p_gains")),
        *((name, _D) for name in ("p_alpha", "p_dt", "p_max", "p_min_force")),
        ("p_state", _P), ("log_tilt", _P),
    ]


_MAX_JOINTS = 64  # the C code's stack buffers
_MAX_VALUES = 65


def _contractions_match(lib: ctypes.CDLL, n_joint: int, trials: int = 64) -> bool:
    """Whether the C contractions give numpy ``einsum``'s results bit for bit (the Python
    update's five ``einsum`` calls, its shapes and contiguous operands) on random data."""
    rng = np.random.default_rng(20261215)
    out = np.empty(12 + 5 * n_joint)
    for _ in range(trials):
        def draw(*shape):
            return (rng.standard_normal(shape) * 10.0 ** rng.integers(-4, 3, shape))
        J, v, R, loc = draw(2, 3, n_joint), draw(n_joint), draw(3, 3), draw(2, 3)
        g, X, h, Y = draw(n_joint, 2), draw(2, 2), draw(2, n_joint, 2), draw(2, 2, 2)
        c, S = draw(2, 3), draw(2, 3, n_joint)
        lib.rh2_stab_contractions(n_joint, *(a.ctypes.data for a in (J, v, R, loc, g, X, h, Y,
                                                                      c, S, out)))
        want = np.concatenate([np.einsum("fij,j->fi", J, v).ravel(),
                               np.einsum("ab,fb->fa", R, loc).ravel(),
                               np.einsum("jc,nc->nj", g, X).ravel(),
                               np.einsum("fjc,nfc->nj", h, Y).ravel(),
                               np.einsum("fa,faj->j", c, S)])
        if not np.array_equal(out.view(np.int64), want.view(np.int64)):
            return False
    return True


@functools.cache
def _load() -> ctypes.CDLL | None:
    lib = compiled("stabilizer_update", C_SOURCE)
    if lib is None:
        return None
    lib.rh2_stab_contractions.argtypes = [_L] + [_P] * 11
    lib.rh2_stab_contractions.restype = None
    lib.rh2_stab_tick.argtypes = [ctypes.POINTER(_StabStruct), _L, _D]
    lib.rh2_stab_tick.restype = _L
    lib.rh2_stab_finish.argtypes = [ctypes.POINTER(_StabStruct), _P]
    lib.rh2_stab_finish.restype = _L
    return lib


def kernel() -> ctypes.CDLL | None:
    """The compiled update, or ``None`` where unavailable (no C compiler,
    ``RH2_SIM_NATIVE=0``); built once per process."""
    return _load()


@functools.cache
def _checked(n_joint: int) -> bool:
    lib = _load()
    return lib is not None and _contractions_match(lib, n_joint)


def _f64(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def _sole_trig(yaw_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.cos``, ``np.sin`` of every plan sample's two sole yaws [rad], (n_s, 2), each
    computed as the law computes it (``StabilizerLaw._cos_sin``: numpy on the pair), once
    per distinct pair (distinct bits: −0.0 is not 0.0, whose sine differs in sign)."""
    bits, inverse = np.unique(_f64(yaw_rad).view(np.int64), axis=0, return_inverse=True)
    rows = bits.view(np.float64)
    cos, sin = np.empty_like(rows), np.empty_like(rows)
    for i, row in enumerate(rows):
        angle = np.array(row.tolist())
        cos[i], sin[i] = np.cos(angle), np.sin(angle)
    inverse = inverse.reshape(-1)
    return _f64(cos[inverse]), _f64(sin[inverse])


class NativeUpdate:
    """The compiled update bound to one walk's stabilizer, its sensor channel and its
    recordings (:func:`bind`)."""

    def __init__(self, lib: ctypes.CDLL, stabilizer, n_tick: int, stepper):
        from rh2_sim.balance.heading import EARLY_CONTACT_FRACTION
        from rh2_sim.balance.law import FOOT_FORCE_MIN_N
        from rh2_sim.balance.posture import SOLE_TILT_MIN_FORCE_N
        from rh2_sim.walk.sensors import MIN_NORMAL_FORCE_N

        st, lin, law, sensors = stabilizer, stabilizer.lin, stabilizer.law, stabilizer.sensors
        p = st.params
        keep: list = []

        def ptr(a: np.ndarray) -> int:
            if not a.flags.c_contiguous:
                raise ValueError("the kernel's arrays are C-contiguous")
            keep.append(a)
            return a.ctypes.data

        s = _StabStruct()
        n_j = lin.q_rad.shape[1]
        robot = sensors.sensors
        s.nj, s.ns, s.nv = n_j, lin.n_samples, robot.n_values
        self._python_sensors = sensors.frame_faults is not None
        s.c_sensors = 0 if self._python_sensors else 1
        s.sensordata = ptr(stepper.plant.data.sensordata)
        s.gather = ptr(np.ascontiguousarray(robot._gather, dtype=np.int64))
        s.noisy = int(robot._noisy)
        s.sigma = ptr(_f64(robot._sigma))
        self._draws = np.zeros(robot._sigma.size)
        self._rng = robot.rng if robot._noisy and not self._python_sensors else None
        s.draws = ptr(self._draws)
        s.raw, s.values = ptr(sensors.raw), ptr(sensors.values)
        s.fz, s.cop = ptr(sensors.normal_force_n), ptr(sensors.cop_m)
        s.foot = ptr(_f64([[*w, *m, h, ox, oy] for w, m, h, ox, oy in sensors._cop.feet]))
        s.min_normal_force = MIN_NORMAL_FORCE_N
        self._encoder = np.zeros((1, n_j))
        self._valid = np.ones((1, n_j), dtype=np.uint8)
        # without encoder faults every sample is valid: the flags are not copied per tick
        self._copy_valid = stepper.faults is not None
        self.held_encoder_rad = np.zeros((1, n_j))
        """The encoders as the stabilizer holds them (a lost frame: the last valid)."""
        s.encoder, s.valid, s.held = (ptr(self._encoder), ptr(self._valid),
                                      ptr(self.held_encoder_rad))
        s.plan_start, s.plan_dt, s.t_sc = st.plan_start_s, st.plan_dt_s, st.t_sc
        cos, sin = _sole_trig(lin.sole_yaw_rad)
        for name, a in (("q", lin.q_rad), ("r", lin.com_from_sole_m),
                        ("J", lin.com_jacobian_m_per_rad), ("Rr", lin.planned_com_from_sole_m),
                        ("G", lin.com_correction_rad_per_m), ("H", lin.ankle_correction),
                        ("lift", st._lift_rad_per_m), ("both", lin.both_feet_planned),
                        ("xy", lin.sole_xy_m), ("yaw", lin.sole_yaw_rad), ("cosyaw", cos),
                        ("sinyaw", sin), ("zmp", lin.zmp_m)):
            setattr(s, name, ptr(_f64(a)))
        self._law = law
        s.law, s.started = ptr(law._flat), int(law._started)
        for name, value in (
                ("alpha", law.alpha), ("dt", law.dt), ("omega", law.omega),
                ("dcm_gain", p.dcm_gain_per_s), ("ki", p.dcm_integral_gain_per_s),
                ("leak_time", p.leak_time_s), ("max_zmp", p.max_zmp_shift_m),
                ("zmp_gain", p.zmp_gain_per_s), ("com_gain", p.com_gain_per_s),
                ("max_com", p.max_com_offset_m), ("adm", p.ankle_admittance_rad_per_n_m_s),
                ("max_ankle", p.max_ankle_offset_rad), ("kf", p.foot_force_gain_m_per_n_s),
                ("max_dz", p.max_foot_height_difference_m),
                ("foot_force_min", FOOT_FORCE_MIN_N)):
            setattr(s, name, float(value))
        ref = st.reference
        s.offset, s.rate = ptr(ref.offset_rad), ptr(ref.offset_rate_rad_s)
        log = st.log
        for name, key in (("log_com", "com_error_m"), ("log_dcm", "dcm_error_m"),
                          ("log_zmp", "measured_zmp_m"), ("log_shift", "zmp_shift_m"),
                          ("log_com_offset", "com_offset_m"), ("log_ankle", "ankle_offset_rad"),
                          ("log_joint", "joint_offset_rad")):
            setattr(s, name, ptr(log[key]))
        heading = self.heading = st.heading
        self._error = np.zeros(n_j)
        self._heading_state = np.zeros(1)
        self._swing = np.full(2, -1, dtype=np.int64)
        self._landed = np.ones(2, dtype=np.int64)
        if heading is not None:
            hl = heading.lin
            s.heading = 1
            s.trunk_yaw, s.S = ptr(_f64(hl.trunk_yaw_rad)), ptr(_f64(hl.sole_correction))
            self._sole_jacobian = hl.sole_jacobian
            s.n_steps = len(hl.swings_s)
            steps = np.array(hl.swings_s, dtype=float).reshape(-1, 3)
            s.step_foot = ptr(np.ascontiguousarray(steps[:, 0], dtype=np.int64))
            s.step_t0, s.step_t1 = ptr(_f64(steps[:, 1])), ptr(_f64(steps[:, 2]))
            hp = heading.params
            for name, value in (("h_alpha", heading.alpha), ("h_gain", hp.heading_gain),
                                ("contact_force", hp.landing_contact_force_n),
                                ("absorb_time", hp.landing_absorb_time_s),
                                ("absorb_window", hp.landing_absorb_window_s),
                                ("h_dt", heading.dt_s), ("early", EARLY_CONTACT_FRACTION)):
                setattr(s, name, float(value))
            self._heading_state[0] = heading.error_rad
            self._swing[:], self._landed[:] = heading._swing, heading._landed
            for name in ("correction", "correction_rate", "_held"):
                if not getattr(heading, name).flags.c_contiguous:
                    setattr(heading, name, np.ascontiguousarray(getattr(heading, name)))
            s.corr, s.corr_rate = ptr(heading.correction), ptr(heading.correction_rate)
            s.corr_held = ptr(heading._held)
        s.h_error, s.swing, s.landed = (ptr(self._heading_state), ptr(self._swing),
                                        ptr(self._landed))
        s.error = ptr(self._error)
        posture = self.posture = st.posture
        self._posture_state = np.zeros(12)  # offset (2, 2), rate (2, 2), tilt (2, 2)
        if posture is not None:
            pl = posture.lin
            s.posture = 1
            for name, a in (("p_q", pl.q_rad), ("p_J", pl.sole_angular_jacobian),
                            ("p_R", pl.sole_in_trunk), ("p_up", pl.planned_up),
                            ("p_planned", pl.planned_tilt_rad),
                            ("p_gains", np.concatenate([posture.gain,
                                                        posture.feedforward_gain]))):
                setattr(s, name, ptr(_f64(a)))
            s.p_ground = ptr(np.ascontiguousarray(pl.on_ground, dtype=np.uint8))
            s.p_alpha, s.p_dt = float(posture.alpha), float(posture.dt)
            s.p_max, s.p_min_force = float(posture.max_offset_rad), SOLE_TILT_MIN_FORCE_N
            self._posture_state[:] = np.concatenate(
                [posture.offset_rad, posture.rate_rad_s, posture.tilt_rad], axis=None)
        s.p_state = ptr(self._posture_state)
        s.log_tilt = ptr(log["sole_tilt_offset_rad"])
        self._keep = (keep, stepper.plant.data)
        self._struct = s
        self._ref = ctypes.byref(s)
        self._tick, self._finish = lib.rh2_stab_tick, lib.rh2_stab_finish
        self._sensors = sensors

    def update(self, k: int, stepper) -> None:
        """:meth:`Stabilizer.update` of tick ``k`` (the same numbers)."""
        sensors = self._sensors
        if self._python_sensors:  # frame faults: the recorder reads (jitter, held frames)
            sensors.read(k, stepper)
        else:
            if self._rng is not None:
                self._rng.standard_normal(out=self._draws)
            sensors.n = k + 1
        np.copyto(self._encoder, stepper.encoder_rad)
        if self._copy_valid:
            np.copyto(self._valid, stepper.sample_valid)
        if self._tick(self._ref, k, stepper.t_s):
            # the landing consistency's soles' mismatch, as HeadingFeedback.step: numpy (BLAS)
            jac = self._sole_jacobian[self._struct.s]
            error = self._error.copy()
            mismatch = _f64(jac[0] @ error - jac[1] @ error)
            self._finish(self._ref, mismatch.ctypes.data)

    def sync(self) -> None:
        """Copy the kernel's scalar state back to the law, the heading feedback and the
        sole tilt compensation."""
        self._law._started = bool(self._struct.started)
        if self.posture is not None:
            offset, rate, tilt = self._posture_state.reshape(3, 2, 2).copy()
            self.posture.offset_rad, self.posture.rate_rad_s = offset, rate
            self.posture.tilt_rad = tilt
        if self.heading is not None:
            self.heading.error_rad = float(self._heading_state[0])
            self.heading._swing = [int(v) for v in self._swing]
            self.heading._landed = [bool(v) for v in self._landed]


def bind(stabilizer, n_tick: int, stepper) -> NativeUpdate | None:
    """The compiled update for ``stabilizer``'s walk (after its ``start`` and its sensor
    channel's), or ``None``: no kernel (no compiler, ``RH2_SIM_NATIVE=0``), a numpy whose
    ``einsum`` sums in another order than the C code, sizes beyond its buffers, or the
    step adjustment on (:mod:`rh2_sim.balance.step_adjustment`: the Python update only).
    The sole tilt compensation (:mod:`rh2_sim.balance.posture`) is compiled too."""
    if stabilizer.step_adjustment is not None:
        return None
    lib = _load()
    n_joint = stabilizer.lin.q_rad.shape[1]
    if (lib is None or n_joint > _MAX_JOINTS
            or stabilizer.sensors.sensors.n_values > _MAX_VALUES
            or stepper.plant.shape[0] != 1 or not _checked(n_joint)
            or (stabilizer.posture is not None
                and stabilizer.posture.lin.q_rad.shape[1] != n_joint)):
        return None
    return NativeUpdate(lib, stabilizer, n_tick, stepper)

