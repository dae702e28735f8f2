/*
 * Compiled forms of the per-sample fusion kernels of hoov_edge.fusion (one stream, the live path).
 *
 * Every function here is a line-by-line transcription of the Python reference kernel it names (ekf.py
 * _step / _measure / _ori_update, pinch.py _pinch_scalar, resample.py CausalHeadResampler.query,
 * features.py x_row_lanes): the same IEEE double operations in the same order, nothing reassociated, no
 * fused multiply-add (built with -ffp-contract=off; see setup.py), only + - * / sqrt and comparisons.
 * The results are therefore the very same floats as the Python kernels give; tests/test_fusion_native.py
 * compares the two bit for bit on random streams that reach every branch. KERNEL_ABI (exported as ABI)
 * changes with every change of a kernel's state or configuration layout; hoov_edge.fusion.native refuses
 * a module built from other sources (a stale in-place build). Units: s, rad, rad/s, m/s^2 (as the Python kernels).
 * fuse_block and x_rows run the same kernels over the samples of one block in one call (the runtime's
 * StreamingFusion.push_block / x_rows), the same operations per sample as the single-sample calls.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

#define GRAVITY 9.80665 /* m/s^2 */

/* ------------------------------------------------------------------------------- lane geometry */
static void q_mul(const double a[4], const double b[4], double o[4])
{
    double aw = a[0], ax = a[1], ay = a[2], az = a[3];
    double bw = b[0], bx = b[1], by = b[2], bz = b[3];
    o[0] = aw * bw - ax * bx - ay * by - az * bz;
    o[1] = aw * bx + ax * bw + ay * bz - az * by;
    o[2] = aw * by - ax * bz + ay * bw + az * bx;
    o[3] = aw * bz + ax * by - ay * bx + az * bw;
}

static void q_normalize(const double q[4], double o[4])
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    o[0] = q[0] / n;
    o[1] = q[1] / n;
    o[2] = q[2] / n;
    o[3] = q[3] / n;
}

static void q_matrix(const double q[4], double m[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double xx = x * x, yy = y * y, zz = z * z;
    double xy = x * y, xz = x * z, yz = y * z;
    double wx = w * x, wy = w * y, wz = w * z;
    m[0] = 1.0 - 2.0 * (yy + zz);
    m[1] = 2.0 * (xy - wz);
    m[2] = 2.0 * (xz + wy);
    m[3] = 2.0 * (xy + wz);
    m[4] = 1.0 - 2.0 * (xx + zz);
    m[5] = 2.0 * (yz - wx);
    m[6] = 2.0 * (xz - wy);
    m[7] = 2.0 * (yz + wx);
    m[8] = 1.0 - 2.0 * (xx + yy);
}

static void m_apply(const double m[9], const double v[3], double o[3])
{
    double r0 = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
    double r1 = m[3] * v[0] + m[4] * v[1] + m[5] * v[2];
    double r2 = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
    o[0] = r0;
    o[1] = r1;
    o[2] = r2;
}

static void m_apply_t(const double m[9], const double v[3], double o[3])
{
    double r0 = m[0] * v[0] + m[3] * v[1] + m[6] * v[2];
    double r1 = m[1] * v[0] + m[4] * v[1] + m[7] * v[2];
    double r2 = m[2] * v[0] + m[5] * v[1] + m[8] * v[2];
    o[0] = r0;
    o[1] = r1;
    o[2] = r2;
}

/* exp of a small rotation vector (rad): Taylor series to theta^8, normalised
 * (geometry.lq_from_rotvec_small) */
static void q_from_rotvec_small(double rx, double ry, double rz, double o[4])
{
    double t2 = rx * rx + ry * ry + rz * rz;
    double h2 = 0.25 * t2;
    double c = 1.0 - h2 * (0.5 - h2 * (1.0 / 24.0 - h2 * (1.0 / 720.0 - h2 * (1.0 / 40320.0))));
    double s =
        0.5 * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 * (1.0 / 5040.0 - h2 * (1.0 / 362880.0)))));
    double q[4] = {c, s * rx, s * ry, s * rz};
    q_normalize(q, o);
}

/* Ops.maximum / Ops.minimum of the scalar mode: a if a >= b else b (a if a <= b else b) */
static double op_max(double a, double b) { return a >= b ? a : b; }
static double op_min(double a, double b) { return a <= b ? a : b; }

static int nargs_is(Py_ssize_t nargs, Py_ssize_t want, const char *name)
{
    if (nargs == want)
        return 0;
    PyErr_Format(PyExc_TypeError, "%s takes %zd arguments (%zd given)", name, want, nargs);
    return -1;
}

static int float_arg(PyObject *o, double *out)
{
    *out = PyFloat_AsDouble(o);
    return (*out == -1.0 && PyErr_Occurred()) ? -1 : 0;
}

/* exactly ``want`` positional float arguments */
static int parse_doubles(PyObject *const *args, Py_ssize_t n, double *out, const char *name, Py_ssize_t want)
{
    if (nargs_is(n, want, name) < 0)
        return -1;
    for (Py_ssize_t i = 0; i < n; i++)
        if (float_arg(args[i], out + i) < 0)
            return -1;
    return 0;
}

static int seq_doubles(PyObject *seq, double *out, Py_ssize_t want, const char *what)
{
    PyObject *f = PySequence_Fast(seq, what);
    if (f == NULL)
        return -1;
    if (PySequence_Fast_GET_SIZE(f) != want) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd values, got %zd", what, want,
                     PySequence_Fast_GET_SIZE(f));
        Py_DECREF(f);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(f);
    for (Py_ssize_t i = 0; i < want; i++) {
        if (float_arg(items[i], out + i) < 0) {
            Py_DECREF(f);
            return -1;
        }
    }
    Py_DECREF(f);
    return 0;
}

static int no_kwds(PyObject *kwds, const char *name)
{
    if (kwds == NULL || PyDict_GET_SIZE(kwds) == 0)
        return 0;
    PyErr_Format(PyExc_TypeError, "%s takes no keyword arguments", name);
    return -1;
}

/* tp_init of a type constructed from one configuration sequence of ``n`` floats */
static int init_config(PyObject *args, PyObject *kwds, double *cfg, Py_ssize_t n, const char *type,
                       const char *what)
{
    PyObject *seq;
    if (no_kwds(kwds, type) < 0 || !PyArg_ParseTuple(args, "O", &seq))
        return -1;
    return seq_doubles(seq, cfg, n, what);
}

static PyObject *tuple_of(const double *v, Py_ssize_t n)
{
    PyObject *t = PyTuple_New(n);
    if (t == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *f = PyFloat_FromDouble(v[i]);
        if (f == NULL) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, i, f);
    }
    return t;
}

/* a float vector argument: a tuple (fast path) or any sequence of numbers */
static int vec_arg(PyObject *o, double *out, Py_ssize_t n, const char *what)
{
    if (PyTuple_CheckExact(o) && PyTuple_GET_SIZE(o) == n) {
        for (Py_ssize_t i = 0; i < n; i++) {
            PyObject *v = PyTuple_GET_ITEM(o, i);
            if (PyFloat_CheckExact(v))
                out[i] = PyFloat_AS_DOUBLE(v);
            else if (float_arg(v, out + i) < 0)
                return -1;
        }
        return 0;
    }
    return seq_doubles(o, out, n, what);
}

/* ===================================================================================== the EKF */
/* configuration, in the order hoov_edge.fusion.ekf.native_config builds it (EKFConfig's fields in
 * declaration order, then cos(reset_angle / 2) computed by Python's math.cos) */
enum {
    C_GYRO_NOISE, C_GYRO_SCALE_NOISE, C_ACC_NOISE, C_ACC_DYN_GAIN, C_ACC_RATE_GAIN, C_ACC_CLIP_GAIN,
    C_CLIP_HOLD, C_ACC_CLIP_IN, C_DYN_TAU, C_INNOV_GATE, C_ACC_TAU, C_ACC_TAU_REST, C_REST_FAST_T, C_ACC_NOISE_REST, C_BIAS_DYN_MAX,
    C_BIAS_RATE_MAX, C_UPDATE_INTERVAL, C_REST_RATE, C_BIAS_WALK, C_BIAS_INIT_SIGMA, C_BIAS_CLIP, C_REST_GYRO_TH, C_REST_ACC_TH, C_REST_TAU, C_REST_FAST_TAU, C_REST_MIN_T, C_REST_BIAS_SIGMA, C_ACC_RANGE,
    C_GYRO_RANGE, C_MAX_DT, C_GAP_RATE_SIGMA, C_INIT_TILT_SIGMA, C_INIT_YAW_SIGMA, C_RESET_ANGLE,
    C_COS_HALF_RESET, C_NCFG
};

/* statistics, in the order of ekf.STAT_NAMES */
enum {
    S_SAMPLES, S_SKIPPED_NONFINITE, S_SKIPPED_DT, S_GAPS, S_GYRO_SATURATED, S_ACC_SATURATED,
    S_ACC_INNOV_SCALED, S_BIAS_FROZEN, S_ACC_HELD, S_REST, S_ORI_UPDATES, S_ORI_RESETS,
    S_ORI_REJECTED, S_NSTATS
};

typedef struct {
    double q[4], b[3], p[36], sa[9], qa, sdt, glp[3], alp[3], awl[3], r[9], dlp, t, t_upd, wlp, clp, rest_t, t_clip;
    double gfl[3], afl[3], rest_ft; /* the fast rest detector (ekf.EKFConfig.rest_fast_tau) */
    int init;
    long long st[S_NSTATS];
} EkfState;

typedef struct {
    PyObject_HEAD
    double c[C_NCFG];
    EkfState s;
} EkfObject;

static void ekf_reset_state(EkfState *s)
{
    memset(s, 0, sizeof(*s));
    s->q[0] = 1.0;
    s->alp[1] = GRAVITY;
    s->afl[1] = GRAVITY;
    s->awl[1] = GRAVITY;
    s->r[0] = 1.0;
    s->r[4] = 1.0;
    s->r[8] = 1.0;
    s->t_clip = -1e9;
}

