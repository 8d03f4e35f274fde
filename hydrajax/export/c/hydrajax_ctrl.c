/*
 * hydrajax_ctrl.c -- one sample of the exported controller (docs/deployment.md).
 *
 * A line-by-line transcription of hydrajax/control/controller.py (controller_step) and
 * the modules it calls: the same operations in the same order, so that the command agrees
 * with the JAX controller to rounding (the parity tests of tests/test_export_c.py).
 * Where this file differs from the JAX code it says so: the plausibility window of the
 * readings, the held reference and the not-ready state are additions of the C code.
 */
#include <math.h>

#include "hydrajax_ctrl.h"

unsigned long hj_state_size(void) { return (unsigned long)sizeof(hj_state); }

/* --- depth: the front-end matrices interpolated linearly between the tabulated depths --- */

static void load_matrices(hj_state *s, double depth_m)
{
    int i = 0, r, c;
    double t, u;
    /* Segment [i, i + 1] holding depth_m (the caller has clamped it into the table). */
    while (i < HJ_N_DEPTHS - 2 && depth_m > HJ_DEPTHS_M[i + 1]) {
        i++;
    }
    t = (depth_m - HJ_DEPTHS_M[i]) / (HJ_DEPTHS_M[i + 1] - HJ_DEPTHS_M[i]);
    u = 1.0 - t;
    /* (1 - t) a + t b is a itself at t = 0 and b itself at t = 1: the tabulated depths
     * give the JAX matrices to the bit. */
    for (r = 0; r < HJ_NZ; r++) {
        for (c = 0; c < HJ_NZ; c++) {
            s->phi[r][c] = u * HJ_PHI[i][r][c] + t * HJ_PHI[i + 1][r][c];
        }
        for (c = 0; c < 3; c++) {
            s->gamma_prev[r][c] = u * HJ_GAMMA_PREV[i][r][c] + t * HJ_GAMMA_PREV[i + 1][r][c];
            s->gamma_now[r][c] = u * HJ_GAMMA_NOW[i][r][c] + t * HJ_GAMMA_NOW[i + 1][r][c];
        }
    }
    s->line_resistance_pa_s_per_m3 =
        u * HJ_LINE_RESISTANCE_PA_S_PER_M3[i] + t * HJ_LINE_RESISTANCE_PA_S_PER_M3[i + 1];
    s->depth_m = depth_m;
}

static int clamp_depth(double *depth_m)
{
    if (*depth_m < HJ_DEPTHS_M[0]) {
        *depth_m = HJ_DEPTHS_M[0];
        return HJ_DEPTH_CLAMPED;
    }
    if (*depth_m > HJ_DEPTHS_M[HJ_N_DEPTHS - 1]) {
        *depth_m = HJ_DEPTHS_M[HJ_N_DEPTHS - 1];
        return HJ_DEPTH_CLAMPED;
    }
    return HJ_OK;
}

int hj_set_depth(hj_state *s, double depth_m)
{
    int rc;
    if (!isfinite(depth_m)) {
        return HJ_ERR_DEPTH;
    }
    rc = clamp_depth(&depth_m);
    load_matrices(s, depth_m);
    return rc;
}

/* --- measurement checks --- */

static int reading_ok(double v, double lo, double hi, unsigned int *flags)
{
    if (!isfinite(v)) {
        *flags |= HJ_FLAG_NONFINITE;
        return 0;
    }
    if (v < lo || v > hi) {
        *flags |= HJ_FLAG_OUT_OF_RANGE;
        return 0;
    }
    return 1;
}

static int meas_ok(const hj_meas *m)
{
    unsigned int f = 0;
    int a = reading_ok(m->x_p_m, HJ_X_P_MIN_M, HJ_X_P_MAX_M, &f);
    int b = reading_ok(m->p1s_pa, HJ_P_MIN_PA, HJ_P_MAX_PA, &f);
    int c = reading_ok(m->p2s_pa, HJ_P_MIN_PA, HJ_P_MAX_PA, &f);
    return a && b && c;
}

/* --- the rest state of the front end: z = (I - Phi)^-1 (Gamma_prev + Gamma_now) w --- */

static void frontend_rest(hj_state *s, const double w[3])
{
    double a[HJ_NZ][HJ_NZ + 1];
    int r, c, k, p;
    for (r = 0; r < HJ_NZ; r++) {
        double rhs = 0.0;
        for (c = 0; c < HJ_NZ; c++) {
            a[r][c] = (r == c ? 1.0 : 0.0) - s->phi[r][c];
        }
        for (c = 0; c < 3; c++) {
            rhs += (s->gamma_prev[r][c] + s->gamma_now[r][c]) * w[c];
        }
        a[r][HJ_NZ] = rhs;
    }
    /* Gaussian elimination with partial pivoting (what jnp.linalg.solve's LU does). */
    for (k = 0; k < HJ_NZ; k++) {
        p = k;
        for (r = k + 1; r < HJ_NZ; r++) {
            if (fabs(a[r][k]) > fabs(a[p][k])) {
                p = r;
            }
        }
        if (p != k) {
            for (c = k; c <= HJ_NZ; c++) {
                double tmp = a[k][c];
                a[k][c] = a[p][c];
                a[p][c] = tmp;
            }
        }
        for (r = k + 1; r < HJ_NZ; r++) {
            double f = a[r][k] / a[k][k];
            for (c = k; c <= HJ_NZ; c++) {
                a[r][c] -= f * a[k][c];
            }
        }
    }
    for (r = HJ_NZ - 1; r >= 0; r--) {
        double acc = a[r][HJ_NZ];
        for (c = r + 1; c < HJ_NZ; c++) {
            acc -= a[r][c] * s->z[c];
        }
        s->z[r] = acc / a[r][r];
    }
}

static void start_from(hj_state *s, const hj_meas *m0)
{
    double w[3];
    w[0] = m0->x_p_m;
    w[1] = m0->p1s_pa;
    w[2] = m0->p2s_pa;
    frontend_rest(s, w);
    s->w_prev[0] = w[0];
    s->w_prev[1] = w[1];
    s->w_prev[2] = w[2];
    s->pi_integral_n_s = 0.0;
    s->theta4_hat = HJ_THETA4_INIT;
    s->theta5_hat = HJ_THETA5_INIT;
    s->x4f_m = 0.0;
    s->x4_hat_m = 0.0;
    s->e3_prev_pa = 0.0;
    s->anchor_n = 0.0;
    s->line_drop_n = 0.0;
    /* The rig starts at rest, holding the force its valve ports read: a reference that
     * starts elsewhere starts with a jump from there. */
    s->edge_ref_prev_n = HJ_A1_M2 * m0->p1s_pa - HJ_A2_M2 * m0->p2s_pa;
    s->edge_rate_prev_n_per_s = 0.0;
    s->edge_residue_n = 0.0;
    s->last_good = *m0;
    s->prefiltered = *m0;
    s->first_sample = 1;
    s->ready = 1;
}

int hj_init(hj_state *s, double depth_m, const hj_meas *m0)
{
    int rc = HJ_OK;
    if (!isfinite(depth_m)) {
        depth_m = HJ_DEPTHS_M[0];
        rc = HJ_ERR_DEPTH;
    } else {
        rc = clamp_depth(&depth_m);
    }
    load_matrices(s, depth_m);
    s->f_ref_last_n = 0.0;
    s->f_ref_rate_last_n_per_s = 0.0;
    if (!meas_ok(m0)) {
        s->ready = 0;
        return HJ_ERR_MEAS;
    }
    start_from(s, m0);
    return rc;
}

/* --- the pieces of one sample --- */

static double clip(double x, double lo, double hi) { return fmin(fmax(x, lo), hi); }

static double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

/* jax.nn.softplus: max(x, 0) + log1p(exp(-|x|)) (lax.logaddexp(x, 0)). */
static double softplus(double x) { return fmax(x, 0.0) + log1p(exp(-fabs(x))); }

/* controller.soft_bound */
static double soft_bound(double x, double lo, double hi)
{
    double w = HJ_SOFT_BOUND_FRACTION * (hi - lo);
    double above_lo = lo + w * softplus((x - lo) / w);
    return hi - w * softplus((hi - above_lo) / w);
}

/* physics.valve.signed_root: dp / (dp^2 + dp_t^2)^(1/4) */
static double signed_root(double dp)
{
    double radicand = dp * dp + HJ_DP_TRANSITION_PA * HJ_DP_TRANSITION_PA;
    return dp * (1.0 / sqrt(sqrt(radicand)));
}

/* backstepping.metering_roots: R1, R2 of the edges the spool estimate opens */
static void metering_roots(const hj_meas *m, double x4_m, double *r1, double *r2)
{
    int to_supply = x4_m >= 0.0;
    *r1 = to_supply ? signed_root(HJ_P_SUPPLY_PA - m->p1s_pa) : signed_root(m->p1s_pa - HJ_P_RETURN_PA);
    *r2 = to_supply ? signed_root(m->p2s_pa - HJ_P_RETURN_PA) : signed_root(HJ_P_SUPPLY_PA - m->p2s_pa);
}