static void init_p(const double *c, double z, double p[36])
{
    double tv = c[C_INIT_TILT_SIGMA] * c[C_INIT_TILT_SIGMA] + z;
    double yv = c[C_INIT_YAW_SIGMA] * c[C_INIT_YAW_SIGMA] + z;
    double bv = c[C_BIAS_INIT_SIGMA] * c[C_BIAS_INIT_SIGMA] + z;
    for (int i = 0; i < 36; i++)
        p[i] = z;
    p[0] = tv;
    p[7] = yv;
    p[14] = tv;
    p[21] = bv;
    p[28] = bv;
    p[35] = bv;
}

static void tilt_quat(double ax, double ay, double az, double o[4])
{
    double n = op_max(sqrt(ax * ax + ay * ay + az * az), 1e-9);
    double ux = ax / n, uy = ay / n, uz = az / n;
    double w = 1.0 + uy;
    int flip = w < 1e-6;
    double z0 = 0.0 * w;
    double q[4];
    if (flip) {
        q[0] = z0;
        q[1] = z0 + 1.0;
        q[2] = z0;
        q[3] = z0;
    } else {
        q[0] = w;
        q[1] = -uz;
        q[2] = z0;
        q[3] = ux;
    }
    q_normalize(q, o);
}

static void m3_mul(const double a[9], const double b[9], double o[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            o[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
}

static void m3_mul_t(const double a[9], const double b[9], double o[9])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            o[i * 3 + j] = a[i * 3] * b[j * 3] + a[i * 3 + 1] * b[j * 3 + 1] + a[i * 3 + 2] * b[j * 3 + 2];
}

/* covariance brought forward to now (ekf._flush) */
static void flush(const EkfState *s, const double *c, double o[36])
{
    const double *p = s->p;
    const double *a = s->sa;
    double pbb[9] = {p[21], p[22], p[23], p[27], p[28], p[29], p[33], p[34], p[35]};
    double pab[9] = {p[3], p[4], p[5], p[9], p[10], p[11], p[15], p[16], p[17]};
    double tm[9], u[9], w[9];
    m3_mul(a, pbb, tm);
    m3_mul_t(a, pab, u);
    m3_mul_t(tm, a, w);
    double qa = s->qa;
    double qb = c[C_BIAS_WALK] * c[C_BIAS_WALK] * s->sdt;
    double a00 = p[0] + u[0] + u[0] + w[0] + qa;
    double a01 = p[1] + u[1] + u[3] + w[1];
    double a02 = p[2] + u[2] + u[6] + w[2];
    double a11 = p[7] + u[4] + u[4] + w[4] + qa;
    double a12 = p[8] + u[5] + u[7] + w[5];
    double a22 = p[14] + u[8] + u[8] + w[8] + qa;
    double b0[3] = {p[3] + tm[0], p[4] + tm[1], p[5] + tm[2]};
    double b1[3] = {p[9] + tm[3], p[10] + tm[4], p[11] + tm[5]};
    double b2[3] = {p[15] + tm[6], p[16] + tm[7], p[17] + tm[8]};
    double c00 = p[21] + qb, c01 = p[22], c02 = p[23], c11 = p[28] + qb, c12 = p[29], c22 = p[35] + qb;
    double r[36] = {
        a00,   a01,   a02,   b0[0], b0[1], b0[2],
        a01,   a11,   a12,   b1[0], b1[1], b1[2],
        a02,   a12,   a22,   b2[0], b2[1], b2[2],
        b0[0], b1[0], b2[0], c00,   c01,   c02,
        b0[1], b1[1], b2[1], c01,   c11,   c12,
        b0[2], b1[2], b2[2], c02,   c12,   c22,
    };
    memcpy(o, r, sizeof(r));
}

static void inv3(const double m[9], double o[9])
{
    double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], gg = m[6], h = m[7], i = m[8];
    double c00 = e * i - f * h;
    double c01 = c * h - b * i;
    double c02 = b * f - c * e;
    double c10 = f * gg - d * i;
    double c11 = a * i - c * gg;
    double c12 = c * d - a * f;
    double c20 = d * h - e * gg;
    double c21 = b * gg - a * h;
    double c22 = a * e - b * d;
    double det = a * c00 + b * c10 + c * c20;
    o[0] = c00 / det;
    o[1] = c01 / det;
    o[2] = c02 / det;
    o[3] = c10 / det;
    o[4] = c11 / det;
    o[5] = c12 / det;
    o[6] = c20 / det;
    o[7] = c21 / det;
    o[8] = c22 / det;
}

/* Kalman update with H selecting the 3 states at offset o (ekf._update3): pn, dx */
static void update3(const double p[36], int o, const double res[3], double var, double pn[36], double dx[6])
{
    int d = o * 6 + o;
    double sm[9] = {
        p[d] + var,      p[d + 1],        p[d + 2],
        p[d + 6],        p[d + 7] + var,  p[d + 8],
        p[d + 12],       p[d + 13],       p[d + 14] + var,
    };
    double s[9], k[6][3];
    inv3(sm, s);
    for (int i = 0; i < 6; i++) {
        double p0 = p[i * 6 + o], p1 = p[i * 6 + o + 1], p2 = p[i * 6 + o + 2];
        k[i][0] = p0 * s[0] + p1 * s[3] + p2 * s[6];
        k[i][1] = p0 * s[1] + p1 * s[4] + p2 * s[7];
        k[i][2] = p0 * s[2] + p1 * s[5] + p2 * s[8];
    }
    for (int i = 0; i < 6; i++)
        dx[i] = k[i][0] * res[0] + k[i][1] * res[1] + k[i][2] * res[2];
    int o0 = o * 6, o1 = (o + 1) * 6, o2 = (o + 2) * 6;
    double out[36];
    for (int i = 0; i < 6; i++)
        for (int j = i; j < 6; j++) {
            double v = p[i * 6 + j] - k[i][0] * p[o0 + j] - k[i][1] * p[o1 + j] - k[i][2] * p[o2 + j];
            out[i * 6 + j] = v;
            out[j * 6 + i] = v;
        }
    memcpy(pn, out, sizeof(out));
}

static void inject(const double q[4], const double b[3], const double dx[6], const double *c, double qn[4],
                   double bn[3])
{
    double e[4], m[4];
    q_from_rotvec_small(dx[0], dx[1], dx[2], e);
    q_mul(e, q, m);
    q_normalize(m, qn);
    double cl = c[C_BIAS_CLIP];
    double r0 = op_max(-cl, op_min(cl, b[0] + dx[3]));
    double r1 = op_max(-cl, op_min(cl, b[1] + dx[4]));
    double r2 = op_max(-cl, op_min(cl, b[2] + dx[5]));
    bn[0] = r0;
    bn[1] = r1;
    bn[2] = r2;
}

static void rot_small(const double v[3], const double dx[6], double o[3])
{
    double e[4], m[9];
    q_from_rotvec_small(dx[0], dx[1], dx[2], e);
    q_matrix(e, m);
    m_apply(m, v, o);
}

/* covariance propagation, then rest-bias and gravity updates (ekf._measure with due = True) */
static void measure(EkfState *s, const double *c)
{
    double dt = s->sdt;
    double z = 0.0 * dt;
    double p[36], q[4], b[3];
    flush(s, c, p);
    memcpy(q, s->q, sizeof(q));
    memcpy(b, s->b, sizeof(b));
    int rest = s->rest_t >= c[C_REST_MIN_T];
    s->st[S_REST] += rest;
    if (rest) {
        double var = c[C_REST_BIAS_SIGMA] * c[C_REST_BIAS_SIGMA] / op_max(dt * c[C_REST_RATE], 1.0);
        double res[3] = {s->glp[0] - b[0], s->glp[1] - b[1], s->glp[2] - b[2]};
        double pr[36], dx[6], qr[4], br[3], aw[3];
        update3(p, 3, res, var, pr, dx);
        inject(q, b, dx, c, qr, br);
        memcpy(p, pr, sizeof(p));
        memcpy(q, qr, sizeof(q));
        memcpy(b, br, sizeof(b));
        rot_small(s->awl, dx, aw);
        memcpy(s->awl, aw, sizeof(aw));
    }
    const double *awl = s->awl;
    double an = op_max(sqrt(awl[0] * awl[0] + awl[1] * awl[1] + awl[2] * awl[2]), 1e-6);
    double r1 = awl[0] / an;
    double r2 = awl[2] / an;
    double sig = s->rest_ft >= c[C_REST_FAST_T] ? c[C_ACC_NOISE_REST] : c[C_ACC_NOISE];
    sig = sig + c[C_ACC_DYN_GAIN] * (s->dlp / GRAVITY) + c[C_ACC_RATE_GAIN] * s->wlp +
          c[C_ACC_CLIP_GAIN] * s->clp;
    double var = sig * sig;
    double s11 = p[14] + var;
    double s22 = p[0] + var;
    double s12 = -p[12];
    double det = s11 * s22 - s12 * s12;
    double i11 = s22 / det;
    double i12 = -s12 / det;
    double i22 = s11 / det;
    double d2 = r1 * (i11 * r1 + i12 * r2) + r2 * (i12 * r1 + i22 * r2);
    if (d2 > c[C_INNOV_GATE] && s->rest_ft < c[C_REST_FAST_T]) { /* innovation covariance scaled onto the gate: partial correction */
        s->st[S_ACC_INNOV_SCALED] += 1;
        double f = c[C_INNOV_GATE] / d2;
        i11 = i11 * f;
        i12 = i12 * f;
        i22 = i22 * f;
    }
    int learn = s->dlp <= c[C_BIAS_DYN_MAX] && s->wlp <= c[C_BIAS_RATE_MAX];
    s->st[S_BIAS_FROZEN] += !learn;
    int n = learn ? 6 : 3; /* bias rows of the gain zero: no bias learning from this update */
    double k1[6] = {0.0}, k2[6] = {0.0}, dx[6] = {0.0}, pn[36], qn[4], bn[3], aw[3];
    for (int i = 0; i < n; i++) {
        double c1 = p[i * 6 + 2];
        double c2 = -p[i * 6];
        k1[i] = c1 * i11 + c2 * i12;
        k2[i] = c1 * i12 + c2 * i22;
        dx[i] = k1[i] * r1 + k2[i] * r2;
    }
    for (int i = 0; i < 6; i++)
        for (int j = i; j < 6; j++) {
            double v = p[i * 6 + j] - k1[i] * p[12 + j] + k2[i] * p[j];
            pn[i * 6 + j] = v;
            pn[j * 6 + i] = v;
        }
    inject(q, b, dx, c, qn, bn);
    memcpy(p, pn, sizeof(p));
    memcpy(q, qn, sizeof(q));
    memcpy(b, bn, sizeof(b));
    rot_small(awl, dx, aw);
    memcpy(s->awl, aw, sizeof(aw));
    memcpy(s->p, p, sizeof(p));
    memcpy(s->q, q, sizeof(q));
    q_matrix(s->q, s->r);
    memcpy(s->b, b, sizeof(b));
    for (int i = 0; i < 9; i++)
        s->sa[i] = z;
    s->qa = z;
    s->sdt = z;
    s->t_upd = s->t;
}

/* one rest detector's step (ekf._rest_test): the low-passes lg / la moved by alpha towards the sample
 * into og / oa, and whether the sample is still (within rest_gyro_th / rest_acc_th of them, the low-passed
 * rate within bias_clip, and ok: initialised, nothing clipped, no gap) */
static int rest_test(const double lg[3], const double la[3], const double *gyr, const double *acc, double alpha,
                     int ok, const double *c, double og[3], double oa[3])
{
    for (int i = 0; i < 3; i++) {
        og[i] = lg[i] + alpha * (gyr[i] - lg[i]);
        oa[i] = la[i] + alpha * (acc[i] - la[i]);
    }
    double dgx = gyr[0] - og[0], dgy = gyr[1] - og[1], dgz = gyr[2] - og[2];
    double dax = acc[0] - oa[0], day = acc[1] - oa[1], daz = acc[2] - oa[2];
    double bc = c[C_BIAS_CLIP];
    return ok && dgx * dgx + dgy * dgy + dgz * dgz < c[C_REST_GYRO_TH] * c[C_REST_GYRO_TH] &&
           dax * dax + day * day + daz * daz < c[C_REST_ACC_TH] * c[C_REST_ACC_TH] && fabs(og[0]) < bc &&
           fabs(og[1]) < bc && fabs(og[2]) < bc;
}

/* one sample (ekf._step) */
static void ekf_step(EkfState *s, const double *c, double t, const double gyr[3], const double acc[3])
{
    s->st[S_SAMPLES] += 1;
    double gx = gyr[0], gy = gyr[1], gz = gyr[2];
    double ax = acc[0], ay = acc[1], az = acc[2];
    if (!(isfinite(t) && isfinite(gx) && isfinite(gy) && isfinite(gz) && isfinite(ax) && isfinite(ay) &&
          isfinite(az))) {
        s->st[S_SKIPPED_NONFINITE] += 1;
        return;
    }
    int was_init = s->init;
    if (was_init) {
        if (!(t > s->t)) {
            s->st[S_SKIPPED_DT] += 1;
            return;
        }
    } else { /* ekf._init_state */
        double q0[4], r0[9], aw0[3];
        tilt_quat(ax, ay, az, q0);
        q_matrix(q0, r0);
        m_apply(r0, acc, aw0);
        memcpy(s->q, q0, sizeof(q0));
        memcpy(s->r, r0, sizeof(r0));
        init_p(c, 0.0 * t, s->p);
        memcpy(s->glp, gyr, 3 * sizeof(double));
        memcpy(s->alp, acc, 3 * sizeof(double));
        memcpy(s->gfl, gyr, 3 * sizeof(double));
        memcpy(s->afl, acc, 3 * sizeof(double));
        memcpy(s->awl, aw0, sizeof(aw0));
        s->t_upd = t;
        s->t = t;
    }
    double dt = t - s->t;
    double gl = 0.98 * c[C_GYRO_RANGE];
    double al = 0.98 * c[C_ACC_RANGE];
    int gsat = fabs(gx) >= gl || fabs(gy) >= gl || fabs(gz) >= gl;
    int asat = fabs(ax) >= al || fabs(ay) >= al || fabs(az) >= al;
    int gap = dt > c[C_MAX_DT];
    s->st[S_GYRO_SATURATED] += gsat;
    s->st[S_ACC_SATURATED] += asat;
    s->st[S_GAPS] += gap;
    double dti = gap ? 0.0 : dt;
    /* propagation of the nominal state; Phi and Q accumulated for the next covariance update */
    const double *b = s->b;
    double wx = gx - b[0], wy = gy - b[1], wz = gz - b[2];
    const double *r = s->r;
    double e[4], m[4], q[4];
    q_from_rotvec_small(wx * dti, wy * dti, wz * dti, e);
    q_mul(s->q, e, m);
    q_normalize(m, q);
    for (int i = 0; i < 9; i++)
        s->sa[i] = s->sa[i] - r[i] * dti;
    double wn2 = wx * wx + wy * wy + wz * wz;
    double gn = c[C_GYRO_NOISE], gsn = c[C_GYRO_SCALE_NOISE];
    double qa = gn * gn * dti + (gsn * gsn) * wn2 * dti * dti;
    if (gap)
        qa = qa + (c[C_GAP_RATE_SIGMA] * c[C_GAP_RATE_SIGMA]) * dt * dt;
    if (gsat)
        qa = qa + (0.1 * c[C_GYRO_RANGE] * dti) * (0.1 * c[C_GYRO_RANGE] * dti);
    s->qa = s->qa + qa;
    s->sdt = s->sdt + dt;
    /* rest detectors (sensor-frame low-passes): the bias measurement's over rest_tau, the fast one over
     * rest_fast_tau */
    int ok = was_init && !(gsat || asat || gap);
    double glp[3], alp[3], gfl[3], afl[3];
    int still = rest_test(s->glp, s->alp, gyr, acc, dt / (c[C_REST_TAU] + dt), ok, c, glp, alp);
    s->rest_t = still ? s->rest_t + dt : 0.0;
    still = rest_test(s->gfl, s->afl, gyr, acc, dt / (c[C_REST_FAST_TAU] + dt), ok, c, gfl, afl);
    s->rest_ft = still ? s->rest_ft + dt : 0.0;
    /* motion measures for the noise adaptation and the bias gating (low-passed over dyn_tau) */
    double an = sqrt(ax * ax + ay * ay + az * az);
    double dyn = asat ? c[C_ACC_RANGE] : fabs(an - GRAVITY);
    double gamma = dt / (c[C_DYN_TAU] + dt);
    s->dlp = s->dlp + gamma * (dyn - s->dlp);
    s->wlp = s->wlp + gamma * (sqrt(wn2) - s->wlp);
    /* world-frame low-passed specific force: every sample, a clipped one at its measured value unless
     * acc_clip_in is 0 (ekf._step); clipped ones are also remembered in clp */
    double tau = s->rest_ft >= c[C_REST_FAST_T] ? c[C_ACC_TAU_REST] : c[C_ACC_TAU];
    double beta = dt / (tau + dt);
    s->clp = s->clp + beta * ((asat ? 1.0 : 0.0) - s->clp);
    if (asat)
        s->t_clip = t;
    int held = !asat && t - s->t_clip < c[C_CLIP_HOLD];
    s->st[S_ACC_HELD] += held;
    double rn[9];
    q_matrix(q, rn);
    if (!held && (!asat || c[C_ACC_CLIP_IN] != 0.0)) {
        double aw[3];
        m_apply(rn, acc, aw);
        s->awl[0] = s->awl[0] + beta * (aw[0] - s->awl[0]);
        s->awl[1] = s->awl[1] + beta * (aw[1] - s->awl[1]);
        s->awl[2] = s->awl[2] + beta * (aw[2] - s->awl[2]);
    }
    memcpy(s->q, q, sizeof(q));
    memcpy(s->r, rn, sizeof(rn));
    memcpy(s->glp, glp, sizeof(glp));
    memcpy(s->alp, alp, sizeof(alp));
    memcpy(s->gfl, gfl, sizeof(gfl));
    memcpy(s->afl, afl, sizeof(afl));
    s->t = t;
    s->init = 1;
    if (was_init && t - s->t_upd >= c[C_UPDATE_INTERVAL])
        measure(s, c);
}

/* absolute orientation measurement (ekf._ori_update, scalar mode); in place */
static void ekf_ori_update(EkfState *s, const double *c, const double qm_in[4], double sigma)
{
    int ok = isfinite(qm_in[0]) && isfinite(qm_in[1]) && isfinite(qm_in[2]) && isfinite(qm_in[3]) &&
             isfinite(sigma) && sigma > 0.0;
    double nq = ok ? qm_in[0] * qm_in[0] + qm_in[1] * qm_in[1] + qm_in[2] * qm_in[2] + qm_in[3] * qm_in[3]
                   : 0.0;
    ok = ok && nq > 1e-12 && s->init;
    if (!ok) {
        s->st[S_ORI_REJECTED] += 1;
        return;
    }
    double qm[4], p[36], cq[4], e[4];
    q_normalize(qm_in, qm);
    flush(s, c, p);
    cq[0] = s->q[0];
    cq[1] = -s->q[1];
    cq[2] = -s->q[2];
    cq[3] = -s->q[3];
    q_mul(qm, cq, e);
    double sgn = e[0] < 0.0 ? -1.0 : 1.0;
    double ew = e[0] * sgn;
    double res[3] = {2.0 * e[1] * sgn, 2.0 * e[2] * sgn, 2.0 * e[3] * sgn};
    int reset = ew < c[C_COS_HALF_RESET];
    double var = sigma * sigma;
    double pu[36], dx[6], q_u[4], b_u[3], awl_u[3];
    update3(p, 0, res, var, pu, dx);
    inject(s->q, s->b, dx, c, q_u, b_u);
    rot_small(s->awl, dx, awl_u);
    if (reset) { /* attitude := measurement, attitude covariance := var I, cross terms cleared */
        double z = 0.0 * var;
        double rm[9], v[3];
        memcpy(pu, p, sizeof(pu));
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 6; j++) {
                pu[i * 6 + j] = z;
                pu[j * 6 + i] = z;
            }
            pu[i * 6 + i] = var;
        }
        q_matrix(s->q, rm);
        m_apply_t(rm, s->awl, v);
        q_matrix(qm, rm);
        m_apply(rm, v, awl_u);
        memcpy(q_u, qm, sizeof(q_u));
        memcpy(b_u, s->b, sizeof(b_u));
    }
    double z = 0.0 * var;
    memcpy(s->q, q_u, sizeof(q_u));
    q_matrix(s->q, s->r);
    memcpy(s->b, b_u, sizeof(b_u));
    memcpy(s->p, pu, sizeof(pu));
    memcpy(s->awl, awl_u, sizeof(awl_u));
    for (int i = 0; i < 9; i++)
        s->sa[i] = z;
    s->qa = z;
    s->sdt = z;
    s->t_upd = s->t;
    s->st[S_ORI_UPDATES] += 1;
    s->st[S_ORI_RESETS] += reset;
}