/* backstepping.spool_model_step: eq. (15) under a held command */
static double spool_model_step(double x4_m, double u_ma)
{
    return HJ_A_SPOOL * x4_m + (1.0 - HJ_A_SPOOL) * HJ_K_I_M_PER_MA * u_ma;
}

/* fuzzy.fuzzy_outputs */
static void fuzzy_outputs(double e3_pa, double de3_pa_per_s, double *u1, double *u2)
{
    double x_e = clip(e3_pa * HJ_SCALE_E3_PER_PA, -HJ_FUZZY_INPUT_LIMIT, HJ_FUZZY_INPUT_LIMIT);
    double x_de =
        clip(de3_pa_per_s * HJ_SCALE_DE3_S_PER_PA, -HJ_FUZZY_INPUT_LIMIT, HJ_FUZZY_INPUT_LIMIT);
    double mu_e[7], mu_de[7], total = 0.0, s1 = 0.0, s2 = 0.0;
    int i, j;
    for (i = 0; i < 7; i++) {
        double de = x_e - HJ_CENTRES_IN[0][i];
        double dd = x_de - HJ_CENTRES_IN[1][i];
        double we = HJ_WIDTHS_IN[0][i], wd = HJ_WIDTHS_IN[1][i];
        mu_e[i] = exp(-(de * de) / (2.0 * (we * we)));
        mu_de[i] = exp(-(dd * dd) / (2.0 * (wd * wd)));
    }
    for (i = 0; i < 7; i++) {
        for (j = 0; j < 7; j++) {
            double w = HJ_FIRING == HJ_FIRING_MIN ? fmin(mu_de[i], mu_e[j]) : mu_de[i] * mu_e[j];
            total += w;
            s1 += w * HJ_CENTRES_U1[HJ_RULES_U1[i][j]];
            s2 += w * HJ_CENTRES_U2[HJ_RULES_U2[i][j]];
        }
    }
    total += 1e-300; /* fuzzy.py: keeps the average defined if every grade underflows */
    *u1 = s1 / total;
    *u2 = s2 / total;
}

static double lowpass(double y, double m, double tau_s, double a)
{
    return tau_s > 0.0 ? y + a * (m - y) : m;
}

double hj_step(hj_state *s, const hj_meas *m, double f_ref_n, double f_ref_rate_n_per_s,
               hj_diag *d)
{
    unsigned int flags = 0;
    hj_meas raw, mf;
    double w[3], z[HJ_NZ];
    double p1c = 0.0, p2c = 0.0, f_hat, f_vp, anchor, drop, force, v_hat, e3, de3;
    double k1f = HJ_K1_PER_S, k2f = HJ_K2_PER_S, u_raw, u;
    int r, c, saturated;

    if (!s->ready) {
        /* No complete good measurement yet (hj_init's m0 was not): start from this one,
         * or command 0 mA and wait. */
        if (!meas_ok(m)) {
            if (d) {
                d->flags = HJ_FLAG_NOT_READY | HJ_FLAG_HELD;
            }
            return 0.0;
        }
        start_from(s, m);
    }

    /* Reference: a non-finite value is replaced by the last good one (C only). */
    if (isfinite(f_ref_n) && isfinite(f_ref_rate_n_per_s)) {
        s->f_ref_last_n = f_ref_n;
        s->f_ref_rate_last_n_per_s = f_ref_rate_n_per_s;
    } else {
        flags |= HJ_FLAG_REF_HELD;
        f_ref_n = s->f_ref_last_n;
        f_ref_rate_n_per_s = s->f_ref_rate_last_n_per_s;
    }

    /* controller.shape_reference: a jump of the reference reaches the law as a first-order
     * approach of time constant tau, with its exact rate; with tau = 0 the residue stays 0. */
    {
        /* At the first sample, with no interval behind it, the jump is r_0 - F_0. */
        double predicted = s->first_sample
                               ? 0.0
                               : 0.5 * HJ_TS_S * (f_ref_rate_n_per_s + s->edge_rate_prev_n_per_s);
        double jump = f_ref_n - s->edge_ref_prev_n - predicted;
        double residue = HJ_EDGE_DECAY * (s->edge_residue_n + jump);
        s->edge_ref_prev_n = f_ref_n;
        s->edge_rate_prev_n_per_s = f_ref_rate_n_per_s;
        s->edge_residue_n = residue;
        f_ref_n = f_ref_n - residue;
        f_ref_rate_n_per_s =
            f_ref_rate_n_per_s + (HJ_EDGE_SHAPING_TAU_S > 0.0 ? residue / HJ_EDGE_SHAPING_TAU_S : 0.0);
    }

    /* controller._hold_bad_readings (the C code also holds a reading outside the window). */
    raw.x_p_m = reading_ok(m->x_p_m, HJ_X_P_MIN_M, HJ_X_P_MAX_M, &flags) ? m->x_p_m
                                                                         : s->last_good.x_p_m;
    raw.p1s_pa = reading_ok(m->p1s_pa, HJ_P_MIN_PA, HJ_P_MAX_PA, &flags) ? m->p1s_pa
                                                                         : s->last_good.p1s_pa;
    raw.p2s_pa = reading_ok(m->p2s_pa, HJ_P_MIN_PA, HJ_P_MAX_PA, &flags) ? m->p2s_pa
                                                                         : s->last_good.p2s_pa;
    if (flags & (HJ_FLAG_NONFINITE | HJ_FLAG_OUT_OF_RANGE)) {
        flags |= HJ_FLAG_HELD;
    }

    /* controller._prefilter */
    mf.x_p_m = lowpass(s->prefiltered.x_p_m, raw.x_p_m, HJ_PREFILTER_TAU_X_P_S, HJ_A_PREFILTER_X_P);
    mf.p1s_pa = lowpass(s->prefiltered.p1s_pa, raw.p1s_pa, HJ_PREFILTER_TAU_P_S, HJ_A_PREFILTER_P);
    mf.p2s_pa = lowpass(s->prefiltered.p2s_pa, raw.p2s_pa, HJ_PREFILTER_TAU_P_S, HJ_A_PREFILTER_P);

    /* estimator.frontend_step: z = (Phi z + Gamma_prev w_prev) + Gamma_now w */
    w[0] = mf.x_p_m;
    w[1] = mf.p1s_pa;
    w[2] = mf.p2s_pa;
    for (r = 0; r < HJ_NZ; r++) {
        double a = 0.0, b = 0.0, g = 0.0;
        for (c = 0; c < HJ_NZ; c++) {
            a += s->phi[r][c] * s->z[c];
        }
        for (c = 0; c < 3; c++) {
            b += s->gamma_prev[r][c] * s->w_prev[c];
            g += s->gamma_now[r][c] * w[c];
        }
        z[r] = (a + b) + g;
    }
    for (r = 0; r < HJ_NP; r++) {
        p1c += z[HJ_P1C_ROWS[r]];
        p2c += z[HJ_P2C_ROWS[r]];
    }
    f_hat = HJ_A1_M2 * p1c - HJ_A2_M2 * p2c;
    v_hat = z[1];

    /* DC anchor */
    f_vp = HJ_A1_M2 * mf.p1s_pa - HJ_A2_M2 * mf.p2s_pa;
    anchor = s->anchor_n + HJ_A_ANCHOR * (f_vp - f_hat - s->anchor_n);
    /* line-drop correction: d = d_prev + a (w R (A1 Q1 + A2 Q2) - d_prev) */
    {
        double r1, r2, flow_term, target;
        metering_roots(&mf, s->x4_hat_m, &r1, &r2);
        flow_term = HJ_K_Q * s->x4_hat_m * (HJ_A1_M2 * r1 + HJ_A2_M2 * r2);
        target = HJ_LINE_DROP_WEIGHT * (s->line_resistance_pa_s_per_m3 * flow_term);
        drop = s->line_drop_n + HJ_A_LINE_DROP * (target - s->line_drop_n);
    }
    force = f_hat + anchor - drop;

    /* e3 and its backward difference (eq. 26) */
    e3 = force / HJ_A1_M2 - f_ref_n / HJ_A1_M2;
    de3 = s->first_sample ? 0.0 : (e3 - s->e3_prev_pa) / HJ_TS_S;

    if (HJ_KIND == HJ_KIND_EFABC) {
        double u1, u2;
        fuzzy_outputs(e3, de3, &u1, &u2);
        k1f = soft_bound(HJ_K1_PER_S + u1 * HJ_DELTA_K1_PER_S, HJ_K1_MIN_PER_S, HJ_K1_MAX_PER_S);
        k2f = soft_bound(HJ_K2_PER_S + u2 * HJ_DELTA_K2_PER_S, HJ_K2_MIN_PER_S, HJ_K2_MAX_PER_S);
    }

    if (HJ_KIND == HJ_KIND_PI) {
        /* pi.pi_command: conditional-integration anti-windup */
        double e = f_ref_n - force;
        int winding_up;
        u_raw = HJ_KP_MA_PER_N * e + HJ_KI_MA_PER_N_S * s->pi_integral_n_s;
        winding_up = fabs(u_raw) >= HJ_U_MAX_MA && sign(e) == sign(u_raw);
        s->pi_integral_n_s = s->pi_integral_n_s + (winding_up ? 0.0 : e * HJ_TS_S);
        u = clip(u_raw, -HJ_U_MAX_MA, HJ_U_MAX_MA);
        saturated = fabs(u_raw) > HJ_U_MAX_MA;
        /* PI has no spool model of its own; the line-drop correction reads this one. */
        s->x4_hat_m = spool_model_step(s->x4_hat_m, u);
    } else {
        /* backstepping.pressure_coefficients */
        const double n_area = HJ_A2_M2 / HJ_A1_M2;
        const double v_extra = HJ_INCLUDE_LINE_VOLUME ? HJ_V_LINE_M3 : 0.0;
        double v1 = HJ_V10_M3 + HJ_A1_M2 * mf.x_p_m + v_extra;
        double v2 = HJ_V20_M3 - HJ_A2_M2 * mf.x_p_m + v_extra;
        double r1, r2, f1, f2;
        metering_roots(&mf, s->x4_hat_m, &r1, &r2);
        f1 = HJ_A1_M2 / v1 + n_area * HJ_A2_M2 / v2;
        f2 = fmax(r1 / v1 + n_area * r2 / v2, HJ_F2_FLOOR);
        /* backstepping.backstepping_command: eqs. (28), (30), (31), (33) */
        double th4 = s->theta4_hat, th5 = s->theta5_hat;
        double velocity_comp = HJ_KAPPA * th4 * f1 * v_hat;
        double x4d = (-k1f * e3 + velocity_comp +
                      f_ref_rate_n_per_s / HJ_A1_M2) / (th5 * f2);
        double x4f = s->first_sample ? x4d : s->x4f_m;
        double x4f_rate = (x4d - x4f) / HJ_TAU_DSC_S;
        double e4 = s->x4_hat_m - x4f;
        const double theta6 = 1.0 / HJ_TAU_V_S;
        const double theta7 = HJ_K_I_M_PER_MA / HJ_TAU_V_S;
        u_raw = (theta6 * s->x4_hat_m - HJ_GAMMA * th5 * f2 * e3 + x4f_rate - k2f * e4) / theta7;
        u = clip(u_raw, -HJ_U_MAX_MA, HJ_U_MAX_MA);
        saturated = fabs(u_raw) > HJ_U_MAX_MA;
        /* backstepping.backstepping_update */
        if (HJ_ADAPT) {
            double run = saturated ? 0.0 : 1.0;
            th4 = th4 + run * HJ_TS_S * (-e3 * f1 * v_hat / HJ_LAMBDA1);
            th5 = th5 + run * HJ_TS_S * (e3 * f2 * x4d / HJ_LAMBDA2);
            th4 = clip(th4, HJ_THETA4_MIN, HJ_THETA4_MAX);
            th5 = clip(th5, HJ_THETA5_MIN, HJ_THETA5_MAX);
        }
        x4f = s->first_sample ? x4d : s->x4f_m;
        s->x4f_m = HJ_A_DSC * x4f + (1.0 - HJ_A_DSC) * x4d;
        s->x4_hat_m = spool_model_step(s->x4_hat_m, u);
        s->theta4_hat = th4;
        s->theta5_hat = th5;
    }

    if (saturated) {
        flags |= HJ_FLAG_SATURATED;
    }
    if (!isfinite(u)) {
        /* Cannot happen with held readings and a finite state; the valve never sees NaN. */
        u = 0.0;
        flags |= HJ_FLAG_COMMAND_ZEROED;
    }

    for (r = 0; r < HJ_NZ; r++) {
        s->z[r] = z[r];
    }
    s->w_prev[0] = w[0];
    s->w_prev[1] = w[1];
    s->w_prev[2] = w[2];
    s->e3_prev_pa = e3;
    s->first_sample = 0;
    s->last_good = raw;
    s->prefiltered = mf;
    s->anchor_n = anchor;
    s->line_drop_n = drop;

    if (d) {
        d->force_pipeline_n = force;
        d->force_valve_port_n = f_vp;
        d->p1c_hat_pa = p1c;
        d->p2c_hat_pa = p2c;
        d->v_hat_m_per_s = v_hat;
        d->d_hat_m_per_s2 = z[2];
        d->u_raw_ma = u_raw;
        d->k1f_per_s = k1f;
        d->k2f_per_s = k2f;
        d->theta4_hat = s->theta4_hat;
        d->theta5_hat = s->theta5_hat;
        d->flags = flags;
    }
    return u;
}