static int Ekf_init(EkfObject *self, PyObject *args, PyObject *kwds)
{
    if (init_config(args, kwds, self->c, C_NCFG, "Ekf", "Ekf config") < 0)
        return -1;
    ekf_reset_state(&self->s);
    return 0;
}

static PyObject *Ekf_step(EkfObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double t, gyr[3], acc[3];
    if (nargs_is(nargs, 3, "Ekf.step") < 0 || float_arg(args[0], &t) < 0 ||
        vec_arg(args[1], gyr, 3, "Ekf.step gyro") < 0 || vec_arg(args[2], acc, 3, "Ekf.step acc") < 0)
        return NULL;
    ekf_step(&self->s, self->c, t, gyr, acc);
    return tuple_of(self->s.q, 4);
}

static PyObject *Ekf_ori_update(EkfObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double qm[4], sigma;
    if (nargs_is(nargs, 2, "Ekf.ori_update") < 0 || vec_arg(args[0], qm, 4, "Ekf.ori_update q") < 0 ||
        float_arg(args[1], &sigma) < 0)
        return NULL;
    ekf_ori_update(&self->s, self->c, qm, sigma);
    Py_RETURN_NONE;
}

/* state as (floats, init, stats): q4 b3 p36 sa9 qa sdt glp3 alp3 awl3 r9 dlp t t_upd wlp clp rest_t t_clip
 * gfl3 afl3 rest_ft */
#define EKF_NFLOAT (4 + 3 + 36 + 9 + 2 + 3 + 3 + 3 + 9 + 7 + 7)

static void ekf_pack(const EkfState *s, double *f)
{
    double *o = f;
    memcpy(o, s->q, sizeof(s->q)), o += 4;
    memcpy(o, s->b, sizeof(s->b)), o += 3;
    memcpy(o, s->p, sizeof(s->p)), o += 36;
    memcpy(o, s->sa, sizeof(s->sa)), o += 9;
    *o++ = s->qa;
    *o++ = s->sdt;
    memcpy(o, s->glp, sizeof(s->glp)), o += 3;
    memcpy(o, s->alp, sizeof(s->alp)), o += 3;
    memcpy(o, s->awl, sizeof(s->awl)), o += 3;
    memcpy(o, s->r, sizeof(s->r)), o += 9;
    *o++ = s->dlp;
    *o++ = s->t;
    *o++ = s->t_upd;
    *o++ = s->wlp;
    *o++ = s->clp;
    *o++ = s->rest_t;
    *o++ = s->t_clip;
    memcpy(o, s->gfl, sizeof(s->gfl)), o += 3;
    memcpy(o, s->afl, sizeof(s->afl)), o += 3;
    *o++ = s->rest_ft;
}

static void ekf_unpack(EkfState *s, const double *f)
{
    const double *o = f;
    memcpy(s->q, o, sizeof(s->q)), o += 4;
    memcpy(s->b, o, sizeof(s->b)), o += 3;
    memcpy(s->p, o, sizeof(s->p)), o += 36;
    memcpy(s->sa, o, sizeof(s->sa)), o += 9;
    s->qa = *o++;
    s->sdt = *o++;
    memcpy(s->glp, o, sizeof(s->glp)), o += 3;
    memcpy(s->alp, o, sizeof(s->alp)), o += 3;
    memcpy(s->awl, o, sizeof(s->awl)), o += 3;
    memcpy(s->r, o, sizeof(s->r)), o += 9;
    s->dlp = *o++;
    s->t = *o++;
    s->t_upd = *o++;
    s->wlp = *o++;
    s->clp = *o++;
    s->rest_t = *o++;
    s->t_clip = *o++;
    memcpy(s->gfl, o, sizeof(s->gfl)), o += 3;
    memcpy(s->afl, o, sizeof(s->afl)), o += 3;
    s->rest_ft = *o++;
}

static PyObject *Ekf_export(EkfObject *self, PyObject *Py_UNUSED(ignored))
{
    double f[EKF_NFLOAT];
    ekf_pack(&self->s, f);
    PyObject *floats = tuple_of(f, EKF_NFLOAT);
    PyObject *stats = PyTuple_New(S_NSTATS);
    if (floats == NULL || stats == NULL) {
        Py_XDECREF(floats);
        Py_XDECREF(stats);
        return NULL;
    }
    for (int i = 0; i < S_NSTATS; i++) {
        PyObject *v = PyLong_FromLongLong(self->s.st[i]);
        if (v == NULL) {
            Py_DECREF(floats);
            Py_DECREF(stats);
            return NULL;
        }
        PyTuple_SET_ITEM(stats, i, v);
    }
    return Py_BuildValue("(NON)", floats, self->s.init ? Py_True : Py_False, stats);
}

static PyObject *Ekf_load(EkfObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 3) {
        PyErr_SetString(PyExc_TypeError, "Ekf.load(floats, init, stats)");
        return NULL;
    }
    EkfState s;
    double f[EKF_NFLOAT];
    if (seq_doubles(args[0], f, EKF_NFLOAT, "Ekf.load floats") < 0)
        return NULL;
    ekf_unpack(&s, f);
    int init = PyObject_IsTrue(args[1]);
    if (init < 0)
        return NULL;
    s.init = init;
    PyObject *st = PySequence_Fast(args[2], "Ekf.load stats");
    if (st == NULL)
        return NULL;
    if (PySequence_Fast_GET_SIZE(st) != S_NSTATS) {
        Py_DECREF(st);
        PyErr_Format(PyExc_ValueError, "Ekf.load: expected %d stats", S_NSTATS);
        return NULL;
    }
    for (int i = 0; i < S_NSTATS; i++) {
        long long v = PyLong_AsLongLong(PySequence_Fast_GET_ITEM(st, i));
        if (v == -1 && PyErr_Occurred()) {
            Py_DECREF(st);
            return NULL;
        }
        s.st[i] = v;
    }
    Py_DECREF(st);
    self->s = s;
    Py_RETURN_NONE;
}

static PyObject *Ekf_get_q(EkfObject *self, void *Py_UNUSED(closure)) { return tuple_of(self->s.q, 4); }

static PyObject *Ekf_get_b(EkfObject *self, void *Py_UNUSED(closure)) { return tuple_of(self->s.b, 3); }

static PyObject *Ekf_get_init(EkfObject *self, void *Py_UNUSED(closure))
{
    return PyBool_FromLong(self->s.init);
}

static PyMethodDef Ekf_methods[] = {
    {"step", (PyCFunction)(void (*)(void))Ekf_step, METH_FASTCALL,
     "step(t, gyro, acc) -> q: one sample (s, rad/s 3-tuple, m/s^2 3-tuple); ekf._step"},
    {"ori_update", (PyCFunction)(void (*)(void))Ekf_ori_update, METH_FASTCALL,
     "ori_update(q, sigma): absolute orientation update (sensor->world, rad) in place; ekf._ori_update"},
    {"export", (PyCFunction)Ekf_export, METH_NOARGS, "export() -> (floats, init, stats)"},
    {"load", (PyCFunction)(void (*)(void))Ekf_load, METH_FASTCALL,
     "load(floats, init, stats)"},
    {NULL, NULL, 0, NULL},
};

static PyGetSetDef Ekf_getset[] = {
    {"q", (getter)Ekf_get_q, NULL, "nominal quaternion (w, x, y, z), sensor -> world", NULL},
    {"b", (getter)Ekf_get_b, NULL, "gyro bias estimate (rad/s, sensor frame)", NULL},
    {"initialized", (getter)Ekf_get_init, NULL, "True once the first valid sample has initialised the filter",
     NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyTypeObject EkfType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "hoov_edge.fusion._ckernels.Ekf",
    .tp_basicsize = sizeof(EkfObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Orientation EKF state and step (compiled form of hoov_edge.fusion.ekf, one stream)",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Ekf_init,
    .tp_methods = Ekf_methods,
    .tp_getset = Ekf_getset,
};

/* ================================================================================== the pinch */
/* configuration: mode (0 gated, 1 reference, 2 transient), leak_k = PAPER_RATE * log(D) / 16,
 * hp_tau = 1 / (2 pi f_c), adapt_tau, threshold, gated_threshold, adapt_gain, refractory,
 * first_dt = 1 / PAPER_RATE; transient mode: tr_tau_h = 1 / (2 pi tr_cutoff), tr_tau_b (the band's
 * corner, same form), tr_tau (envelope, s), band_gain, tr_threshold, tr_adapt_gain, stages, paper_rate */
enum { P_MODE, P_LEAK_K, P_HP_TAU, P_ADAPT_TAU, P_THRESHOLD, P_GATED_THRESHOLD, P_ADAPT_GAIN,
       P_REFRACTORY, P_FIRST_DT, P_TR_TAU_H, P_TR_TAU_B, P_TR_TAU, P_TR_BAND_GAIN, P_TR_THRESHOLD,
       P_TR_ADAPT_GAIN, P_TR_STAGES, P_PAPER_RATE, P_NCFG };
enum { PINCH_GATED = 0, PINCH_REFERENCE = 1, PINCH_TRANSIENT = 2, PINCH_MAX_STAGES = 6 };

typedef struct {
    PyObject_HEAD
    double c[P_NCFG];
    double sc, clp, m_prev, x_prev, lp_hp, t, t_event;
    double e_hf, e_band;                /* transient mode: the two envelopes (m/s^2) */
    double hf[3 * PINCH_MAX_STAGES];    /* low-pass state of high-pass stage k, axis i at [3 k + i] (m/s^2) */
    double band[6];                     /* the motion band's two stages, same layout (m/s^2) */
    int armed, init, mode, stages;
    int inhibit;          /* the wristband's actuator is on (HAPTIC_ACTIVE): no event fires */
    long long events;     /* events fired since construction (PinchDetector.events) */
    long long suppressed; /* events held back by inhibit (PinchDetector.suppressed) */
} PinchObject;

/* (1/D) ** (PAPER_RATE dt) by the Taylor series of exp(-x/16) squared four times (pinch._leak) */
static double pinch_leak(double k, double dt)
{
    double x = k * dt;
    double e = 1.0 - x * (1.0 - x / 2.0 * (1.0 - x / 3.0 * (1.0 - x / 4.0 * (1.0 - x / 5.0 *
                         (1.0 - x / 6.0 * (1.0 - x / 7.0 * (1.0 - x / 8.0)))))));
    for (int i = 0; i < 4; i++)
        e = e * e;
    return e;
}

static void pinch_reset(PinchObject *p)
{
    p->sc = 0.0;
    p->clp = 0.0;
    p->m_prev = 0.0;
    p->x_prev = 0.0;
    p->lp_hp = GRAVITY;
    p->t = 0.0;
    p->t_event = -1e9;
    p->e_hf = 0.0;
    p->e_band = 0.0;
    memset(p->hf, 0, sizeof p->hf);
    memset(p->band, 0, sizeof p->band);
    p->armed = 1;
    p->init = 0;
}

static int Pinch_init(PinchObject *self, PyObject *args, PyObject *kwds)
{
    if (init_config(args, kwds, self->c, P_NCFG, "Pinch", "Pinch config") < 0)
        return -1;
    double md = self->c[P_MODE], ns = self->c[P_TR_STAGES];
    if (!(md == 0.0 || md == 1.0 || md == 2.0) || !(ns >= 1.0 && ns <= PINCH_MAX_STAGES && ns == (int)ns)) {
        PyErr_SetString(PyExc_ValueError, "Pinch config: bad mode or stage count");
        return -1;
    }
    self->mode = (int)md;
    self->stages = (int)ns;
    pinch_reset(self);
    self->events = 0;
    self->suppressed = 0;
    self->inhibit = 0;
    return 0;
}

/* every mode's end of a sample (pinch._fire): the score ``sc`` against the threshold ``th``, the
 * refractory period, the re-arming (an event needs a rise above ``th``) and the inhibit; stores the score,
 * its low-pass ``clp`` and ``t``. Returns the event flag, *score the score */
static int pinch_fire(PinchObject *s, double t, double sc, double clp, double th, double *score)
{
    int above = sc > th;
    int cand = above && s->armed && t - s->t_event >= s->c[P_REFRACTORY];
    int ev = cand && !s->inhibit;
    if (cand && s->inhibit)
        s->suppressed += 1;
    s->sc = sc;
    s->clp = clp;
    s->t = t;
    s->init = 1;
    if (ev) {
        s->t_event = t;
        s->events += 1;
    }
    s->armed = !above;
    *score = sc;
    return ev;
}

/* one accelerometer sample of the transient mode (pinch._transient_scalar); m = |a|. Returns the event
 * flag, *score the score */
static int pinch_transient(PinchObject *s, double t, const double *a, double m, double *score)
{
    const double *c = s->c;
    if (!(isfinite(t) && isfinite(m)) || (s->init && !(t > s->t))) {
        *score = s->sc;
        return 0;
    }
    double dt, a_lp, e_hf, e_band;
    if (s->init) {
        dt = t - s->t;
        if (!(dt <= 0.1))
            dt = 0.1;
        double a_h = dt / (c[P_TR_TAU_H] + dt), a_b = dt / (c[P_TR_TAU_B] + dt);
        double b_env = dt / (c[P_TR_TAU] + dt);
        a_lp = dt / (c[P_ADAPT_TAU] + dt);
        double w = c[P_PAPER_RATE] * dt;
        double yh[3], yb[3];
        for (int i = 0; i < 3; i++) {
            double x = a[i];
            for (int k = 0; k < s->stages; k++) {
                double *h = s->hf + 3 * k + i;
                *h = *h + a_h * (x - *h);
                x = x - *h;
            }
            yh[i] = x;
            x = a[i];
            for (int k = 0; k < 2; k++) {
                double *b = s->band + 3 * k + i;
                *b = *b + a_b * (x - *b);
                x = x - *b;
            }
            yb[i] = x - yh[i];
        }
        double nh = sqrt(yh[0] * yh[0] + yh[1] * yh[1] + yh[2] * yh[2]);
        double nb = sqrt(yb[0] * yb[0] + yb[1] * yb[1] + yb[2] * yb[2]);
        e_hf = s->e_hf * (1.0 - b_env) + w * nh;
        e_band = s->e_band * (1.0 - b_env) + w * nb;
    } else {
        dt = c[P_FIRST_DT];
        a_lp = dt / (c[P_ADAPT_TAU] + dt);
        for (int i = 0; i < 3; i++) {
            s->hf[i] = a[i];
            s->band[i] = a[i];
        }
        e_hf = e_band = 0.0;
    }
    double sc = e_hf - c[P_TR_BAND_GAIN] * e_band;
    double prev = s->sc > 0.0 ? s->sc : 0.0;
    double clp = s->inhibit ? s->clp : s->clp + a_lp * (prev - s->clp); /* a knock is no motion */
    s->e_hf = e_hf;
    s->e_band = e_band;
    s->m_prev = m;
    return pinch_fire(s, t, sc, clp, c[P_TR_THRESHOLD] + c[P_TR_ADAPT_GAIN] * clp, score);
}

/* one sample of |a| (pinch._pinch_scalar; reference and gated modes): returns the event flag, *score the
 * score */
static int pinch_step(PinchObject *s, double t, double m, double *score)
{
    const double *c = s->c;
    int ref = s->mode == PINCH_REFERENCE;
    if (!(isfinite(t) && isfinite(m)) || (s->init && !(t > s->t))) {
        *score = s->sc;
        return 0;
    }
    double dt, leak, a_lp, lp_hp, x, d;
    if (s->init) {
        dt = t - s->t;
        if (!(dt <= 0.1))
            dt = 0.1;
        leak = pinch_leak(c[P_LEAK_K], dt);
        double a_hp = dt / (c[P_HP_TAU] + dt);
        a_lp = dt / (c[P_ADAPT_TAU] + dt);
        lp_hp = s->lp_hp + a_hp * (m - s->lp_hp);
        x = ref ? m : m - lp_hp;
        d = fabs(x - s->x_prev);
    } else {
        dt = c[P_FIRST_DT];
        leak = pinch_leak(c[P_LEAK_K], dt);
        a_lp = dt / (c[P_ADAPT_TAU] + dt);
        lp_hp = m;
        x = ref ? m : m - lp_hp;
        d = 0.0;
    }
    double sc = s->sc * leak + d;
    double clp = s->inhibit ? s->clp : s->clp + a_lp * (s->sc - s->clp); /* a knock is no motion */
    s->m_prev = m;
    s->x_prev = x;
    s->lp_hp = lp_hp;
    double th = ref ? c[P_THRESHOLD] : c[P_GATED_THRESHOLD] + c[P_ADAPT_GAIN] * clp;
    return pinch_fire(s, t, sc, clp, th, score);
}

/* one accelerometer sample (m/s^2) in any mode */
static int pinch_acc(PinchObject *s, double t, const double *a, double *score)
{
    double m = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (s->mode == PINCH_TRANSIENT)
        return pinch_transient(s, t, a, m, score);
    return pinch_step(s, t, m, score);
}

static PyObject *Pinch_push_acc(PinchObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double t, a[3];
    if (nargs_is(nargs, 2, "Pinch.push_acc") < 0 || float_arg(args[0], &t) < 0 ||
        vec_arg(args[1], a, 3, "Pinch.push_acc acc") < 0)
        return NULL;
    double sc;
    int ev = pinch_acc(self, t, a, &sc);
    return Py_BuildValue("(dO)", sc, ev ? Py_True : Py_False);
}

static PyObject *Pinch_push_norm(PinchObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double v[2];
    if (self->mode == PINCH_TRANSIENT) {
        PyErr_SetString(PyExc_ValueError, "the transient pinch mode takes the accelerometer vector: use push_acc");
        return NULL;
    }
    if (parse_doubles(args, nargs, v, "Pinch.push_norm", 2) < 0)
        return NULL;
    double sc;
    int ev = pinch_step(self, v[0], v[1], &sc);
    return Py_BuildValue("(dO)", sc, ev ? Py_True : Py_False);
}

/* state: (c, clp, m_prev, x_prev, lp_hp, t, t_event, armed, init, e_hf, e_band, hf, band) as
 * pinch.PinchState's slots (pinch._NATIVE_FIELDS) */
static PyObject *Pinch_export(PinchObject *self, PyObject *Py_UNUSED(ignored))
{
    PyObject *hf = tuple_of(self->hf, 3 * PINCH_MAX_STAGES);
    PyObject *band = hf ? tuple_of(self->band, 6) : NULL;
    if (band == NULL) {
        Py_XDECREF(hf);
        return NULL;
    }
    return Py_BuildValue("(dddddddOOddNN)", self->sc, self->clp, self->m_prev, self->x_prev, self->lp_hp,
                         self->t, self->t_event, self->armed ? Py_True : Py_False,
                         self->init ? Py_True : Py_False, self->e_hf, self->e_band, hf, band);
}

static PyObject *Pinch_load(PinchObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double v[7], e[2], hf[3 * PINCH_MAX_STAGES], band[6];
    if (nargs != 13) {
        PyErr_SetString(PyExc_TypeError, "Pinch.load takes 13 arguments");
        return NULL;
    }
    if (parse_doubles(args, 7, v, "Pinch.load", 7) < 0 || parse_doubles(args + 9, 2, e, "Pinch.load", 2) < 0 ||
        vec_arg(args[11], hf, 3 * PINCH_MAX_STAGES, "Pinch.load hf") < 0 ||
        vec_arg(args[12], band, 6, "Pinch.load band") < 0)
        return NULL;
    int armed = PyObject_IsTrue(args[7]), init = PyObject_IsTrue(args[8]);
    if (armed < 0 || init < 0)
        return NULL;
    self->sc = v[0];
    self->clp = v[1];
    self->m_prev = v[2];
    self->x_prev = v[3];
    self->lp_hp = v[4];
    self->t = v[5];
    self->t_event = v[6];
    self->armed = armed;
    self->init = init;
    self->e_hf = e[0];
    self->e_band = e[1];
    memcpy(self->hf, hf, sizeof hf);
    memcpy(self->band, band, sizeof band);
    Py_RETURN_NONE;
}

static PyMethodDef Pinch_methods[] = {
    {"push_acc", (PyCFunction)(void (*)(void))Pinch_push_acc, METH_FASTCALL,
     "push_acc(t, acc) -> (score, event): one accelerometer sample (s, m/s^2 3-tuple)"},
    {"push_norm", (PyCFunction)(void (*)(void))Pinch_push_norm, METH_FASTCALL,
     "push_norm(t, m) -> (score, event): one sample of |a| (m/s^2)"},
    {"export", (PyCFunction)Pinch_export, METH_NOARGS, "export() -> PinchState slots as a tuple"},
    {"load", (PyCFunction)(void (*)(void))Pinch_load, METH_FASTCALL, "load(*PinchState slots)"},
    {NULL, NULL, 0, NULL},
};

/* the event counters (events, suppressed): the closure is the field's offset in PinchObject */
static PyObject *Pinch_get_count(PinchObject *self, void *closure)
{
    return PyLong_FromLongLong(*(long long *)((char *)self + (size_t)closure));
}

static int Pinch_set_count(PinchObject *self, PyObject *v, void *closure)
{
    if (v == NULL) {
        PyErr_SetString(PyExc_AttributeError, "a pinch counter cannot be deleted");
        return -1;
    }
    long long n = PyLong_AsLongLong(v);
    if (n == -1 && PyErr_Occurred())
        return -1;
    *(long long *)((char *)self + (size_t)closure) = n;
    return 0;
}

static PyObject *Pinch_get_inhibit(PinchObject *self, void *Py_UNUSED(closure))
{
    return PyBool_FromLong(self->inhibit);
}

static int Pinch_set_inhibit(PinchObject *self, PyObject *v, void *Py_UNUSED(closure))
{
    if (v == NULL) {
        PyErr_SetString(PyExc_AttributeError, "inhibit cannot be deleted");
        return -1;
    }
    int on = PyObject_IsTrue(v);
    if (on < 0)
        return -1;
    self->inhibit = on;
    return 0;
}

static PyGetSetDef Pinch_getset[] = {
    {"events", (getter)Pinch_get_count, (setter)Pinch_set_count, "events fired",
     (void *)offsetof(PinchObject, events)},
    {"suppressed", (getter)Pinch_get_count, (setter)Pinch_set_count, "events held back by inhibit",
     (void *)offsetof(PinchObject, suppressed)},
    {"inhibit", (getter)Pinch_get_inhibit, (setter)Pinch_set_inhibit, "no event fires while set", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyTypeObject PinchType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "hoov_edge.fusion._ckernels.Pinch",
    .tp_basicsize = sizeof(PinchObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Pinch score state and step (compiled form of hoov_edge.fusion.pinch, one stream)",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Pinch_init,
    .tp_methods = Pinch_methods,
    .tp_getset = Pinch_getset,
};

/* ============================================================================= the X row */
static void yaw_t(const double fr[4], double v0, double v1, double v2, double *o)
{
    double c = fr[0], sn = fr[1];
    o[0] = c * v0 - sn * v2;
    o[1] = v1;
    o[2] = sn * v0 + c * v2;
}

static void local_rot6(const double fr[4], const double q_in[4], double *o)
{
    double q[4];
    q_normalize(q_in, q);
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double aw = fr[2], ay = -fr[3];
    double lw = aw * w - ay * y;
    double lx = aw * x + ay * z;
    double ly = aw * y + ay * w;
    double lz = aw * z - ay * x;
    double xx = lx * lx, yy = ly * ly, zz = lz * lz;
    double xy = lx * ly, xz = lx * lz, yz = ly * lz;
    double wx = lw * lx, wy = lw * ly, wz = lw * lz;
    o[0] = 1.0 - 2.0 * (yy + zz);
    o[1] = 2.0 * (xy + wz);
    o[2] = 2.0 * (xz - wy);
    o[3] = 2.0 * (xy - wz);
    o[4] = 1.0 - 2.0 * (xx + zz);
    o[5] = 2.0 * (yz + wx);
}

/* x_row(origin, fr, acc, gyro, head_pos, head_quat, imu_quat, wrist_quat) -> the 21 X components
 * (features.x_row_lanes; non-finite acc / gyro components read as 0, as StreamingFusion._x does) */
static PyObject *x_row(PyObject *Py_UNUSED(mod), PyObject *const *args, Py_ssize_t nargs)
{
    static const Py_ssize_t len[8] = {3, 4, 3, 3, 3, 4, 4, 4};
    double v[28];
    if (nargs_is(nargs, 8, "x_row") < 0)
        return NULL;
    for (Py_ssize_t i = 0, o = 0; i < 8; o += len[i], i++)
        if (vec_arg(args[i], v + o, len[i], "x_row") < 0)
            return NULL;
    for (int i = 7; i < 13; i++)
        if (!isfinite(v[i]))
            v[i] = 0.0;
    const double *origin = v, *fr = v + 3, *acc = v + 7, *gyro = v + 10, *hp = v + 13, *hq = v + 16,
                 *iq = v + 20, *wq = v + 24;
    double qn[4], ri[9], aw[3], ww[3], o[21];
    q_normalize(iq, qn);
    q_matrix(qn, ri);
    m_apply(ri, acc, aw);
    m_apply(ri, gyro, ww);
    yaw_t(fr, aw[0], aw[1] - GRAVITY, aw[2], o);
    yaw_t(fr, ww[0], ww[1], ww[2], o + 3);
    yaw_t(fr, hp[0] - origin[0], hp[1] - origin[1], hp[2] - origin[2], o + 6);
    local_rot6(fr, hq, o + 9);
    local_rot6(fr, wq, o + 15);
    return tuple_of(o, 21);
}

/* ==================================================================== the head-pose spline */
#define KERNEL_ABI 9 /* hoov_edge.fusion.native.KERNEL_ABI */
#define HEAD_MAX 256 /* frames; ResampleConfig.buffer must not exceed it (checked at construction) */
enum { H_OK = 0, H_EXTRAPOLATED = 1, H_HELD = 2, H_NONE = 3 };

typedef struct {
    PyObject_HEAD
    double max_gap, max_extrapolation; /* s */
    int buffer;
    int n;
    double t[HEAD_MAX], p[HEAD_MAX][3], q[HEAD_MAX][4];
    int seg_valid, seg_has_m, seg_has_2;
    double seg_tk, seg_h, seg_c[7][4];
} HeadObject;

static int Head_init(HeadObject *self, PyObject *args, PyObject *kwds)
{
    int buffer;
    if (no_kwds(kwds, "HeadSpline") < 0)
        return -1;
    if (!PyArg_ParseTuple(args, "ddi:HeadSpline", &self->max_gap, &self->max_extrapolation, &buffer))
        return -1;
    if (buffer < 1 || buffer > HEAD_MAX) {
        PyErr_Format(PyExc_ValueError, "HeadSpline: buffer must be 1..%d frames, got %d", HEAD_MAX, buffer);
        return -1;
    }
    self->buffer = buffer;
    self->n = 0;
    self->seg_valid = 0;
    return 0;
}

/* push(t, pos, quat): a frame the Python resampler has accepted (quaternion normalised) */
static PyObject *Head_push(HeadObject *self, PyObject *const *args, Py_ssize_t nargs)
{
    double v[8];
    if (nargs_is(nargs, 3, "HeadSpline.push") < 0 || float_arg(args[0], v) < 0 ||
        vec_arg(args[1], v + 1, 3, "HeadSpline.push pos") < 0 ||
        vec_arg(args[2], v + 4, 4, "HeadSpline.push quat") < 0)
        return NULL;
    if (self->n == self->buffer) {
        memmove(self->t, self->t + 1, (size_t)(self->n - 1) * sizeof(self->t[0]));
        memmove(self->p, self->p + 1, (size_t)(self->n - 1) * sizeof(self->p[0]));
        memmove(self->q, self->q + 1, (size_t)(self->n - 1) * sizeof(self->q[0]));
        self->n--;
    }
    int k = self->n++;
    self->t[k] = v[0];
    memcpy(self->p[k], v + 1, 3 * sizeof(double));
    memcpy(self->q[k], v + 4, 4 * sizeof(double));
    Py_RETURN_NONE;
}

static void align(const double ref[4], const double q[4], double o[4])
{
    double d = ref[0] * q[0] + ref[1] * q[1] + ref[2] * q[2] + ref[3] * q[3];
    double sgn = d < 0.0 ? -1.0 : 1.0;
    o[0] = q[0] * sgn;
    o[1] = q[1] * sgn;
    o[2] = q[2] * sgn;
    o[3] = q[3] * sgn;
}

static PyObject *pose_result(const double p[3], const double q[4], int flag)
{
    PyObject *pt = tuple_of(p, 3), *qt = tuple_of(q, 4);
    if (pt == NULL || qt == NULL) {
        Py_XDECREF(pt);
        Py_XDECREF(qt);
        return NULL;
    }
    return Py_BuildValue("(NNi)", pt, qt, flag);
}

/* resample.CausalHeadResampler.query at ``tau`` into p, q; returns the flag */
static int head_query(HeadObject *self, double tau, double po[3], double qo[4])
{
    int n = self->n;
    if (n == 0) {
        po[0] = po[1] = po[2] = 0.0;
        qo[0] = 1.0, qo[1] = qo[2] = qo[3] = 0.0;
        return H_NONE;
    }
    /* bisect_right(t, tau) - 1 with bisect's comparison (tau < t[k]): the last frame with t <= tau; a NaN
     * tau compares false everywhere and gives the last frame, as bisect does */
    int k = n - 1;
    while (k >= 0 && tau < self->t[k])
        k--;
    if (k < 0) {
        memcpy(po, self->p[0], 3 * sizeof(double));
        memcpy(qo, self->q[0], 4 * sizeof(double));
        return H_HELD;
    }
    if (k >= n - 1) {
        if (n >= 2 && tau - self->t[n - 1] <= self->max_extrapolation &&
            self->t[n - 1] - self->t[n - 2] <= self->max_gap) {
            double tk = self->t[n - 2], tk1 = self->t[n - 1];
            double s = (tau - tk) / (tk1 - tk);
            double qk1[4], q[4];
            align(self->q[n - 2], self->q[n - 1], qk1);
            for (int i = 0; i < 3; i++)
                po[i] = self->p[n - 2][i] + s * (self->p[n - 1][i] - self->p[n - 2][i]);
            for (int i = 0; i < 4; i++)
                q[i] = self->q[n - 2][i] + s * (qk1[i] - self->q[n - 2][i]);
            q_normalize(q, qo);
            return H_EXTRAPOLATED;
        }
        memcpy(po, self->p[n - 1], 3 * sizeof(double));
        memcpy(qo, self->q[n - 1], 4 * sizeof(double));
        return H_HELD;
    }
    double tk = self->t[k], tk1 = self->t[k + 1];
    if (tk1 - tk > self->max_gap) {
        memcpy(po, self->p[k], 3 * sizeof(double));
        memcpy(qo, self->q[k], 4 * sizeof(double));
        return H_HELD;
    }
    int has_m = k >= 1 && tk - self->t[k - 1] <= self->max_gap;
    int has_2 = k + 2 < n && self->t[k + 2] - tk1 <= self->max_gap;
    if (!(self->seg_valid && self->seg_tk == tk && self->seg_has_m == has_m && self->seg_has_2 == has_2)) {
        int km = has_m ? k - 1 : k;
        int k2 = has_2 ? k + 2 : k + 1;
        double tkm = self->t[km], tk2 = self->t[k2];
        double qk1[4], qkm[4], qk2[4];
        align(self->q[k], self->q[k + 1], qk1);
        align(self->q[k], self->q[km], qkm);
        align(qk1, self->q[k2], qk2);
        double h = tk1 - tk;
        double dm = has_m ? tk1 - tkm : h;
        double d2 = has_2 ? tk2 - tk : h;
        for (int i = 0; i < 7; i++) {
            double a, b, am, b2;
            if (i < 3) {
                a = self->p[k][i], b = self->p[k + 1][i], am = self->p[km][i], b2 = self->p[k2][i];
            } else {
                a = self->q[k][i - 3], b = qk1[i - 3], am = qkm[i - 3], b2 = qk2[i - 3];
            }
            double d0 = h * ((b - (has_m ? am : a)) / dm);
            double d1 = h * (((has_2 ? b2 : b) - a) / d2);
            self->seg_c[i][0] = a;
            self->seg_c[i][1] = d0;
            self->seg_c[i][2] = 3.0 * (b - a) - 2.0 * d0 - d1;
            self->seg_c[i][3] = 2.0 * (a - b) + d0 + d1;
        }
        self->seg_tk = tk;
        self->seg_h = h;
        self->seg_has_m = has_m;
        self->seg_has_2 = has_2;
        self->seg_valid = 1;
    }
    double s = (tau - self->seg_tk) / self->seg_h;
    double v[7];
    for (int i = 0; i < 7; i++) {
        const double *c = self->seg_c[i];
        v[i] = ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
    }
    memcpy(po, v, 3 * sizeof(double));
    q_normalize(v + 3, qo);
    return H_OK;
}

/* query(tau) -> (pos, quat, flag): resample.CausalHeadResampler.query */
static PyObject *Head_query(HeadObject *self, PyObject *arg)
{
    double tau = PyFloat_AsDouble(arg);
    if (tau == -1.0 && PyErr_Occurred())
        return NULL;
    double p[3], q[4];
    int flag = head_query(self, tau, p, q);
    return pose_result(p, q, flag);
}


static PyMethodDef Head_methods[] = {
    {"push", (PyCFunction)(void (*)(void))Head_push, METH_FASTCALL,
     "push(t, pos, quat): an accepted frame (s, m, unit quaternion)"},
    {"query", (PyCFunction)Head_query, METH_O, "query(tau) -> (pos, quat, flag)"},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject HeadType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "hoov_edge.fusion._ckernels.HeadSpline",
    .tp_basicsize = sizeof(HeadObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Causal head-pose spline (compiled form of resample.CausalHeadResampler.query)",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Head_init,
    .tp_methods = Head_methods,
};

/* ================================================================= blocks of samples (one call) */
#define FUSED_COLS 18 /* q4 wq4 head_pos3 head_quat4 pinch_score pinch_flag pinch_event (fusion.pipeline) */

/* a C-contiguous buffer of ``want`` items of format ``fmt`` ("d" or "f") */
static int get_buf(PyObject *o, Py_buffer *b, Py_ssize_t want, const char *fmt, int writable, const char *what)
{
    if (PyObject_GetBuffer(o, b, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0)
        return -1;
    if (b->format == NULL || strcmp(b->format, fmt) != 0 || b->len < want * b->itemsize) {
        PyErr_Format(PyExc_ValueError, "%s: need %zd contiguous '%s' items", what, want, fmt);
        PyBuffer_Release(b);
        return -1;
    }
    return 0;
}

/* fuse_block(ekf, head, pinch, t, imu, out, i0, i1, q_mount, delay, due, hist, hn) -> (n, hn, events):
 * StreamingFusion.push_imu steps 2-4 (EKF step, head pose at t - delay, wrist orientation, pinch) for
 * samples i0, i0 + 1, ... of ``t`` (a list of floats) / ``imu`` (float64 (N, 6): acc | gyro), each into
 * row k of ``out`` (float64 (N, FUSED_COLS)); it stops before i1 and before any sample k > i0 with
 * due <= t[k] (a headset frame becomes due there). A sample later than the last one in the EKF history
 * ``hist`` (float64 (M, 5): t, q; ``hn`` rows used) and not +inf is appended to it (the caller leaves
 * room for i1 - i0 rows). The same operations in the same order as the per-sample calls. Returns the
 * samples taken, the rows now in ``hist`` and the pinch events fired. */
static PyObject *fuse_block(PyObject *Py_UNUSED(mod), PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs_is(nargs, 13, "fuse_block") < 0)
        return NULL;
    if (Py_TYPE(args[0]) != &EkfType || Py_TYPE(args[1]) != &HeadType || Py_TYPE(args[2]) != &PinchType) {
        PyErr_SetString(PyExc_TypeError, "fuse_block: needs an Ekf, a HeadSpline and a Pinch");
        return NULL;
    }
    if (!PyList_Check(args[3])) {
        PyErr_SetString(PyExc_TypeError, "fuse_block: t must be a list of floats");
        return NULL;
    }
    EkfObject *e = (EkfObject *)args[0];
    HeadObject *h = (HeadObject *)args[1];
    PinchObject *pn = (PinchObject *)args[2];
    PyObject *tl = args[3];
    Py_ssize_t i0 = PyLong_AsSsize_t(args[6]), i1 = PyLong_AsSsize_t(args[7]);
    Py_ssize_t hn = PyLong_AsSsize_t(args[12]);
    double qm[4], delay, due;
    if ((i0 == -1 || i1 == -1 || hn == -1) && PyErr_Occurred())
        return NULL;
    if (vec_arg(args[8], qm, 4, "fuse_block q_mount") < 0 || float_arg(args[9], &delay) < 0 ||
        float_arg(args[10], &due) < 0)
        return NULL;
    if (i0 < 0 || i1 < i0 || i1 > PyList_GET_SIZE(tl) || hn < 0) {
        PyErr_SetString(PyExc_ValueError, "fuse_block: need 0 <= i0 <= i1 <= len(t) and hn >= 0");
        return NULL;
    }
    Py_buffer bi, bo, bh;
    if (get_buf(args[4], &bi, 6 * i1, "d", 0, "fuse_block imu") < 0)
        return NULL;
    if (get_buf(args[5], &bo, FUSED_COLS * i1, "d", 1, "fuse_block out") < 0) {
        PyBuffer_Release(&bi);
        return NULL;
    }
    if (get_buf(args[11], &bh, 5 * (hn + i1 - i0), "d", 1, "fuse_block hist") < 0) {
        PyBuffer_Release(&bi);
        PyBuffer_Release(&bo);
        return NULL;
    }
    const double *imu = (const double *)bi.buf;
    double *out = (double *)bo.buf, *hist = (double *)bh.buf;
    double qc[4] = {qm[0], -qm[1], -qm[2], -qm[3]};
    double last_t = hn > 0 ? hist[5 * (hn - 1)] : -INFINITY;
    long long ev0 = pn->events;
    Py_ssize_t k = i0;
    for (; k < i1; k++) {
        double tk;
        if (float_arg(PyList_GET_ITEM(tl, k), &tk) < 0)
            break;
        if (k > i0 && due <= tk)
            break;
        const double *a = imu + 6 * k, *g = a + 3;
        double *o = out + FUSED_COLS * k;
        ekf_step(&e->s, e->c, tk, g, a);
        memcpy(o, e->s.q, 4 * sizeof(double));
        if (tk > last_t && tk != INFINITY) { /* (a NaN t compares false) */
            last_t = tk;
            double *hr = hist + 5 * hn++;
            hr[0] = tk;
            memcpy(hr + 1, e->s.q, 4 * sizeof(double));
        }
        q_mul(o, qc, o + 4);
        int flag = head_query(h, tk - delay, o + 8, o + 11);
        double sc;
        int ev = pinch_acc(pn, tk, a, &sc);
        o[15] = sc;
        o[16] = (double)flag;
        o[17] = ev ? 1.0 : 0.0;
    }
    PyBuffer_Release(&bi);
    PyBuffer_Release(&bo);
    PyBuffer_Release(&bh);
    if (PyErr_Occurred())
        return NULL;
    return Py_BuildValue("(nnL)", k - i0, hn, pn->events - ev0);
}

/* x_rows(origin, fr, imu, fused, i0, i1, x): the X rows (x_row) of samples i0..i1-1 from ``imu`` (float64
 * (N, 6)) and fuse_block's rows ``fused`` (float64 (N, FUSED_COLS)) into rows 0.. of ``x`` (float32
 * (i1 - i0, 21)), each component rounded to float32 as numpy's float64 -> float32 cast does */
static PyObject *x_rows(PyObject *Py_UNUSED(mod), PyObject *const *args, Py_ssize_t nargs)
{
    double origin[3], fr[4];
    if (nargs_is(nargs, 7, "x_rows") < 0 || vec_arg(args[0], origin, 3, "x_rows origin") < 0 ||
        vec_arg(args[1], fr, 4, "x_rows frame") < 0)
        return NULL;
    Py_ssize_t i0 = PyLong_AsSsize_t(args[4]), i1 = PyLong_AsSsize_t(args[5]);
    if ((i0 == -1 || i1 == -1) && PyErr_Occurred())
        return NULL;
    if (i0 < 0 || i1 < i0) {
        PyErr_SetString(PyExc_ValueError, "x_rows: need 0 <= i0 <= i1");
        return NULL;
    }
    Py_buffer bi, bf, bx;
    if (get_buf(args[2], &bi, 6 * i1, "d", 0, "x_rows imu") < 0)
        return NULL;
    if (get_buf(args[3], &bf, FUSED_COLS * i1, "d", 0, "x_rows fused") < 0) {
        PyBuffer_Release(&bi);
        return NULL;
    }
    if (get_buf(args[6], &bx, 21 * (i1 - i0), "f", 1, "x_rows x") < 0) {
        PyBuffer_Release(&bi);
        PyBuffer_Release(&bf);
        return NULL;
    }
    const double *imu = (const double *)bi.buf, *fu = (const double *)bf.buf;
    float *x = (float *)bx.buf;
    for (Py_ssize_t k = i0; k < i1; k++) {
        double ag[6];
        memcpy(ag, imu + 6 * k, 6 * sizeof(double));
        for (int i = 0; i < 6; i++)
            if (!isfinite(ag[i]))
                ag[i] = 0.0;
        const double *f = fu + FUSED_COLS * k;
        const double *iq = f, *wq = f + 4, *hp = f + 8, *hq = f + 11;
        double qn[4], ri[9], aw[3], ww[3], o[21];
        q_normalize(iq, qn);
        q_matrix(qn, ri);
        m_apply(ri, ag, aw);
        m_apply(ri, ag + 3, ww);
        yaw_t(fr, aw[0], aw[1] - GRAVITY, aw[2], o);
        yaw_t(fr, ww[0], ww[1], ww[2], o + 3);
        yaw_t(fr, hp[0] - origin[0], hp[1] - origin[1], hp[2] - origin[2], o + 6);
        local_rot6(fr, hq, o + 9);
        local_rot6(fr, wq, o + 15);
        float *row = x + 21 * (k - i0);
        for (int i = 0; i < 21; i++)
            row[i] = (float)o[i];
    }
    PyBuffer_Release(&bi);
    PyBuffer_Release(&bf);
    PyBuffer_Release(&bx);
    Py_RETURN_NONE;
}

/* read_through(src, dst, gyro_p, acc_c): the IMU rows of ``src`` (float64 (N, 6): acc | gyro) read through
 * the sensor calibrations into ``dst`` (the same shape): gyro ``P w`` with ``gyro_p`` the 9 entries of P
 * row by row, acc ``P (a - o)`` with ``acc_c`` the 9 entries of its P then the 3 offsets (m/s^2); None
 * copies that half as it is. Each output is ((p_i0 v0 + p_i1 v1) + p_i2 v2), the order of
 * gyrocal.apply / acccal.apply, so the floats are theirs. */
static void affine3(const double *p, const double *o, const double *x, double *y)
{
    double v[3] = {x[0] - o[0], x[1] - o[1], x[2] - o[2]};
    for (int i = 0; i < 3; i++)
        y[i] = (p[3 * i] * v[0] + p[3 * i + 1] * v[1]) + p[3 * i + 2] * v[2];
}

static PyObject *read_through(PyObject *Py_UNUSED(mod), PyObject *const *args, Py_ssize_t nargs)
{
    double gp[9], ac[12];
    const double zero[3] = {0.0, 0.0, 0.0};
    if (nargs_is(nargs, 4, "read_through") < 0)
        return NULL;
    int has_g = args[2] != Py_None, has_a = args[3] != Py_None;
    if ((has_g && vec_arg(args[2], gp, 9, "read_through gyro_p") < 0) ||
        (has_a && vec_arg(args[3], ac, 12, "read_through acc_c") < 0))
        return NULL;
    Py_buffer bs, bd;
    if (PyObject_GetBuffer(args[0], &bs, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0)
        return NULL;
    Py_ssize_t n = bs.len / (6 * (Py_ssize_t)sizeof(double));
    if (bs.format == NULL || strcmp(bs.format, "d") != 0 || bs.len != n * 6 * (Py_ssize_t)sizeof(double)) {
        PyErr_SetString(PyExc_ValueError, "read_through src: need contiguous float64 rows of 6");
        PyBuffer_Release(&bs);
        return NULL;
    }
    if (get_buf(args[1], &bd, 6 * n, "d", 1, "read_through dst") < 0) {
        PyBuffer_Release(&bs);
        return NULL;
    }
    const double *src = (const double *)bs.buf;
    double *dst = (double *)bd.buf;
    for (Py_ssize_t k = 0; k < n; k++) {
        const double *a = src + 6 * k;
        double *o = dst + 6 * k;
        if (has_a)
            affine3(ac, ac + 9, a, o);
        else
            memcpy(o, a, 3 * sizeof(double));
        if (has_g)
            affine3(gp, zero, a + 3, o + 3);
        else
            memcpy(o + 3, a + 3, 3 * sizeof(double));
    }
    PyBuffer_Release(&bs);
    PyBuffer_Release(&bd);
    Py_RETURN_NONE;
}

/* ===================================================================================== module */
static PyObject *q_mul_py(PyObject *Py_UNUSED(mod), PyObject *const *args, Py_ssize_t nargs)
{
    double v[8], o[4];
    if (nargs_is(nargs, 2, "q_mul_conj") < 0 || vec_arg(args[0], v, 4, "q_mul_conj") < 0 ||
        vec_arg(args[1], v + 4, 4, "q_mul_conj") < 0)
        return NULL;
    double b[4] = {v[4], -v[5], -v[6], -v[7]};
    q_mul(v, b, o);
    return tuple_of(o, 4);
}

static PyMethodDef module_methods[] = {
    {"x_row", (PyCFunction)(void (*)(void))x_row, METH_FASTCALL,
     "x_row(origin, fr, acc, gyro, head_pos, head_quat, imu_quat, wrist_quat) -> the 21 X components"},
    {"q_mul_conj", (PyCFunction)(void (*)(void))q_mul_py, METH_FASTCALL,
     "q_mul_conj(a, b) -> a * conj(b) (geometry.lq_mul(a, lq_conj(b)))"},
    {"fuse_block", (PyCFunction)(void (*)(void))fuse_block, METH_FASTCALL,
     "fuse_block(ekf, head, pinch, t, imu, out, i0, i1, q_mount, delay, due, hist, hn) -> (n, hn, events)"},
    {"x_rows", (PyCFunction)(void (*)(void))x_rows, METH_FASTCALL,
     "x_rows(origin, fr, imu, fused, i0, i1, x): X rows of fused samples i0..i1-1 into x (float32)"},
    {"read_through", (PyCFunction)(void (*)(void))read_through, METH_FASTCALL,
     "read_through(src, dst, gyro_p, acc_c): IMU rows through the gyro / accelerometer calibrations"},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "_ckernels", "Compiled per-sample fusion kernels (see hoov_edge.fusion.native)",
    -1, module_methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__ckernels(void)
{
    if (PyType_Ready(&EkfType) < 0 || PyType_Ready(&PinchType) < 0 || PyType_Ready(&HeadType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module_def);
    if (m == NULL)
        return NULL;
    Py_INCREF(&EkfType);
    Py_INCREF(&PinchType);
    Py_INCREF(&HeadType);
    if (PyModule_AddObject(m, "Ekf", (PyObject *)&EkfType) < 0 ||
        PyModule_AddObject(m, "Pinch", (PyObject *)&PinchType) < 0 ||
        PyModule_AddObject(m, "HeadSpline", (PyObject *)&HeadType) < 0 ||
        PyModule_AddIntConstant(m, "HEAD_MAX", HEAD_MAX) < 0 ||
        PyModule_AddIntConstant(m, "ABI", KERNEL_ABI) < 0 || PyModule_AddIntConstant(m, "FUSED_COLS", FUSED_COLS) < 0 || PyModule_AddIntConstant(m, "EKF_NCFG", C_NCFG) < 0 ||
        PyModule_AddIntConstant(m, "EKF_NSTATS", S_NSTATS) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
